// The step gives the same particles with 1 and 2 OpenMP threads: every parallel loop writes
// per-particle results, so positions and pressures must agree to round-off (the performance
// issue's requirement). Checked on the porous tank (walls, free surface, porosity jumps) and
// the Taylor-Green box (periodic, pinned PPE, shifting, projection at predicted positions).
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <string>
#include <vector>

namespace {

struct State {
  std::vector<seep::Vec<2>> x;
  std::vector<double> p;
};

State run(const std::string& scene_file, const std::vector<std::string>& set, int threads,
          int steps) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  const seep::Scene scene =
      seep::load_scene(std::string(SEEP_SOURCE_DIR) + "/scenes/" + scene_file, set);
  seep::Simulation<2> sim(scene);
  auto& particles = sim.mutable_particles();
  for (std::size_t i = 0; i < particles.size(); ++i) // a flow that moves every particle
    particles.velocity[i] = {0.01 * std::sin(7.0 * particles.position[i][1]),
                             0.01 * std::cos(5.0 * particles.position[i][0])};
  const double dt = sim.stable_dt();
  for (int k = 0; k < steps; ++k)
    sim.advance(dt);
  omp_set_num_threads(before);
  return {sim.particles().position, sim.particles().pressure};
}

void expect_same(const std::string& scene_file, const std::vector<std::string>& set) {
  const State one = run(scene_file, set, 1, 10);
  const State two = run(scene_file, set, 2, 10);
  ASSERT_EQ(one.x.size(), two.x.size());
  double dx = 0, dp = 0, pmax = 0;
  for (std::size_t i = 0; i < one.x.size(); ++i) {
    dx = std::max(dx, (one.x[i] - two.x[i]).norm());
    dp = std::max(dp, std::abs(one.p[i] - two.p[i]));
    pmax = std::max(pmax, std::abs(one.p[i]));
  }
  EXPECT_LE(dx, 1e-12) << scene_file;
  EXPECT_LE(dp, 1e-10 * pmax) << scene_file;
}

TEST(ThreadDeterminism, PorousTankSameWithOneAndTwoThreads) {
  expect_same("porous_hydrostatic_2d.toml", {"discretisation.dx=0.04"});
}

TEST(ThreadDeterminism, TaylorGreenSameWithOneAndTwoThreads) {
  expect_same("taylor_green_2d.toml", {"discretisation.dx=0.05"});
}

} // namespace
