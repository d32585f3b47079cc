// The threaded V-cycle on BoomerAMG's hierarchy (solver/src/amg_vcycle.hpp): a CG
// preconditioner must be a symmetric positive definite operator, and the cycle must give the
// same numbers for any thread count (its Gauss-Seidel blocks are fixed, not one per thread).
#include "amg_vcycle.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

// The 5-point Laplacian on an m x m grid with Dirichlet walls, its diagonal raised by up to
// 10% (still diagonally dominant, as the PPE's rows are):
// rows enough (m = 150: 22,500) for the parallel path and several Gauss-Seidel blocks.
seep::SparseMatrix laplacian(int m) {
  std::vector<Eigen::Triplet<double>> t;
  for (int y = 0; y < m; ++y)
    for (int x = 0; x < m; ++x) {
      const int q = y * m + x;
      t.emplace_back(q, q, 4.0 + 0.4 * std::abs(std::sin(0.37 * q)));
      if (x > 0) t.emplace_back(q, q - 1, -1.0);
      if (x + 1 < m) t.emplace_back(q, q + 1, -1.0);
      if (y > 0) t.emplace_back(q, q - m, -1.0);
      if (y + 1 < m) t.emplace_back(q, q + m, -1.0);
    }
  seep::SparseMatrix A(m * m, m * m);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// The 27-point Laplacian on an m^3 grid with Dirichlet walls (every neighbor -1, diagonal 26
// raised by up to 10%): a 3D stencil as wide as the PPE's rows in 3D (tens of entries).
seep::SparseMatrix laplacian_3d(int m) {
  std::vector<Eigen::Triplet<double>> t;
  auto at = [m](int x, int y, int z) { return (z * m + y) * m + x; };
  for (int z = 0; z < m; ++z)
    for (int y = 0; y < m; ++y)
      for (int x = 0; x < m; ++x) {
        const int q = at(x, y, z);
        t.emplace_back(q, q, 26.0 + 2.6 * std::abs(std::sin(0.37 * q)));
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int xx = x + dx, yy = y + dy, zz = z + dz;
              if ((dx || dy || dz) && xx >= 0 && xx < m && yy >= 0 && yy < m && zz >= 0 && zz < m)
                t.emplace_back(q, at(xx, yy, zz), -1.0);
            }
      }
  seep::SparseMatrix A(m * m * m, m * m * m);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// A later step's matrix: laplacian(m) with its diagonal up to 5% off.
seep::SparseMatrix later_laplacian(int m) {
  seep::SparseMatrix later = laplacian(m);
  for (int k = 0; k < later.outerSize(); ++k)
    for (seep::SparseMatrix::InnerIterator it(later, k); it; ++it)
      if (it.row() == it.col()) it.valueRef() *= 1.0 + 0.05 * std::cos(0.11 * k);
  return later;
}

// The setup row of each of `rows` rows: its own, but none for the first `unmatched`.
std::vector<int> rows_matched_after(Eigen::Index rows, int unmatched) {
  std::vector<int> setup_row(static_cast<std::size_t>(rows));
  for (int u = 0; u < rows; ++u)
    setup_row[u] = u < unmatched ? -1 : u;
  return setup_row;
}

// Entries of the coarse levels over those of A: the cycle's cost beyond its finest level.
double coarse_complexity(const seep::AmgVCycle& cycle, const seep::SparseMatrix& A) {
  double entries = 0;
  for (const seep::CsrMatrix& level : cycle.operators())
    entries += static_cast<double>(level.value.size());
  return entries / static_cast<double>(A.nonZeros());
}

Eigen::VectorXd apply(seep::AmgVCycle& cycle, const Eigen::VectorXd& r) {
  Eigen::VectorXd z;
  cycle.apply(r, z);
  return z;
}

// (M r1, r2) = (r1, M r2) to round-off, and (M r, r) > 0, on random vectors of `rows`.
void expect_symmetric_positive_definite(seep::AmgVCycle& cycle, Eigen::Index rows, unsigned seed) {
  std::srand(seed);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd r1 = Eigen::VectorXd::Random(rows);
    const Eigen::VectorXd r2 = Eigen::VectorXd::Random(rows);
    const Eigen::VectorXd z1 = apply(cycle, r1), z2 = apply(cycle, r2);
    EXPECT_NEAR(z1.dot(r2), r1.dot(z2), 1e-12 * z1.norm() * r2.norm());
    EXPECT_GT(z1.dot(r1), 0.0);
  }
}

// As a stationary iteration x += M (b - A x): a multigrid cycle cuts the residual by a
// factor independent of the grid; for the Laplacian under 0.5 a cycle.
void expect_multigrid_reduction(seep::AmgVCycle& cycle, const seep::SparseMatrix& A) {
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  double before = b.norm();
  for (int k = 0; k < 5; ++k) {
    x += apply(cycle, b - A * x);
    const double after = (b - A * x).norm();
    EXPECT_LT(after, 0.5 * before) << "cycle " << k;
    before = after;
  }
}

} // namespace

TEST(AmgVCycle, IsASymmetricPositiveDefiniteOperator) {
  seep::SparseMatrix A = laplacian(150);
  seep::AmgVCycle cycle(A);
  EXPECT_GE(cycle.levels(), 4);
  expect_symmetric_positive_definite(cycle, A.rows(), 3);
}

TEST(AmgVCycle, ReducesTheErrorAsAMultigridCycle) {
  seep::SparseMatrix A = laplacian(150);
  seep::AmgVCycle cycle(A);
  expect_multigrid_reduction(cycle, A);
}

TEST(AmgVCycle, AggressiveCoarseningIsAThinnerCycleStillSymmetricAndConvergent) {
  // One aggressively coarsened level (ppe.amg_aggressive_levels, the 3D default): far fewer
  // coarse entries, still a symmetric positive definite multigrid cycle.
  seep::SparseMatrix A = laplacian_3d(30);
  seep::AmgVCycle classic(A), aggressive(A, seep::AmgSettings{1});
  const double thin = coarse_complexity(aggressive, A), wide = coarse_complexity(classic, A);
  // Measured: 0.014 against 0.43 of A's entries; the residual cut by 0.26-0.42 a cycle
  // (classic: 0.1).
  EXPECT_LT(thin, 0.1 * wide);
  expect_symmetric_positive_definite(aggressive, A.rows(), 7);
  expect_multigrid_reduction(aggressive, A);
}

TEST(AmgVCycle, SameForOneAndTwoThreads) {
  seep::SparseMatrix A = laplacian(150);
  const Eigen::VectorXd r = Eigen::VectorXd::Random(A.rows());
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  seep::AmgVCycle one(A);
  const Eigen::VectorXd z1 = apply(one, r);
  omp_set_num_threads(2);
  seep::AmgVCycle two(A);
  const Eigen::VectorXd z2 = apply(two, r);
  omp_set_num_threads(threads);
  EXPECT_EQ((z1 - z2).cwiseAbs().maxCoeff(), 0.0);
}

TEST(AmgVCycle, StaysSymmetricPositiveDefiniteOnALaterMatrix) {
  // The finest level on another matrix than the setup's (values 5% off, and rows the setup
  // did not have: the first 40 of the later matrix, matched to none): still a symmetric
  // positive definite operator, so still a CG preconditioner, and still a multigrid cycle.
  seep::SparseMatrix A = laplacian(150);
  seep::AmgVCycle cycle(A);
  const seep::SparseMatrix later = later_laplacian(150);
  cycle.set_finest(later, rows_matched_after(later.rows(), 40));
  expect_symmetric_positive_definite(cycle, later.rows(), 5);
  expect_multigrid_reduction(cycle, later);
}

TEST(AmgVCycle, RebuiltFromItsLevelsIsTheSameCycle) {
  // What a checkpoint carries (the levels, not the setup's matrix) gives the same numbers.
  seep::SparseMatrix A = laplacian(150);
  seep::AmgVCycle set_up(A);
  EXPECT_EQ(set_up.operators().front().rows, 0); // the finest level is not kept
  seep::AmgVCycle rebuilt(set_up.operators(), set_up.interpolations());
  rebuilt.set_finest(A, rows_matched_after(A.rows(), 0));
  const Eigen::VectorXd r = Eigen::VectorXd::Random(A.rows());
  EXPECT_EQ((apply(set_up, r) - apply(rebuilt, r)).cwiseAbs().maxCoeff(), 0.0);
  // Levels that do not fit together are refused.
  auto interpolations = set_up.interpolations();
  interpolations[1].cols += 1;
  EXPECT_THROW(seep::AmgVCycle(set_up.operators(), interpolations), std::invalid_argument);
  interpolations.pop_back();
  EXPECT_THROW(seep::AmgVCycle(set_up.operators(), interpolations), std::invalid_argument);
  auto operators = set_up.operators();
  operators[2].col.back() = operators[2].cols;
  EXPECT_THROW(seep::AmgVCycle(operators, set_up.interpolations()), std::invalid_argument);
  // A row that names a column twice (the cycle reads its rows sorted, each column once).
  operators = set_up.operators();
  operators[1].col[1] = operators[1].col[0];
  EXPECT_THROW(seep::AmgVCycle(operators, set_up.interpolations()), std::invalid_argument);
}

TEST(AmgVCycle, LeavesTheMatrixAsItWas) {
  // hypre's setup reads A's own arrays, its rows reordered for it: afterwards A is as given,
  // entry for entry; a row without a diagonal is refused before anything moves.
  seep::SparseMatrix A = laplacian(150);
  const seep::SparseMatrix given = A;
  seep::AmgVCycle cycle(A);
  auto same = [](const seep::SparseMatrix& a, const seep::SparseMatrix& b) {
    return std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr()) &&
           std::equal(a.valuePtr(), a.valuePtr() + a.nonZeros(), b.valuePtr());
  };
  EXPECT_TRUE(same(A, given));
  A.coeffRef(70, 70) = 0.0;
  A.prune(0.0);
  const seep::SparseMatrix pruned = A;
  EXPECT_THROW(seep::AmgVCycle{A}, std::runtime_error);
  EXPECT_TRUE(same(A, pruned));
}

TEST(AmgVCycle, PostSmootherFormsTheProductWithTheResult) {
  // With Az the post-smoother also forms A z as it sweeps (CG's product, without a pass of its
  // own): the same z to the bit, and A z to round-off, across the Gauss-Seidel blocks (27k
  // and 22.5k rows: several) and on a later matrix with rows the setup did not have; on a
  // matrix of one level (no coarse level: A z from a plain product) as well.
  auto expect_product = [](seep::AmgVCycle& cycle, const seep::SparseMatrix& A) {
    const Eigen::VectorXd r = Eigen::VectorXd::Random(A.rows());
    Eigen::VectorXd z, Az;
    cycle.apply(r, z, &Az);
    EXPECT_EQ((z - apply(cycle, r)).cwiseAbs().maxCoeff(), 0.0);
    const Eigen::VectorXd exact = A * z;
    EXPECT_LT((Az - exact).norm(), 1e-13 * exact.norm());
  };
  seep::SparseMatrix A3 = laplacian_3d(30);
  seep::AmgVCycle cycle3(A3, seep::AmgSettings{1});
  expect_product(cycle3, A3);
  seep::SparseMatrix A = laplacian(150);
  seep::AmgVCycle cycle(A);
  const seep::SparseMatrix later = later_laplacian(150);
  cycle.set_finest(later, rows_matched_after(later.rows(), 40));
  expect_product(cycle, later);
  seep::SparseMatrix tiny = laplacian(1); // one row: hypre sets up no coarse level
  seep::AmgVCycle one_level(tiny);
  EXPECT_EQ(one_level.levels(), 1);
  expect_product(one_level, tiny);
}

TEST(AmgVCycle, RefusesAFinestMatrixWithUnsortedRows) {
  // The sweeps read each row's entries by where its diagonal and its block's columns stand,
  // which takes rows sorted by column.
  seep::SparseMatrix A = laplacian(150);
  seep::AmgVCycle cycle(A);
  seep::SparseMatrix unsorted = A;
  const int first = unsorted.outerIndexPtr()[500];
  std::swap(unsorted.innerIndexPtr()[first], unsorted.innerIndexPtr()[first + 1]);
  EXPECT_THROW(cycle.set_finest(unsorted, rows_matched_after(A.rows(), 0)), std::logic_error);
}
