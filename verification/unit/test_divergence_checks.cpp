// Simulation::check_state, the checks run() stops on: water beyond a wall's outer layer (it has
// left the tank), a speed beyond 10 x the velocity scale, non-finite values. Each names the
// particle and why; a sound state gives an empty string.
#include "seep/scene_builder.hpp"
#include "seep/simulation.hpp"
#include "small_tank_scene.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <limits>
#include <string>

namespace {

seep::Scene tank() {
  seep::Scene s = seep::test::small_tank();
  s.name = "checks_tank";
  s.ppe_backend = seep::PpeBackend::cholmod;
  return s;
}

// The first water particle of the store: the one the tests move.
std::size_t first_water(const seep::ParticleStore<2>& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == seep::ParticleType::fluid) return i;
  return p.size();
}

bool says(const std::string& message, const std::string& part) {
  return message.find(part) != std::string::npos;
}

TEST(DivergenceChecks, StillTankIsSound) {
  seep::Simulation<2> sim(tank());
  EXPECT_EQ(sim.check_state(0, 0.0), "");
}

TEST(DivergenceChecks, WaterBeyondAWallsOuterLayerHasLeftTheDomain) {
  const seep::Scene scene = tank();
  const double depth = seep::wall_layer_count(scene) * scene.dx; // walls' outer face at -depth
  seep::Simulation<2> sim(scene);
  const std::size_t i = first_water(sim.particles());
  ASSERT_LT(i, sim.particles().size());
  auto& x = sim.mutable_particles().position[i];

  // Inside the left wall's layers: penetrating, not (yet) gone.
  x = {-0.5 * depth, 0.1};
  EXPECT_EQ(sim.check_state(1, 0.5), "");
  // Past the left wall's outer face, at rest: no speed check would ever catch it.
  x = {-depth - 0.25 * scene.dx, 0.1};
  const std::string left = sim.check_state(1, 0.5);
  EXPECT_TRUE(says(left, "water left the domain")) << left;
  EXPECT_TRUE(says(left, "particle " + std::to_string(i))) << left;
  EXPECT_TRUE(says(left, "x- wall")) << left;
  EXPECT_TRUE(says(left, "t = 0.5")) << left;
  // Below the floor's outer face.
  x = {0.2, -depth - 0.25 * scene.dx};
  EXPECT_TRUE(says(sim.check_state(1, 0.5), "y- wall")) << sim.check_state(1, 0.5);
  // Above the open top, however high: a splash, not a leak.
  x = {0.2, scene.domain_hi[1] + 10.0};
  EXPECT_EQ(sim.check_state(1, 0.5), "");
}

TEST(DivergenceChecks, RunStopsWithDivergedStatusWhenWaterLeaves) {
  const seep::Scene scene = tank();
  const double depth = seep::wall_layer_count(scene) * scene.dx;
  seep::Simulation<2> sim(scene);
  const std::size_t i = first_water(sim.particles());
  ASSERT_LT(i, sim.particles().size());
  sim.mutable_particles().position[i] = {scene.domain_hi[0] + depth + scene.dx, 0.1};
  const seep::RunSummary sum = sim.run();
  EXPECT_EQ(sum.status, seep::RunStatus::diverged);
  EXPECT_EQ(sum.steps, 1) << "stopped after the first step";
  EXPECT_TRUE(says(sum.message, "x+ wall")) << sum.message;
}

TEST(DivergenceChecks, SpeedBeyondTenTimesTheScaleAndNonFiniteValues) {
  seep::Simulation<2> sim(tank());
  const std::size_t i = first_water(sim.particles());
  ASSERT_LT(i, sim.particles().size());
  auto& p = sim.mutable_particles();
  p.velocity[i] = {11.0 * sim.velocity_scale(), 0.0};
  EXPECT_TRUE(says(sim.check_state(2, 0.1), "velocity blow-up")) << sim.check_state(2, 0.1);
  p.velocity[i] = {9.0 * sim.velocity_scale(), 0.0};
  EXPECT_EQ(sim.check_state(2, 0.1), "");
  p.pressure[i] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(says(sim.check_state(2, 0.1), "non-finite state")) << sim.check_state(2, 0.1);
}

} // namespace
