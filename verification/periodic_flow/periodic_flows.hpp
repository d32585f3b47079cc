// Exact solutions of the incompressible Navier-Stokes equations on the periodic unit box, for
// the periodic-flow verification case: the velocity, the pressure and the body force per unit
// mass that makes each one exact.
#pragma once

#include "seep/particles.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace seep::verification {

/// Taylor-Green vortex, Re = U L / nu: u = -U cos(2 pi x) sin(2 pi y) F(t),
/// v = U sin(2 pi x) cos(2 pi y) F(t), p = -(rho U^2 / 4)(cos 4 pi x + cos 4 pi y) F(t)^2,
/// F(t) = exp(-8 pi^2 t / Re). An eigenfunction of the Stokes operator whose nonlinear term is a
/// gradient: no body force (so it has no body_force()).
struct TaylorGreenVortex {
  static constexpr double pi = std::numbers::pi;
  double U, Re, rho;
  double amplitude(double t) const { return U * std::exp(-8.0 * pi * pi * t / Re); }
  Vec<2> velocity(const Vec<2>& x, double t) const {
    const double f = amplitude(t);
    return {-f * std::cos(2 * pi * x[0]) * std::sin(2 * pi * x[1]),
            f * std::sin(2 * pi * x[0]) * std::cos(2 * pi * x[1])};
  }
  double pressure(const Vec<2>& x, double t) const {
    const double f = amplitude(t);
    return -0.25 * rho * f * f * (std::cos(4 * pi * x[0]) + std::cos(4 * pi * x[1]));
  }
  double max_speed(double t) const { return amplitude(t); }
};

/// A manufactured unsteady flow that is no eigenfunction: u = U g(t) sin(2 pi y),
/// v = U g(t) sin(4 pi x), g(t) = 1 + sin(2 pi t)/2, p = rho U^2 g^2 cos(2 pi x) cos(2 pi y).
/// Divergence-free; lap u = -U g (4 pi^2 sin 2 pi y, 16 pi^2 sin 4 pi x) is not a multiple of u,
/// and the nonlinear term (u.grad)u = U^2 g^2 (2 pi sin 4 pi x cos 2 pi y,
/// 4 pi sin 2 pi y cos 4 pi x) has a curl, so no pressure balances it: the body force
///   f = du/dt + (u.grad)u + grad p / rho - nu lap u
/// carries the unsteady, nonlinear and viscous terms, and the pressure must come out as p.
struct ForcedShearCells {
  static constexpr double pi = std::numbers::pi;
  double U, nu, rho;
  static double g(double t) { return 1.0 + 0.5 * std::sin(2 * pi * t); }
  static double dg(double t) { return pi * std::cos(2 * pi * t); }
  Vec<2> velocity(const Vec<2>& x, double t) const {
    return U * g(t) * Vec<2>(std::sin(2 * pi * x[1]), std::sin(4 * pi * x[0]));
  }
  double pressure(const Vec<2>& x, double t) const {
    return rho * U * U * g(t) * g(t) * std::cos(2 * pi * x[0]) * std::cos(2 * pi * x[1]);
  }
  Vec<2> body_force(const Vec<2>& x, double t) const {
    const double sy = std::sin(2 * pi * x[1]), cy = std::cos(2 * pi * x[1]);
    const double s4x = std::sin(4 * pi * x[0]), c4x = std::cos(4 * pi * x[0]);
    const double sx = std::sin(2 * pi * x[0]), cx = std::cos(2 * pi * x[0]);
    const double a = U * g(t), da = U * dg(t), a2 = a * a;
    const Vec<2> unsteady = da * Vec<2>(sy, s4x);
    const Vec<2> nonlinear = a2 * Vec<2>(2 * pi * s4x * cy, 4 * pi * sy * c4x);
    const Vec<2> grad_p = -2 * pi * a2 * Vec<2>(sx * cy, cx * sy); // grad p / rho
    const Vec<2> viscous = -nu * a * Vec<2>(4 * pi * pi * sy, 16 * pi * pi * s4x);
    return unsteady + nonlinear + grad_p - viscous;
  }
  double max_speed(double t) const { return std::sqrt(2.0) * U * g(t); }
};

/// The L1 velocity error of the particles against the flow at time t,
/// sum_i |u_i - u(x_i)| / sum_i |u(x_i)|.
template <class Flow>
double velocity_l1_error(const ParticleStore<2>& p, const Flow& flow, double t) {
  double err = 0, norm = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto exact = flow.velocity(p.position[i], t);
    err += (p.velocity[i] - exact).norm();
    norm += exact.norm();
  }
  return err / norm;
}

} // namespace seep::verification
