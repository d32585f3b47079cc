// Exact discrete solutions: a linear head field is reproduced exactly by P1 control volumes,
// so 1D flow through a column and any linear field in the mound are checked to round-off,
// and the Forchheimer column gives the exact inversion of the law in every triangle.
#include "seep/reference/cvfe_solver.hpp"

#include "test_problems.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace seep::reference;
using namespace seep::reference::testing;

namespace {

double outflow_of(const SeepageSolution& s, const std::string& name) {
  for (const auto& f : s.outflow)
    if (f.name == name) return f.outflow;
  ADD_FAILURE() << "no boundary " << name;
  return 0.0;
}

} // namespace

TEST(DarcyColumn, LinearHeadAndExactFlux) {
  const double length = 1.0, height = 0.2, h1 = 0.1, h2 = 0.0;
  SeepageProblem p = column(length, height, h1, h2);
  p.material = darcy_material();
  const TriangleMesh mesh = subdivide(build_base_mesh(p, 0.05), 2);
  const SeepageSolution s = solve_seepage(p, mesh, {});
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    const double exact = h1 + (h2 - h1) * mesh.nodes[i].x() / length;
    EXPECT_NEAR(s.head[static_cast<long>(i)], exact, 1e-6 * std::abs(h1 - h2));
  }
  const double k = ForchheimerLaw(p.material).darcy_conductivity();
  const double discharge = k * (h1 - h2) / length; // specific discharge, m/s
  for (const auto& v : s.element_velocity) {
    EXPECT_NEAR(v.x(), discharge, 1e-6 * discharge);
    EXPECT_NEAR(v.y(), 0.0, 1e-6 * discharge);
  }
  EXPECT_NEAR(outflow_of(s, "right"), discharge * height, 1e-6 * discharge * height);
  EXPECT_NEAR(outflow_of(s, "left"), -discharge * height, 1e-6 * discharge * height);
  EXPECT_NEAR(s.balance, 0.0, 1e-12 * discharge * height);
  EXPECT_EQ(s.iterations, 2); // the Darcy start is the answer; one more step confirms it
}

TEST(ForchheimerColumn, UniformSpeedIsTheExactInversionFromDarcyToForchheimer) {
  const PorousMaterial material = kasama_material();
  const ForchheimerLaw law(material);
  const double length = 1.0, height = 0.3;
  for (const NonlinearMethod method : {NonlinearMethod::newton, NonlinearMethod::picard}) {
    // b|v|/a from 1.3e-4 (Darcy) to 51 (Forchheimer).
    for (const double gradient : {1e-7, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.5, 2.0}) {
      SeepageProblem p = column(length, height, gradient * length, 0.0);
      const TriangleMesh mesh = subdivide(build_base_mesh(p, 0.1), 2);
      SolverSettings settings;
      settings.method = method;
      settings.max_iterations = 200;
      const SeepageSolution s = solve_seepage(p, mesh, settings);
      const double a = law.a(), b = law.b(), c = material.g / material.porosity;
      const double speed = (-a + std::sqrt(a * a + 4.0 * b * c * gradient)) / (2.0 * b);
      for (const auto& v : s.element_velocity) {
        ASSERT_NEAR(v.norm(), speed, 1e-6 * speed) << "i = " << gradient;
        ASSERT_NEAR(v.y(), 0.0, 1e-6 * speed);
      }
      EXPECT_NEAR(outflow_of(s, "right") / height, speed, 1e-6 * speed) << "i = " << gradient;
      EXPECT_NEAR(law.gradient(speed), gradient, 1e-9 * gradient);
    }
  }
}

TEST(LinearFieldInTheMound, IsExactForTheForchheimerLaw) {
  const auto head = [](const Point& x) { return 0.1 + 0.3 * x.x() - 0.5 * x.y(); };
  SeepageProblem p = trapezoid_with_head(head, false);
  p.query_points = {{"G13", {1.5, 0.05}}};
  const TriangleMesh mesh = build_base_mesh(p, 0.02);
  const SeepageSolution s = solve_seepage(p, mesh, {});
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    EXPECT_NEAR(s.head[static_cast<long>(i)], head(mesh.nodes[i]), 1e-10);
  EXPECT_NEAR(s.balance, 0.0, 1e-14);
  EXPECT_NEAR(s.head[mesh.query_nodes[0]], head({1.5, 0.05}), 1e-10);
}

TEST(NonlinearIteration, NonConvergenceIsAnError) {
  SeepageProblem p = kasama_mound(0.145);
  const TriangleMesh mesh = build_base_mesh(p, 0.02);
  SolverSettings settings;
  settings.max_iterations = 3; // Newton needs 7 here
  EXPECT_THROW(solve_seepage(p, mesh, settings), ConvergenceError);
  settings.method = NonlinearMethod::picard;
  settings.max_iterations = 10; // Picard needs 27
  EXPECT_THROW(solve_seepage(p, mesh, settings), ConvergenceError);
}

TEST(NonlinearIteration, NewtonAndPicardAgreeOnTheMound) {
  SeepageProblem p = kasama_mound(0.145);
  const TriangleMesh mesh = subdivide(build_base_mesh(p, 0.02), 2);
  SolverSettings newton, picard;
  picard.method = NonlinearMethod::picard;
  picard.max_iterations = 200;
  const SeepageSolution a = solve_seepage(p, mesh, newton), b = solve_seepage(p, mesh, picard);
  EXPECT_LT((a.head - b.head).lpNorm<Eigen::Infinity>(), 1e-9 * 0.145);
  EXPECT_LE(a.iterations, 8);
  EXPECT_GT(b.iterations, a.iterations);
  // Conservation: what enters on the sea side leaves on the harbour side.
  EXPECT_NEAR(a.outflow[0].outflow + a.outflow[1].outflow, 0.0,
              1e-12 * std::abs(a.outflow[0].outflow));
  // Maximum principle: the heads lie between the prescribed ones.
  EXPECT_GE(a.head.minCoeff(), -1e-12);
  EXPECT_LE(a.head.maxCoeff(), 0.145 + 1e-12);
}

TEST(NonlinearIteration, NoPrescribedHeadIsBadInput) {
  SeepageProblem p = column(1.0, 0.2, 0.1, 0.0);
  p.edges[1].segments = {BoundaryCondition::no_flow("right")};
  p.edges[3].segments = {BoundaryCondition::no_flow("left")};
  EXPECT_THROW(solve_seepage(p, build_base_mesh(p, 0.1), {}), InputError);
}
