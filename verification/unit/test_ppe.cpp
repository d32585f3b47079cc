// The PPE of a still-water tank: symmetric matrix, positive definite, and the three backends
// agree; a solve that cannot reach its tolerance is an error; the surface pressure sets where
// the hydraulic surface is; the density term is masked next to the surface; a clump of particles
// is a surface by its neighbor count.
#include "seep/simulation.hpp"
#include "small_tank_scene.hpp"

#include <Eigen/SparseCholesky>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace {

seep::Scene small_tank(seep::PpeBackend backend) {
  seep::Scene s = seep::test::small_tank();
  s.name = "ppe_tank";
  s.ppe_backend = backend;
  return s;
}

Eigen::VectorXd first_step_pressure(seep::PpeBackend backend, seep::SparseMatrix* A = nullptr) {
  seep::Simulation<2> sim(small_tank(backend));
  sim.advance(sim.stable_dt());
  if (A) *A = sim.stepper().ppe_matrix();
  const auto& p = sim.particles();
  return Eigen::Map<const Eigen::VectorXd>(p.pressure.data(), static_cast<long>(p.size()));
}

TEST(Ppe, MatrixIsSymmetricPositiveDefinite) {
  seep::SparseMatrix A;
  first_step_pressure(seep::PpeBackend::cholmod, &A);
  ASSERT_GT(A.rows(), 100);
  const seep::SparseMatrix At = A.transpose();
  EXPECT_LT((A - At).norm(), 1e-12 * A.norm());
  Eigen::SimplicialLLT<seep::SparseMatrix> llt(A);
  EXPECT_EQ(llt.info(), Eigen::Success);
}

TEST(Ppe, BackendsAgree) {
  const auto direct = first_step_pressure(seep::PpeBackend::cholmod);
  for (const auto backend :
       {seep::PpeBackend::cg_jacobi, seep::PpeBackend::cg_ichol, seep::PpeBackend::amg_cg}) {
    const auto iterative = first_step_pressure(backend);
    // CG to relative residual 1e-8 on a matrix of condition ~1e3-1e4: pressures agree to 1e-5.
    EXPECT_LT((iterative - direct).norm(), 1e-5 * direct.norm()) << seep::name_of(backend);
  }
  EXPECT_GT(direct.maxCoeff(), 0.0);
}

// RMS of P - rho g (z_h - z) over the water below the top row, relative to rho g z_h.
double hydrostatic_error(seep::SurfacePressureCondition surface_pressure, double z_h) {
  auto scene = small_tank(seep::PpeBackend::cholmod);
  scene.surface_pressure = surface_pressure;
  seep::Simulation<2> sim(scene);
  sim.advance(sim.stable_dt());
  const auto& p = sim.particles();
  const double rho_g = 1000.0 * 9.81;
  double e2 = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != seep::ParticleType::fluid || p.position[i][1] > 0.18) continue;
    e2 += std::pow(p.pressure[i] - rho_g * (z_h - p.position[i][1]), 2);
    ++n;
  }
  return std::sqrt(e2 / n) / (rho_g * z_h);
}

TEST(Ppe, SurfacePressureSetsTheHydraulicSurface) {
  // The tank is filled to 0.2 m; its top row sits at 0.19 m. P = 0 there puts the hydraulic
  // surface on the top row; rho g dx/2 puts it at the water's edge. Measured against the other
  // surface the error is the offset dx/2 = 5% of the depth; against its own, what is left is
  // the first step's start-up at the walls (0.13%): a tenth of the offset tells them apart.
  EXPECT_LT(hydrostatic_error(seep::SurfacePressureCondition::zero, 0.19), 5e-3);
  EXPECT_GT(hydrostatic_error(seep::SurfacePressureCondition::zero, 0.20), 0.02);
  EXPECT_LT(hydrostatic_error(seep::SurfacePressureCondition::half_spacing, 0.20), 5e-3);
  EXPECT_GT(hydrostatic_error(seep::SurfacePressureCondition::half_spacing, 0.19), 0.02);
}

// Largest water speed after `steps` steps of the still tank.
double still_tank_speed(seep::NearSurface alpha_near_surface, int steps) {
  auto scene = small_tank(seep::PpeBackend::cholmod);
  scene.alpha_near_surface = alpha_near_surface;
  seep::Simulation<2> sim(scene);
  const double dt = sim.stable_dt();
  for (int n = 0; n < steps; ++n)
    sim.advance(dt);
  const auto& p = sim.particles();
  double top = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == seep::ParticleType::fluid) top = std::max(top, p.velocity[i].norm());
  return top;
}

TEST(Ppe, DensityTermIsMaskedNextToTheSurface) {
  // Next to the surface the cut-off support makes n_i < n_0 in water at rest. With the density
  // term there, the PPE pulls that band up every step; masked, the still tank stays at the
  // round-off level of the lattice. The bound is 1e-4 of sqrt(g H) = 1.4 m/s.
  const double masked = still_tank_speed(seep::NearSurface::off, 100);
  const double literal = still_tank_speed(seep::NearSurface::on, 100);
  EXPECT_LT(masked, 1.4e-4);
  EXPECT_GT(literal, 10.0 * masked) << "the literal form no longer stirs the band";
  // Only where the water is denser than its target: a cut-off support never reads that.
  EXPECT_LT(still_tank_speed(seep::NearSurface::compression, 100), 1.4e-4);
}

// Mean first-step pressure of the two rows below the top row (the band with a surface particle
// in its support) after the column is squeezed to 96% of its height.
double squeezed_band_pressure(seep::NearSurface alpha_near_surface) {
  auto scene = small_tank(seep::PpeBackend::cholmod);
  scene.alpha_near_surface = alpha_near_surface;
  seep::Simulation<2> sim(scene);
  auto& p = sim.mutable_particles();
  double top = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == seep::ParticleType::fluid) {
      p.position[i][1] *= 0.96;
      top = std::max(top, p.position[i][1]);
    }
  sim.advance(sim.stable_dt());
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == seep::ParticleType::fluid && top - p.position[i][1] > 0.5 * scene.dx &&
        top - p.position[i][1] < 2.5 * scene.dx) {
      sum += p.pressure[i];
      ++n;
    }
  return sum / n;
}

TEST(Ppe, CompressionNextToTheSurfaceGetsTheDensityTerm) {
  // Squeezed water is denser than rho_0 also where the support is cut off: "compression" lets
  // the density term push it apart there, "off" leaves it to the divergence source (zero at
  // rest), so only the hydrostatic pressure is left.
  const double off = squeezed_band_pressure(seep::NearSurface::off);
  const double compression = squeezed_band_pressure(seep::NearSurface::compression);
  const double rho_g_dx = 1000.0 * 9.81 * 0.02;
  EXPECT_GT(compression - off, 0.1 * rho_g_dx) << "off " << off << " compression " << compression;
}

TEST(Ppe, MissedToleranceIsAnError) {
  for (const auto backend : {seep::PpeBackend::cg_jacobi, seep::PpeBackend::amg_cg}) {
    auto scene = small_tank(backend);
    scene.ppe_max_iterations = 1;
    scene.ppe_tolerance = 1e-12;
    seep::Simulation<2> sim(scene);
    EXPECT_THROW(sim.advance(sim.stable_dt()), seep::PpeError) << seep::name_of(backend);
  }
}

TEST(Ppe, DivergedRunIsReportedNotThrown) {
  auto scene = small_tank(seep::PpeBackend::cg_jacobi);
  scene.ppe_max_iterations = 2;
  const auto summary = seep::Simulation<2>(scene).run();
  EXPECT_EQ(summary.status, seep::RunStatus::diverged);
  EXPECT_NE(summary.message.find("missed its tolerance"), std::string::npos) << summary.message;
}

} // namespace

// First-step pressures of a water block on the floor of an x-periodic box, sliding along the
// floor at speed u (no viscosity, so the slide is a uniform translation).
std::vector<double> sliding_block_pressure(seep::WallFlux wall_flux, double u, double dt) {
  auto scene = small_tank(seep::PpeBackend::cholmod);
  scene.periodic = {true, false};
  scene.wall_faces = {"y-"};
  scene.fluid[0].lo = {0.1, 0.0};
  scene.fluid[0].hi = {0.3, 0.1};
  scene.nu = 0.0;
  scene.wall_flux = wall_flux;
  seep::Simulation<2> sim(scene);
  auto& p = sim.mutable_particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == seep::ParticleType::fluid) p.velocity[i] = seep::Vec<2>(u, 0.0);
  sim.advance(dt);
  std::vector<double> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == seep::ParticleType::fluid) out.push_back(p.pressure[i]);
  return out;
}

TEST(Ppe, NormalWallFluxLetsWaterSlideAlongTheFloor) {
  // A uniform slide along the floor puts no water into it, so its pressure is that of the block
  // at rest. At the block's ends the floor particles have water on one side only: "radial"
  // reads the slide as flux into the floor there, "normal" (the flux along the face's normal)
  // does not.
  const double dt = 1e-3, u = 0.5, rho_g_dx = 1000.0 * 9.81 * 0.02;
  auto largest_change = [&](seep::WallFlux wall_flux) {
    const auto rest = sliding_block_pressure(wall_flux, 0.0, dt);
    const auto slide = sliding_block_pressure(wall_flux, u, dt);
    double worst = 0.0;
    for (std::size_t i = 0; i < rest.size(); ++i)
      worst = std::max(worst, std::abs(slide[i] - rest[i]));
    return worst;
  };
  EXPECT_LT(largest_change(seep::WallFlux::normal), 1e-9 * rho_g_dx);
  EXPECT_GT(largest_change(seep::WallFlux::radial), rho_g_dx);
}

// Free-surface flags of the still tank with a clump of four particles (a square of side
// 0.3 dx) held 1.6 dx above its top row: the clump sees the nearest few particles of the top
// row and no more water.
std::vector<std::uint8_t> surface_with_clump(double neighbor_fraction) {
  auto scene = small_tank(seep::PpeBackend::cholmod);
  scene.surface_neighbor_fraction = neighbor_fraction;
  scene.surface_detection = seep::SurfaceDetection::number_density; // the test the count completes
  seep::Simulation<2> sim(scene);
  auto& p = sim.mutable_particles();
  double mass = 0.0, top = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == seep::ParticleType::fluid) {
      mass = p.mass[i];
      top = std::max(top, p.position[i][1]);
    }
  const double dx = scene.dx, side = 0.3 * dx;
  for (const auto& [x, z] : {std::pair{0.0, 0.0}, {side, 0.0}, {0.0, side}, {side, side}})
    p.add({0.2 + x, top + 1.6 * dx + z}, seep::ParticleType::fluid, mass);
  sim.advance(sim.stable_dt());
  return sim.stepper().free_surface();
}

TEST(Ppe, NeighborCountFlagsAClumpAsSurface) {
  // Each clump particle has n_i / n_0 above beta from the others' W(0) alone, so the density
  // test takes the clump for water; it has fewer than half a lattice's 20 neighbors. The
  // tank's top row away from the walls has 12, the rows below more (walls counted): no flag of
  // the tank's changes.
  const auto paper = surface_with_clump(0.0);
  const auto counted = surface_with_clump(0.5);
  ASSERT_EQ(paper.size(), counted.size());
  const std::size_t clump = paper.size() - 4;
  for (std::size_t i = clump; i < paper.size(); ++i) {
    EXPECT_FALSE(paper[i]) << "particle " << i - clump << " of the clump";
    EXPECT_TRUE(counted[i]) << "particle " << i - clump << " of the clump";
  }
  for (std::size_t i = 0; i < clump; ++i)
    EXPECT_EQ(paper[i], counted[i]) << "tank particle " << i;
}

namespace {

// The 5-point Laplacian of an m x m grid with Dirichlet edges, on the points not in `dropped`
// (a dropped point is Dirichlet too), its diagonal scaled by 1 + bump: one step's PPE and the
// next's, as particles leave and join the unknowns. `particles`: each row's grid point.
seep::SparseMatrix grid_laplacian(int m, const std::vector<int>& dropped, double bump,
                                  std::vector<std::int32_t>& particles) {
  std::vector<int> row(static_cast<std::size_t>(m * m), -1);
  particles.clear();
  for (int q = 0; q < m * m; ++q)
    if (std::find(dropped.begin(), dropped.end(), q) == dropped.end()) {
      row[q] = static_cast<int>(particles.size());
      particles.push_back(q);
    }
  std::vector<Eigen::Triplet<double>> t;
  for (int q = 0; q < m * m; ++q) {
    if (row[q] < 0) continue;
    const int x = q % m, y = q / m;
    t.emplace_back(row[q], row[q], 4.0 * (1.0 + bump * std::sin(q)));
    for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int xn = x + dx, yn = y + dy;
      if (xn < 0 || yn < 0 || xn >= m || yn >= m || row[yn * m + xn] < 0) continue;
      t.emplace_back(row[q], row[yn * m + xn], -1.0);
    }
  }
  seep::SparseMatrix A(static_cast<long>(particles.size()), static_cast<long>(particles.size()));
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

} // namespace

TEST(Ppe, AmgHierarchyCarriesOverToTheSameParticlesRows) {
  auto solver = seep::make_ppe_solver(seep::PpeBackend::amg_cg, 1e-8, 200);
  std::vector<std::int32_t> first, next;
  seep::SparseMatrix A1 = grid_laplacian(60, {}, 0.0, first);
  Eigen::VectorXd b1 = Eigen::VectorXd::Ones(A1.rows()), x;
  const auto r1 = solver->solve(A1, b1, x, seep::PpeRows{first, 7});
  EXPECT_TRUE(r1.setup);
  // Three points leave the unknowns, the values change by 1%: set up on A1, still a solve to
  // the tolerance, and the old hierarchy still a multigrid preconditioner (a quarter of
  // Jacobi's iterations at most; 9 against 200 when written).
  seep::SparseMatrix A2 = grid_laplacian(60, {100, 1830, 1831}, 0.01, next);
  const Eigen::VectorXd b2 = Eigen::VectorXd::Ones(A2.rows());
  x.setZero(A2.rows());
  const auto r2 = solver->solve(A2, b2, x, seep::PpeRows{next, 7});
  EXPECT_FALSE(r2.setup);
  EXPECT_LT((A2 * x - b2).norm(), 1e-7 * b2.norm());
  Eigen::VectorXd xj = Eigen::VectorXd::Zero(A2.rows());
  const int jacobi =
      seep::make_ppe_solver(seep::PpeBackend::cg_jacobi, 1e-8, 2000)->solve(A2, b2, xj).iterations;
  EXPECT_LE(4 * r2.iterations, jacobi);
  // Another numbering (particles erased in between): rows must not be matched by index.
  x.setZero(A2.rows());
  EXPECT_TRUE(solver->solve(A2, b2, x, seep::PpeRows{next, 8}).setup);
  // No particles named: nothing carried over.
  x.setZero(A2.rows());
  EXPECT_TRUE(solver->solve(A2, b2, x).setup);
}

TEST(Ppe, ReusedAmgHierarchyKeepsTheRunOnTheFreshSolution) {
  // The still tank over 30 steps: the hierarchy set up a few times only, every solve to its
  // tolerance (a miss throws), and the pressures those of the hierarchy set up every step to
  // the solver's own accuracy (1e-8 residual: 1e-5 in P, as the backends agree above).
  auto run = [](seep::PpeBackend backend, int& setups) {
    seep::Simulation<2> sim(small_tank(backend));
    const double dt = sim.stable_dt();
    setups = 0;
    for (int k = 0; k < 30; ++k)
      setups += sim.advance(dt).ppe_setup;
    const auto& p = sim.particles();
    return Eigen::VectorXd(
        Eigen::Map<const Eigen::VectorXd>(p.pressure.data(), static_cast<long>(p.size())));
  };
  int reused_setups = 0, fresh_setups = 0;
  const Eigen::VectorXd reused = run(seep::PpeBackend::amg_cg, reused_setups);
  const Eigen::VectorXd fresh = run(seep::PpeBackend::amg_cg_fresh, fresh_setups);
  EXPECT_EQ(fresh_setups, 30);
  EXPECT_LT(reused_setups, 10);
  EXPECT_LT((reused - fresh).norm(), 1e-5 * fresh.norm());
}
