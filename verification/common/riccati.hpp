// Start-up from rest of uniform flow in a porous box driven by an acceleration f: the unified
// equation reduces to Cr dv/dt = f - A v - B v|v| (A = eps a, B = eps b), a Riccati equation.
#pragma once

#include "seep/particles.hpp"
#include "seep/porous_media.hpp"

#include <cmath>

namespace seep::verification {

/// v(t) = v+ (1 - e^(-kt)) / (1 - (v+/v-) e^(-kt)), v+- the roots of f - A v - B v^2,
/// k = B (v+ - v-)/Cr; for b = 0, v = (f/A)(1 - e^(-At/Cr)).
struct RiccatiStartup {
  double f, A, B, cr;
  RiccatiStartup(double f_, const PorousCoefficients& c)
      : f(f_), A(c.eps * c.a), B(c.eps * c.b), cr(c.cr) {}
  double velocity(double t) const {
    if (B == 0) return f / A * (1 - std::exp(-A * t / cr));
    const double root = std::sqrt(A * A + 4 * B * f);
    const double vp = (-A + root) / (2 * B), vm = (-A - root) / (2 * B);
    const double e = std::exp(-B * (vp - vm) / cr * t);
    return vp * (1 - e) / (1 - vp / vm * e);
  }
  double terminal_velocity() const { return velocity(1e9); }
  /// Rate of the linearised approach to the terminal velocity, (A + 2 B v_terminal)/Cr.
  double relaxation_rate() const { return (A + 2 * B * terminal_velocity()) / cr; }
};

/// The box's uniform flow: the mean x-velocity of its water particles.
inline double mean_water_velocity(const ParticleStore<2>& p) {
  double sum = 0;
  long n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid) sum += p.velocity[i][0], ++n;
  return sum / n;
}

} // namespace seep::verification
