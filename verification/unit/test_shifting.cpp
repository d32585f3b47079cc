// Fickian shifting next to the free surface: tangential only (Lind et al. 2012), so a particle
// of the row below the surface displaced along it is moved back, and none leaves the surface.
#include "seep/neighbor_search.hpp"
#include "seep/simulation.hpp"
#include "small_tank_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

TEST(Shifting, NearSurfaceParticleIsShiftedAlongTheSurfaceOnly) {
  seep::Scene s = seep::test::small_tank();
  s.name = "shift_tank";
  // No gravity and no density term: the pressure is nil, so the step moves particles by the
  // shift alone.
  s.gravity = {0.0, 0.0};
  s.alpha = 0.0;
  s.shifting = "fickian";
  seep::Simulation<2> sim(s);
  auto& p = sim.mutable_particles();
  std::size_t moved = p.size();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == seep::ParticleType::fluid && std::abs(p.position[i][0] - 0.21) < 1e-9 &&
        std::abs(p.position[i][1] - 0.17) < 1e-9)
      moved = i;
  ASSERT_LT(moved, p.size());
  p.position[moved][0] += 0.3 * s.dx; // towards its right-hand neighbor, one row below the top
  const auto before = p.position;
  sim.advance(sim.stable_dt());
  const auto& after = sim.particles().position;
  const double back = after[moved][0] - before[moved][0];
  EXPECT_LT(back, -0.02 * s.dx); // moved back, away from the crowded side
  // Mostly along the surface: the surface normal above it tilts with the displacement itself
  // (measured: 0.22 of the shift is normal to the undisturbed surface).
  EXPECT_LT(std::abs(after[moved][1] - before[moved][1]), 0.3 * std::abs(back));
  // The rest of the top row, a regular lattice, stays on the surface.
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] == seep::ParticleType::fluid && std::abs(before[i][1] - 0.19) < 1e-9) {
      EXPECT_LT(std::abs(after[i][1] - before[i][1]), 1e-3 * s.dx) << i;
    }
  }
}

// Growth per step of a small random disturbance of a lattice filling a periodic box (8 dx a
// side, no gravity, no density term: the pressure is nil, and the particles move by the shift
// alone), after `steps` steps; the box's common drift taken out.
template <int Dim> double lattice_disturbance_growth(double h_over_dx, int steps) {
  seep::Scene s;
  s.name = "shift_lattice";
  s.dim = Dim;
  s.dx = 0.02;
  s.h_over_dx = h_over_dx;
  s.domain_lo.assign(Dim, 0.0);
  s.domain_hi.assign(Dim, 8 * s.dx);
  s.periodic.assign(Dim, true);
  seep::Region water;
  water.lo = s.domain_lo;
  water.hi = s.domain_hi;
  s.fluid = {water};
  s.gravity.assign(Dim, 0.0);
  s.alpha = 0.0;
  s.shifting = "fickian";
  seep::Simulation<Dim> sim(s);
  auto& p = sim.mutable_particles();
  const auto lattice = p.position;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-1e-4 * s.dx, 1e-4 * s.dx);
  for (auto& x : p.position)
    for (int d = 0; d < Dim; ++d)
      x[d] += jitter(rng);
  seep::PeriodicBox<Dim> box;
  box.periodic.fill(true);
  box.hi.setConstant(8 * s.dx);
  auto rms_disturbance = [&] {
    const auto& x = sim.particles().position;
    std::vector<seep::Vec<Dim>> off(x.size());
    seep::Vec<Dim> mean = seep::Vec<Dim>::Zero();
    for (std::size_t i = 0; i < x.size(); ++i) {
      off[i] = box.separation(x[i], lattice[i]);
      mean += off[i] / static_cast<double>(x.size());
    }
    double sum = 0.0;
    for (const auto& o : off)
      sum += (o - mean).squaredNorm();
    return std::sqrt(sum / static_cast<double>(x.size()));
  };
  const double before = rms_disturbance();
  for (int k = 0; k < steps; ++k)
    sim.advance(1e-3);
  return std::pow(rms_disturbance() / before, 1.0 / steps);
}

// The Fickian shift moves particles down grad C, which a regular lattice zeroes; whether the
// lattice is a stable rest state depends on the kernel's reach. The linearised shift map
// (coefficient 0.5, docs/method.md section 5) has its largest eigenvalue 1.056 on the simple
// cubic lattice at h = 1.2 dx, and below 1 at 1.3 dx and on the square lattice at 1.2 dx. So a
// 3D scene with shifting needs h = 1.3 dx, or its still water disorders (measured here over 40
// steps: 0.975, 1.029 and 0.971 per step).
TEST(Shifting, CubicLatticeIsUnstableAtH12AndStableAtH13) {
  const int steps = 40;
  EXPECT_LT(lattice_disturbance_growth<2>(1.2, steps), 1.0);
  EXPECT_GT(lattice_disturbance_growth<3>(1.2, steps), 1.01);
  EXPECT_LT(lattice_disturbance_growth<3>(1.3, steps), 1.0);
}

} // namespace
