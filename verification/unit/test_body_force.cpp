// Simulation::set_body_force: run() applies f(x, t) at the middle of each step, so a uniform
// force growing linearly in time, f = (c t, 0), is integrated exactly by the midpoint rule:
// still water in the periodic box reaches v = (c T^2 / 2, 0) everywhere at t = T (a uniform
// velocity has no divergence, no viscous term and a uniform pressure).
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

TEST(BodyForce, LinearInTimeIsIntegratedExactlyByTheMidpointRule) {
  const seep::Scene scene =
      seep::load_scene(std::string(SEEP_SOURCE_DIR) + "/scenes/taylor_green_2d.toml",
                       {"discretisation.dx=0.1", "time.t_end=0.05", "time.dt=0.01"});
  seep::Simulation<2> sim(scene);
  constexpr double c = 3.0;
  sim.set_body_force([](const seep::Vec<2>&, double t) { return seep::Vec<2>(c * t, 0.0); });
  const seep::RunSummary run = sim.run();
  ASSERT_EQ(run.status, seep::RunStatus::ok) << run.message;
  ASSERT_EQ(run.steps, 5);
  const double expected = 0.5 * c * run.time * run.time;
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p.velocity[i][0], expected, 1e-12 * expected) << "particle " << i;
    EXPECT_NEAR(p.velocity[i][1], 0.0, 1e-12) << "particle " << i;
  }
}

} // namespace
