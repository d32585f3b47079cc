// Probes: fixed points that sample pressure, velocity and piezometric head from the water
// particles around them (Shepard-normalised kernel interpolation).
#pragma once

#include "seep/kernels.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"

#include <limits>

namespace seep {

struct ProbeSample {
  bool wet = false; // false: no water particle within the kernel support
  double pressure = 0.0;
  double head = 0.0;
  std::vector<double> velocity;
};

/// Shepard interpolation of fluid-particle fields at x. Head = P/(rho g) + z - datum, z the
/// last coordinate. A probe with no water in its support is reported dry (values NaN).
template <int Dim>
ProbeSample sample_probe(const ParticleStore<Dim>& p, const Vec<Dim>& x, const Kernel<Dim>& kernel,
                         const PeriodicBox<Dim>& box, double rho_g, double datum) {
  double wsum = 0.0, psum = 0.0;
  Vec<Dim> vsum = Vec<Dim>::Zero();
  const double support2 = kernel.support() * kernel.support();
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (p.type[j] != ParticleType::fluid) continue;
    const Vec<Dim> r = box.separation(x, p.position[j]);
    if (r.squaredNorm() >= support2) continue;
    const double w = kernel.value(r.norm()) * p.mass[j] / p.density[j];
    wsum += w;
    psum += w * p.pressure[j];
    vsum += w * p.velocity[j];
  }
  ProbeSample s;
  s.velocity.assign(Dim, std::numeric_limits<double>::quiet_NaN());
  if (wsum <= 0) {
    s.pressure = s.head = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  s.wet = true;
  s.pressure = psum / wsum;
  s.head = s.pressure / rho_g + x[Dim - 1] - datum;
  for (int d = 0; d < Dim; ++d)
    s.velocity[d] = vsum[d] / wsum;
  return s;
}

} // namespace seep
