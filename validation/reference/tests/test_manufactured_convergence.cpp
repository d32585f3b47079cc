// Grid convergence on smooth solutions in the mound trapezoid (nested grids h = 0.02 ... 0.00125):
// a harmonic head (exact for the Darcy law, no source) and the same head for the Forchheimer
// law with its manufactured source. Expected: second order for the head in the discrete L2
// norm, nearly second order (h^2 up to a log factor) at the nodes and at fixed points; the GCI
// bounds the true error and shrinks by more than half per grid; Richardson's extrapolation
// is closer to the exact value than the finest grid; the flux balance closes.
#include "seep/reference/convergence_study.hpp"

#include "test_problems.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace seep::reference;
using namespace seep::reference::testing;

namespace {

// h = A cos(k (x - x0)) cosh(k z): harmonic, dh/dz = 0 on the floor z = 0 (no flow there).
// k (x - x0) stays in (0, pi) over the mound, so the gradient has no zero (0.07 <= |grad h|
// <= 0.5, the Forchheimer regime throughout): at a stagnation point the direction of the
// gradient, and with it Newton's anisotropic linearisation, is discontinuous, which spoils
// the clean pointwise convergence this case is to show.
constexpr double amplitude = 0.25, wavenumber = 2.0, x0 = 0.6;
double exact_head(const Point& p) {
  return amplitude * std::cos(wavenumber * (p.x() - x0)) * std::cosh(wavenumber * p.y());
}
Eigen::Vector2d exact_gradient(const Point& p) {
  const double kx = wavenumber * (p.x() - x0), kz = wavenumber * p.y();
  return amplitude * wavenumber *
         Eigen::Vector2d(-std::sin(kx) * std::cosh(kz), std::cos(kx) * std::sinh(kz));
}

// div v for v = -K(|grad h|) grad h: -(K lap h + K'(s) grad s . grad h) with lap h = 0 and
// grad s . grad h = grad h^T H grad h / s.
ScalarField forchheimer_source(const ForchheimerLaw& law) {
  return [law](const Point& p) {
    const Eigen::Vector2d g = exact_gradient(p);
    const double s = g.norm();
    if (s < 1e-300) return 0.0;
    const double kx = wavenumber * (p.x() - x0), kz = wavenumber * p.y();
    const double k2 = amplitude * wavenumber * wavenumber;
    Eigen::Matrix2d hessian;
    hessian << -k2 * std::cos(kx) * std::cosh(kz), -k2 * std::sin(kx) * std::sinh(kz),
        -k2 * std::sin(kx) * std::sinh(kz), k2 * std::cos(kx) * std::cosh(kz);
    const double u = std::sqrt(law.a() * law.a() + 4.0 * law.b() * law.c() * s);
    const double dk_ds =
        -2.0 * law.c() / ((law.a() + u) * (law.a() + u)) * (2.0 * law.b() * law.c() / u);
    return -dk_ds * g.dot(hessian * g) / s;
  };
}

struct Errors {
  double l2 = 0.0, max = 0.0;
};

// Head error at the nodes: max and the control-volume-weighted L2 norm (area/3 per vertex).
Errors nodal_errors(const TriangleMesh& mesh, const SeepageSolution& s) {
  std::vector<double> weight(mesh.nodes.size(), 0.0);
  for (std::size_t e = 0; e < mesh.triangles.size(); ++e)
    for (int k : mesh.triangles[e])
      weight[k] += s.element_area[e] / 3.0;
  Errors err;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    const double d = s.head[static_cast<long>(i)] - exact_head(mesh.nodes[i]);
    err.l2 += weight[i] * d * d;
    err.max = std::max(err.max, std::abs(d));
  }
  err.l2 = std::sqrt(err.l2);
  return err;
}

const std::vector<QueryPoint> points = {{"P1", {1.10, 0.05}},
                                        {"P2", {1.50, 0.05}},
                                        {"P3", {1.90, 0.05}},
                                        {"P4", {1.30, 0.09}},
                                        {"P5", {1.70, 0.01}}};
// Five nested grids: pointwise values need the finest triplets to leave the pre-asymptotic
// range (on the coarsest triplet some points still mix error terms of both signs).
const std::vector<double> spacings = {0.02, 0.01, 0.005, 0.0025, 0.00125};

void check_convergence(const SeepageProblem& problem, const char* label) {
  // Errors against the exact solution on the grids the study uses.
  const TriangleMesh base = build_base_mesh(problem, spacings[0]);
  std::vector<Errors> errors;
  for (double h : spacings) {
    const TriangleMesh mesh = subdivide(base, static_cast<int>(std::lround(spacings[0] / h)));
    errors.push_back(nodal_errors(mesh, solve_seepage(problem, mesh, {})));
  }
  for (std::size_t k = 0; k + 1 < spacings.size(); ++k) {
    const double p_l2 = std::log2(errors[k].l2 / errors[k + 1].l2);
    const double p_max = std::log2(errors[k].max / errors[k + 1].max);
    std::printf("%s h = %.4g -> %.4g: L2 %.3e -> %.3e (p = %.3f), max %.3e -> %.3e (p = %.3f)\n",
                label, spacings[k], spacings[k + 1], errors[k].l2, errors[k + 1].l2, p_l2,
                errors[k].max, errors[k + 1].max, p_max);
    EXPECT_GT(p_l2, 1.9) << label;
    // P1 nodal errors on unstructured (uniformly refined) grids: h^2 up to a log factor.
    EXPECT_GT(p_max, k + 2 == spacings.size() ? 1.7 : 1.5) << label;
  }

  StudySettings settings;
  settings.spacings = spacings;
  const ConvergenceStudy study = run_convergence_study(problem, settings);
  // A single point's error mixes terms of both signs, and some points are still
  // pre-asymptotic on the coarser triplets (a difference changes sign): the per-point checks
  // are those the GCI must meet anyway, the order is judged on the median over the points.
  std::vector<double> orders;
  for (const QueryPoint& q : points) {
    const QuantityConvergence& head = *find_quantity(study, "head", q.name);
    const GciEstimate& fine = head.triplets.back();
    const GciEstimate& before = head.triplets[head.triplets.size() - 2];
    const double exact = exact_head(q.position);
    const double error = std::abs(fine.finest - exact);
    std::printf("%s %s: exact %.10f finest %.10f (error %.2e) extrapolated %.10f (error %.2e), "
                "p by triplet",
                label, q.name.c_str(), exact, fine.finest, error, fine.extrapolated.value_or(0),
                std::abs(fine.extrapolated.value_or(0) - exact));
    for (const auto& t : head.triplets)
      std::printf(" %.3f (%s)", t.order.value_or(0), t.status.c_str());
    std::printf(", GCI_abs %.2e (previous triplet %.2e)\n", fine.gci_fine_abs.value_or(0),
                before.gci_fine_abs.value_or(0));
    ASSERT_EQ(fine.status, "ok") << label << " " << q.name;
    orders.push_back(*fine.order);
    EXPECT_GT(*fine.order, 1.0) << label << " " << q.name;
    EXPECT_LT(*fine.order, 2.5) << label << " " << q.name;
    EXPECT_LE(error, *fine.gci_fine_abs) << label << " " << q.name; // the GCI covers the error
    EXPECT_LT(std::abs(*fine.extrapolated - exact), error) << label << " " << q.name;
    if (before.status == "ok") {
      EXPECT_LT(*fine.gci_fine_abs, 0.5 * *before.gci_fine_abs) << label << " " << q.name;
    }
  }
  std::sort(orders.begin(), orders.end());
  const double median = orders[orders.size() / 2];
  std::printf("%s: median observed order at the points %.3f\n", label, median);
  EXPECT_GT(median, 1.5) << label;
  EXPECT_LT(median, 2.3) << label;
  for (const GridResult& g : study.grids) {
    EXPECT_GT(g.flux_magnitude, 0.0);
    EXPECT_LT(std::abs(g.balance), 1e-10 * g.flux_magnitude) << label;
  }
}

} // namespace

TEST(ManufacturedConvergence, HarmonicHeadDarcyLaw) {
  SeepageProblem p = trapezoid_with_head(exact_head, true);
  p.material = darcy_material();
  p.query_points = points;
  check_convergence(p, "darcy");
}

TEST(ManufacturedConvergence, HarmonicHeadForchheimerLawWithSource) {
  SeepageProblem p = trapezoid_with_head(exact_head, true);
  p.source = forchheimer_source(ForchheimerLaw(p.material));
  p.query_points = points;
  // The regime: b|v|/a at the largest gradient.
  const ForchheimerLaw law(p.material);
  std::printf("forchheimer: b|v|/a at |grad h| = 0.5: %.1f\n", law.b() * law.speed(0.5) / law.a());
  check_convergence(p, "forchheimer");
}

TEST(ManufacturedConvergence, UniformGridGivesSecondOrderAtPoints) {
  // One base triangle (no query points, so no base vertex inside): the subdivisions are
  // uniform three-direction grids, on which P1 nodal errors are exactly second order. The
  // lower pointwise orders above come from the seams of the unstructured base grid.
  const auto head = [](const Point& p) { return 0.1 * std::exp(p.x()) * std::cos(p.y()); };
  SeepageProblem p;
  p.vertices = {{0, 0}, {1, 0}, {0, 1}};
  p.edges.resize(3);
  for (auto& e : p.edges)
    e.segments = {{BoundaryType::head, "edge", head}};
  p.material = darcy_material();
  const TriangleMesh base = build_base_mesh(p, 2.0);
  ASSERT_EQ(base.triangles.size(), 1u);
  const Point probe(0.25, 0.5);
  std::vector<double> errors;
  for (int n : {8, 16, 32, 64}) {
    const TriangleMesh mesh = subdivide(base, n);
    const SeepageSolution s = solve_seepage(p, mesh, {});
    for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
      if ((mesh.nodes[i] - probe).norm() < 1e-12)
        errors.push_back(std::abs(s.head[static_cast<long>(i)] - head(probe)));
  }
  ASSERT_EQ(errors.size(), 4u);
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
    std::printf("uniform grid n = %d -> %d: point error %.3e -> %.3e, p = %.4f\n", 8 << k, 16 << k,
                errors[k], errors[k + 1], std::log2(errors[k] / errors[k + 1]));
    EXPECT_NEAR(std::log2(errors[k] / errors[k + 1]), 2.0, 0.03);
  }
}

TEST(KasamaMound, AntisymmetryAndConservationOnCoarseGrids) {
  // The mound and its conditions are antisymmetric about x = 1.50 (head dh - h mirrored), so
  // the exact heads satisfy h(x, z) + h(3.0 - x, z) = dh; the grids are not symmetric, so
  // this checks the discretisation independently of its own error estimate.
  const double dh = 0.145;
  SeepageProblem p = kasama_mound(dh);
  for (double x : {1.10, 1.30, 1.50, 1.70, 1.90})
    for (double z : {0.01, 0.05, 0.09})
      p.query_points.push_back({std::to_string(x) + "," + std::to_string(z), {x, z}});
  StudySettings settings;
  settings.spacings = {0.02, 0.01, 0.005};
  const ConvergenceStudy study = run_convergence_study(p, settings);
  for (std::size_t i = 0; i < p.query_points.size(); ++i) {
    const Point mirror(3.0 - p.query_points[i].position.x(), p.query_points[i].position.y());
    std::size_t j = 0;
    while ((p.query_points[j].position - mirror).norm() > 1e-12)
      ++j;
    const GciEstimate& a = find_quantity(study, "head", p.query_points[i].name)->triplets.back();
    const GciEstimate& b = find_quantity(study, "head", p.query_points[j].name)->triplets.back();
    ASSERT_TRUE(a.gci_fine_abs && b.gci_fine_abs) << p.query_points[i].name;
    EXPECT_LT(std::abs(a.finest + b.finest - dh), *a.gci_fine_abs + *b.gci_fine_abs);
    EXPECT_LT(std::abs(*a.extrapolated + *b.extrapolated - dh), *a.gci_fine_abs + *b.gci_fine_abs);
    EXPECT_GT(*a.order, 0.8); // the caisson-edge singularities limit it to about 1
    EXPECT_LT(*a.order, 1.3);
    EXPECT_GE(a.finest, 0.0);
    EXPECT_LE(a.finest, dh);
  }
  for (const GridResult& g : study.grids) {
    ASSERT_EQ(g.outflow.size(), 2u);
    EXPECT_NEAR(g.outflow[0].outflow, -g.outflow[1].outflow,
                1e-12 * std::abs(g.outflow[0].outflow));
    EXPECT_LE(g.iterations, 8); // Newton: the Darcy start and 6 steps
  }
}
