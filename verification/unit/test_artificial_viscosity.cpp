// The artificial viscosity nu_a = C h U: added to physics.nu in the step and in its viscous
// time-step limit, and a fixed dt beyond that limit is refused by the scene check and the run.
#include "seep/simulation.hpp"
#include "small_tank_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

TEST(ArtificialViscosity, AddsChTimesTheVelocityScale) {
  auto scene = seep::test::small_tank();
  scene.nu = 1e-6;
  scene.artificial_viscosity = 0.02;
  const seep::Simulation<2> sim(scene);
  // Water 0.2 m deep: U = sqrt(2 g H); h = 1.2 dx.
  const double U = std::sqrt(2.0 * 9.81 * 0.2), h = 1.2 * 0.02;
  EXPECT_DOUBLE_EQ(sim.velocity_scale(), U);
  EXPECT_NEAR(sim.viscosity(), 1e-6 + 0.02 * h * U, 1e-15);
  // The viscous limit of the step follows: dt <= 0.125 h^2 / nu.
  EXPECT_LE(sim.stable_dt(), scene.viscous_number * h * h / sim.viscosity() * (1 + 1e-12));
  scene.artificial_viscosity = 0.0;
  EXPECT_DOUBLE_EQ(seep::Simulation<2>(scene).viscosity(), 1e-6);
}

TEST(ArtificialViscosity, FixedDtAboveItsViscousLimitIsRefused) {
  auto scene = seep::test::small_tank();
  scene.artificial_viscosity = 1.0; // nu_a = 0.048 m2/s: limit 0.125 h^2 / nu_a = 1.5 ms
  scene.dt = 0.002;
  try {
    seep::Simulation<2> sim(scene);
    FAIL() << "a dt of 2 ms above the 1.5 ms limit was accepted";
  } catch (const seep::SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("time.dt"), std::string::npos) << what;
    EXPECT_NE(what.find("viscous limit"), std::string::npos) << what;
  }
  scene.dt = 0.001;
  EXPECT_NO_THROW(seep::Simulation<2>{scene});
}

TEST(ArtificialViscosity, SceneCheckRefusesTheSameDt) {
  // The hydrostatic scene (water 0.5 m deep, dx = 1 cm): nu_a = C h sqrt(2 g H) = 0.0376 m2/s
  // at C = 1, limit 0.125 h^2 / nu_a = 0.48 ms.
  const std::string path = std::string(SEEP_SOURCE_DIR) + "/scenes/hydrostatic_2d.toml";
  try {
    seep::load_scene(path, {"solver.artificial_viscosity=1", "time.dt=0.002"});
    FAIL() << "scene check accepted a dt above the viscous limit";
  } catch (const seep::SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("time.dt"), std::string::npos) << what;
    EXPECT_NE(what.find("artificial viscosity"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(seep::load_scene(path, {"solver.artificial_viscosity=1", "time.dt=0.0004"}));
}

} // namespace
