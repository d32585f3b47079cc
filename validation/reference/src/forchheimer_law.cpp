#include "seep/reference/forchheimer_law.hpp"

#include <cmath>

namespace seep::reference {

PorousMaterial with_named_coefficients(PorousMaterial m) {
  if (m.drag_law == "irmay") {
    m.alpha_c = 100.0;
    m.beta_c = 1.1;
  } else if (m.drag_law == "ergun") {
    m.alpha_c = 150.0;
    m.beta_c = 1.75;
  } else if (m.drag_law == "van_gent") {
    m.alpha_c = 1000.0;
    m.beta_c = 1.1;
  } else if (m.drag_law != "custom") {
    throw InputError("material.law = '" + m.drag_law +
                     "': allowed are irmay, ergun, van_gent, custom");
  }
  if (!(m.porosity > 0.0 && m.porosity < 1.0))
    throw InputError("material.porosity = " + std::to_string(m.porosity) + ": must lie in (0, 1)");
  if (!(m.d50 > 0.0)) throw InputError("material.d50 must be > 0");
  // alpha_c = 0 would leave K(0) infinite: the law needs its linear part.
  if (!(m.alpha_c > 0.0)) throw InputError("material.alpha_c must be > 0");
  if (!(m.beta_c >= 0.0)) throw InputError("material.beta_c must be >= 0");
  if (!(m.nu > 0.0) || !(m.g > 0.0)) throw InputError("material.nu and material.g must be > 0");
  if (m.specific_gravity && !(*m.specific_gravity > 1.0))
    throw InputError("material.specific_gravity must be > 1");
  return m;
}

double critical_gradient(double specific_gravity, double porosity) {
  const double void_ratio = porosity / (1.0 - porosity);
  return (specific_gravity - 1.0) / (1.0 + void_ratio);
}

ForchheimerLaw::ForchheimerLaw(const PorousMaterial& m) {
  const double eps = m.porosity;
  a_ = m.alpha_c * m.nu * (1.0 - eps) * (1.0 - eps) / (eps * eps * eps * m.d50 * m.d50);
  b_ = m.beta_c * (1.0 - eps) / (eps * eps * eps * m.d50);
  c_ = m.g / eps;
}

double ForchheimerLaw::conductivity(double s) const {
  return 2.0 * c_ / (a_ + std::sqrt(a_ * a_ + 4.0 * b_ * c_ * s));
}

double ForchheimerLaw::differential_conductivity(double s) const {
  return c_ / std::sqrt(a_ * a_ + 4.0 * b_ * c_ * s);
}

} // namespace seep::reference
