// The artificial viscosity nu_a = C h U: added to physics.nu between water particles (not
// against walls) and in the viscous time-step limit, and a fixed dt beyond that limit is refused
// by the scene check and the run.
#include "seep/simulation.hpp"
#include "small_tank_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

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

// A water layer 0.1 m deep over a floor, periodic along x, without physical viscosity: the
// x-velocities after one step of 1 ms from the given ones (the geometry is the lattice's).
std::vector<double> layer_after_one_step(double artificial_viscosity,
                                         const std::function<double(double z)>& u_of_z) {
  auto scene = seep::test::small_tank();
  scene.periodic = {true, false};
  scene.wall_faces = {"y-"};
  scene.fluid[0].hi = {0.4, 0.1};
  scene.nu = 0.0;
  scene.wall_flux = seep::WallFlux::normal;
  scene.artificial_viscosity = artificial_viscosity;
  seep::Simulation<2> sim(scene);
  auto& p = sim.mutable_particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == seep::ParticleType::fluid)
      p.velocity[i] = seep::Vec<2>(u_of_z(p.position[i][1]), 0.0);
  sim.advance(1e-3);
  std::vector<double> u;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == seep::ParticleType::fluid) u.push_back(p.velocity[i][0]);
  return u;
}

TEST(ArtificialViscosity, ActsBetweenWaterParticlesNotAgainstTheWall) {
  // C = 1: nu_a = C h U = 0.034 m2/s, 3.4e4 times water's (a wall friction of that size would
  // take about 0.04 m/s off the first row's 0.5 m/s in this step).
  const double C = 1.0, u = 0.5;
  // A uniform slide: no shear between water particles, and the floor has no viscosity of its
  // own (physics.nu = 0), so the slide is untouched: the velocities are those of the layer at
  // rest plus u.
  const auto rest = layer_after_one_step(C, [](double) { return 0.0; });
  const auto slide = layer_after_one_step(C, [&](double) { return u; });
  ASSERT_EQ(rest.size(), slide.size());
  for (std::size_t i = 0; i < rest.size(); ++i)
    EXPECT_NEAR(slide[i] - rest[i], u, 1e-9 * u) << "water particle " << i;
  // Rows sliding in turn one way and the other (the particle-scale shear the viscosity is for):
  // damped between water particles, here by over a fifth in one step.
  const auto alternating = [&](double z) { return (static_cast<int>(z / 0.02) % 2 ? -u : u); };
  auto rms = [](const std::vector<double>& v) {
    double s = 0.0;
    for (const double x : v)
      s += x * x;
    return std::sqrt(s / static_cast<double>(v.size()));
  };
  const double undamped = rms(layer_after_one_step(0.0, alternating));
  const double damped = rms(layer_after_one_step(C, alternating));
  EXPECT_GT(undamped, 0.99 * u);
  EXPECT_LT(damped, 0.8 * undamped);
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
