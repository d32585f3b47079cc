// Fickian shifting next to the free surface: tangential only (Lind et al. 2012), so a particle
// of the row below the surface displaced along it is moved back, and none leaves the surface.
#include "seep/neighbor_search.hpp"
#include "seep/particle_shifting.hpp"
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
  s.shifting = seep::ShiftingRule::fickian;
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
  s.shifting = seep::ShiftingRule::fickian;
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

// A shifted particle's velocity under ShiftedVelocity::taylor is the field's at its new
// position, exactly for a linear field (the corrected gradient is exact there), on a lattice
// disordered by 20% of dx; under ::kept it stays the old position's, off by |grad v| |dr|.
TEST(Shifting, TaylorVelocityIsTheLinearFieldAtTheShiftedPosition) {
  using Shift = seep::FickianShifting<2>;
  const double dx = 0.01, h = 1.2 * dx;
  const int cells = 16;
  const seep::Kernel<2> kernel(seep::KernelType::cubic_spline, h);
  const seep::PeriodicBox<2> box; // not periodic: the checked particles lie inside
  seep::Mat<2> A;
  A << 0.3, -1.1, 0.7, -0.3; // d v_e / d x_d = A(e, d); trace 0
  const seep::Vec<2> b(0.2, -0.05);
  auto field = [&](const seep::Vec<2>& x) { return seep::Vec<2>(b + A * x); };
  auto run = [&](Shift::ShiftedVelocity rule, double& worst, double& moved) {
    seep::ParticleStore<2> p;
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> jitter(-0.2 * dx, 0.2 * dx);
    for (int a = 0; a < cells; ++a)
      for (int c = 0; c < cells; ++c)
        p.add(seep::Vec<2>((a + 0.5) * dx + jitter(gen), (c + 0.5) * dx + jitter(gen)),
              seep::ParticleType::fluid, 1.0);
    for (std::size_t i = 0; i < p.size(); ++i)
      p.velocity[i] = field(p.position[i]);
    seep::CellListSearch<2> search(kernel.support(), box);
    const seep::NeighborList list = search.build(p.position);
    seep::PairData<2> pairs;
    pairs.compute(list, p.position, box, kernel);
    const std::vector<double> n = seep::number_density(list, pairs, kernel);
    const double n0 = n[cells / 2 * cells + cells / 2];
    std::vector<double> volume(p.size()), lattice(p.size(), 1.0);
    std::vector<seep::Vec<2>> grad_c(p.size(), seep::Vec<2>::Zero());
    for (std::size_t i = 0; i < p.size(); ++i) {
      volume[i] = 1.0 / n[i];
      for (std::int64_t k = list.begin(i); k < list.end(i); ++k)
        grad_c[i] += pairs.grad_w(i, k) / n0;
    }
    const std::vector<std::uint8_t> surface(p.size(), 0);
    const auto before = p.position;
    Shift(0.5, rule).shift(p,
                           {list, pairs, volume, surface, grad_c, n, lattice, n0, dx, h, nullptr});
    worst = moved = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const seep::Vec<2> at = before[i];
      if (std::min(at.minCoeff(), cells * dx - at.maxCoeff()) < 2 * h + dx) continue;
      worst = std::max(worst, (p.velocity[i] - field(p.position[i])).norm());
      moved = std::max(moved, (p.position[i] - at).norm());
    }
  };
  double taylor = 0, kept = 0, moved = 0;
  run(Shift::ShiftedVelocity::taylor, taylor, moved);
  EXPECT_GT(moved, 0.02 * dx); // the disorder is shifted
  EXPECT_LT(taylor, 1e-12);
  run(Shift::ShiftedVelocity::kept, kept, moved);
  // Kept, the error is |A dr| >= sigma_min(A) |dr| = 0.54 |dr| at the largest shift.
  EXPECT_GT(kept, 0.5 * moved);
}

} // namespace
