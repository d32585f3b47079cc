// The Forchheimer law of method-notes section 1 as a head-gradient -> Darcy-velocity relation:
//   -grad h = (eps/g) (a v + b |v| v),  a = alpha_c nu (1-eps)^2 / (eps^3 D50^2),
//   b = beta_c (1-eps) / (eps^3 D50),
// inverted exactly: |v| = (-a + sqrt(a^2 + 4 b c s)) / (2 b), s = |grad h|, c = g/eps.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

namespace seep::reference {

/// Bad input to the reference solver: the message says which value and what is allowed.
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// The porous material and the fluid constants the law needs.
struct PorousMaterial {
  double porosity = 0.45;         // eps in (0, 1)
  double d50 = 0.010;             // m
  std::string drag_law = "irmay"; // irmay | ergun | van_gent | custom (the names of the scenes)
  double alpha_c = 100.0;         // set from drag_law unless it is custom
  double beta_c = 1.1;            // 0 gives the pure Darcy law
  double nu = 1.0e-6;             // m^2/s
  double g = 9.81;                // m/s^2
  std::optional<double> specific_gravity; // grains; gives the Terzaghi critical gradient
};

/// Sets alpha_c, beta_c from a named law (Irmay 100/1.1, Ergun 150/1.75, Van Gent 1000/1.1);
/// leaves them for "custom". Throws InputError for an unknown name or a non-physical material.
PorousMaterial with_named_coefficients(PorousMaterial material);

/// Terzaghi's critical gradient i_c = (Gs - 1)/(1 + e), e = eps/(1 - eps).
double critical_gradient(double specific_gravity, double porosity);

class ForchheimerLaw {
public:
  /// The material's alpha_c, beta_c are used as they are (call with_named_coefficients first).
  explicit ForchheimerLaw(const PorousMaterial& material);

  double a() const { return a_; } // 1/s
  double b() const { return b_; } // 1/m
  double c() const { return c_; } // g/eps, m/s^2
  /// Darcy limit K = g/(eps a), m/s.
  double darcy_conductivity() const { return c_ / a_; }

  /// |v| for a head gradient of magnitude s >= 0.
  double speed(double s) const { return conductivity(s) * s; }
  /// K(s) = |v|/s, written as 2c/(a + sqrt(a^2 + 4bcs)): no cancellation as s -> 0.
  double conductivity(double s) const;
  /// d|v|/ds = c / sqrt(a^2 + 4bcs): the conductivity along the gradient in Newton's Jacobian.
  double differential_conductivity(double s) const;
  /// The head gradient that drives speed v: (a v + b v^2)/c.
  double gradient(double v) const { return (a_ * v + b_ * v * v) / c_; }

private:
  double a_, b_, c_;
};

} // namespace seep::reference
