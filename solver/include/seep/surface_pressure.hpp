// Free-surface pressure conditions: the Dirichlet value P_s the PPE holds at each free-surface
// particle. One class per condition, chosen by solver.surface_pressure (docs/method.md,
// section 3).
#pragma once

#include "seep/sph_operators.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace seep {

/// What a surface condition reads: the step's surface flags, number densities, density targets,
/// lattice shares and grad C (the concentration gradient, walls mirrored; empty when no
/// component asked for it).
template <int Dim> struct SurfaceState {
  std::span<const std::uint8_t> surface;
  std::span<const double> number_density; // n_i
  std::span<const double> target;         // n_i / n_0 of i's full support
  std::span<const double> lattice;        // eps_W or 1
  std::span<const Vec<Dim>> grad_c;
  double n0, dx, rho0;
  Vec<Dim> gravity;
};

template <int Dim> class SurfacePressure {
public:
  virtual ~SurfacePressure() = default;
  /// P_s at every particle (0 off the surface).
  virtual void compute(const SurfaceState<Dim>& s, std::vector<double>& ps) const = 0;
  /// Whether compute() reads grad C (the stepper then builds it).
  virtual bool needs_normal() const = 0;
};

/// P_s = 0: the paper's.
template <int Dim> class ZeroSurfacePressure final : public SurfacePressure<Dim> {
public:
  void compute(const SurfaceState<Dim>& s, std::vector<double>& ps) const override {
    ps.assign(s.surface.size(), 0.0);
  }
  bool needs_normal() const override { return false; }
};

/// P_s = rho max(0, -g.n) s/2, the hydrostatic pressure over the half spacing between a surface
/// particle and the water's edge: P = 0 on the top row puts the hydraulic surface s/2 below the
/// edge, an O(dx) offset of every pressure beneath it. n = -grad C / |grad C|, s the local
/// lattice spacing. Splash (n_i < 0.6 n_0) has no edge to measure from: P_s = 0.
template <int Dim> class HalfSpacingSurfacePressure final : public SurfacePressure<Dim> {
public:
  void compute(const SurfaceState<Dim>& s, std::vector<double>& ps) const override {
    const std::size_t n = s.surface.size();
    ps.assign(n, 0.0);
#pragma omp parallel for schedule(static, kParticleChunk)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
      if (!s.surface[i] || s.number_density[i] < 0.6 * s.target[i] * s.n0) continue;
      const Vec<Dim>& grad_c = s.grad_c[i];
      if (grad_c.norm() == 0.0) continue;
      const double spacing = s.dx * std::pow(s.lattice[i], -1.0 / Dim);
      const double g_in = s.gravity.dot(grad_c.normalized()); // -g.n
      ps[i] = s.rho0 * std::max(0.0, g_in) * 0.5 * spacing;
    }
  }
  bool needs_normal() const override {
    return true;
  }
};

} // namespace seep
