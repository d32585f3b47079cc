// solver.wall_contact (wall_contact.hpp): a free-surface drop moving into the floor from closer
// than the water's first row keeps its tangential velocity and loses the normal one; without
// the contact it goes on into the floor.
#include "seep/simulation.hpp"
#include "small_tank_scene.hpp"

#include <gtest/gtest.h>

namespace {

struct Drop {
  double z = 0.0;
  seep::Vec<2> velocity = seep::Vec<2>::Zero();
};

// A column over x < 0.1 m of the small tank, so the floor beyond it is dry, and one particle
// 0.3 dx above the floor at x = 0.305 m moving at (0.5, -1) m/s; one step. Mirrored walls, so no
// wall row answers the drop (the flux rows stop a lone particle by themselves, the radial arm its
// tangential velocity too): what holds it is the contact alone.
Drop drop_after_one_step(seep::WallContactRule contact) {
  seep::Scene scene = seep::test::small_tank();
  scene.fluid[0].hi = {0.1, 0.2};
  scene.ppe_backend = seep::PpeBackend::cholmod;
  scene.wall_contact = contact;
  scene.wall_pressure = seep::WallPressureModel::mirrored;
  seep::Simulation<2> sim(scene);
  auto& p = sim.mutable_particles();
  const double mass = p.mass[0];
  p.add({0.305, 0.3 * scene.dx}, seep::ParticleType::fluid, mass);
  const std::size_t i = p.size() - 1;
  p.velocity[i] = {0.5, -1.0};
  sim.advance(sim.stable_dt());
  return {sim.particles().position[i][1], sim.particles().velocity[i]};
}

TEST(WallContact, StopsTheNormalVelocityIntoAWallAndKeepsTheTangential) {
  const double z0 = 0.3 * 0.02;
  const Drop held = drop_after_one_step(seep::WallContactRule::no_penetration);
  EXPECT_GE(held.velocity[1], 0.0);
  EXPECT_NEAR(held.velocity[0], 0.5, 1e-4); // the wall's viscous drag only
  EXPECT_GE(held.z, z0 - 1e-12);
  const Drop free = drop_after_one_step(seep::WallContactRule::none);
  EXPECT_LT(free.velocity[1], -0.9); // nothing holds it
  EXPECT_LT(free.z, z0);
}

} // namespace
