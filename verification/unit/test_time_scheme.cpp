// The midpoint time scheme and lattice remeshing (docs/method.md, sections 5 and 11).
#include "../periodic_flow/periodic_flows.hpp"
#include "seep/lattice_remeshing.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace {

using seep::Vec;

std::string scene_path(const std::string& name) {
  return std::string(SEEP_SOURCE_DIR) + "/scenes/" + name;
}

// The remesher's fit is exact for quadratic fields: particles scattered off the lattice by up
// to 30% of dx carry u = quadratic, p = quadratic, and the sites get the exact values.
TEST(LatticeRemesher, FitsQuadraticFieldsExactlyAtTheSites) {
  constexpr int nx = 20;
  constexpr double dx = 1.0 / nx;
  seep::PeriodicBox<2> box;
  box.periodic = {true, true};
  box.hi = Vec<2>(1.0, 1.0);
  const seep::Kernel<2> kernel(seep::KernelType::cubic_spline, 1.2 * dx);
  std::vector<Vec<2>> lattice;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nx; ++j)
      lattice.emplace_back((i + 0.5) * dx, (j + 0.5) * dx);
  // Fields quadratic about the box centre, evaluated at the minimum image of x: away from the
  // wrap a site sees them as polynomials.
  auto u = [](const Vec<2>& x) { return Vec<2>(1 + 2 * x[0] - x[1] * x[1], x[0] * x[1] - 3); };
  auto q = [](const Vec<2>& x) { return 0.5 - x[0] * x[0] + 4 * x[0] * x[1]; };
  seep::ParticleStore<2> p;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.3 * dx, 0.3 * dx);
  for (const auto& site : lattice) {
    const Vec<2> x = site + Vec<2>(jitter(rng), jitter(rng));
    p.add(x, seep::ParticleType::fluid, 1.0);
    p.velocity.back() = u(x);
    p.pressure.back() = q(x);
  }
  std::vector<Vec<2>> carried(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    carried[i] = 2.0 * u(p.position[i]);
  seep::LatticeRemesher<2> remesher(lattice, kernel, box);
  remesher.remesh(p, &carried);
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.position[i], lattice[i]);
    const Vec<2>& x = p.position[i];
    if (x.minCoeff() < 4 * dx || x.maxCoeff() > 1 - 4 * dx) continue; // support crosses the wrap
    EXPECT_NEAR((p.velocity[i] - u(x)).norm(), 0.0, 1e-12) << "site " << i;
    EXPECT_NEAR(p.pressure[i], q(x), 1e-12) << "site " << i;
    EXPECT_NEAR((carried[i] - 2.0 * u(x)).norm(), 0.0, 1e-12) << "site " << i;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

// The forced flow at nx = 32 to t = 0.1 (no remeshing: the same particles throughout), each
// run against one at dt / 8 of the finest: RMS difference of the particles' velocities.
// Measured (docs/method.md, section 5): euler 9.6%, 2.9%, 1.3% and midpoint 0.53%, 0.21%,
// 0.13% of U at dt = 10, 5, 2.5 ms. The midpoint scheme is judged at least 5 x more accurate
// at every dt, and its error falling with dt.
std::vector<double> time_errors(const std::string& scheme) {
  const seep::verification::ForcedShearCells flow{1.0, 0.01, 1000.0};
  auto run = [&](double dt) {
    const seep::Scene scene = seep::load_scene(
        scene_path("forced_shear_cells_2d.toml"),
        {"discretisation.dx=0.03125", "time.t_end=0.1", "time.dt=" + std::to_string(dt),
         "solver.remeshing=none", "solver.alpha=0", "solver.time_scheme=" + scheme});
    seep::Simulation<2> sim(scene);
    auto& p = sim.mutable_particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.velocity[i] = flow.velocity(p.position[i], 0.0);
      p.pressure[i] = flow.pressure(p.position[i], 0.0);
    }
    sim.set_body_force([&flow](const Vec<2>& x, double t) { return flow.body_force(x, t); });
    const seep::RunSummary summary = sim.run();
    EXPECT_EQ(summary.status, seep::RunStatus::ok) << summary.message;
    return sim.particles().velocity;
  };
  const std::vector<double> dts = {0.01, 0.005, 0.0025};
  const auto reference = run(dts.back() / 8);
  std::vector<double> errors;
  for (double dt : dts) {
    const auto v = run(dt);
    double e = 0;
    for (std::size_t i = 0; i < v.size(); ++i)
      e += (v[i] - reference[i]).squaredNorm();
    errors.push_back(std::sqrt(e / static_cast<double>(v.size())));
  }
  return errors;
}

TEST(TimeScheme, MidpointIsMoreAccurateThanEulerAtEveryStep) {
  const auto euler = time_errors("euler");
  const auto midpoint = time_errors("midpoint");
  for (std::size_t k = 0; k < euler.size(); ++k) {
    EXPECT_LT(5.0 * midpoint[k], euler[k]) << "dt number " << k;
    if (k > 0) {
      EXPECT_LT(midpoint[k], midpoint[k - 1]) << "dt number " << k;
    }
  }
}

TEST(LatticeRemeshing, RefusedWhereTheFluidDoesNotFillThePeriodicBox) {
  // The Taylor-Green box with its fluid box cut to the lower half.
  std::ifstream in(scene_path("taylor_green_2d.toml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string full = "[[fluid]]\nshape = \"box\"\nlo = [0.0, 0.0]\nhi = [1.0, 1.0]";
  ASSERT_NE(text.find(full), std::string::npos);
  text.replace(text.find(full), full.size(),
               "[[fluid]]\nshape = \"box\"\nlo = [0.0, 0.0]\nhi = [1.0, 0.5]");
  const seep::Scene scene = seep::parse_scene(text, "half_box.toml"); // dx = 0.02
  try {
    seep::Simulation<2> sim(scene);
    FAIL() << "no error";
  } catch (const seep::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("half_box.toml: solver.remeshing = \"lattice\": the fluid "
                                         "(1250 particles) must fill the periodic box (2500 "
                                         "lattice sites)"),
              std::string::npos)
        << e.what();
  }
}

} // namespace
