// Fickian shifting next to the free surface: tangential only (Lind et al. 2012), so a particle
// of the row below the surface displaced along it is moved back, and none leaves the surface.
#include "seep/simulation.hpp"
#include "small_tank_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

} // namespace
