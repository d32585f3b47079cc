// Corrected operators on disordered particles: the least-squares (LSMPS) Laplacian is exact for
// quadratic fields and the corrected divergence for linear fields, on a lattice perturbed by
// 25% of dx, with summation-density volumes, in 2D and 3D.
#include "seep/sph_operators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

template <int Dim> struct PerturbedLattice {
  double dx = 0.1;
  int cells = 12;
  seep::Kernel<Dim> kernel{seep::KernelType::cubic_spline, 1.2 * 0.1};
  seep::PeriodicBox<Dim> box; // not periodic: the test uses particles away from the edges
  std::vector<seep::Vec<Dim>> x;
  seep::NeighborList list;
  seep::PairData<Dim> pairs;
  std::vector<double> volume;

  explicit PerturbedLattice(double amplitude) {
    std::mt19937 gen(12345);
    std::array<int, Dim> k{};
    while (true) {
      seep::Vec<Dim> p;
      for (int d = 0; d < Dim; ++d) {
        const double u = (gen() + 0.5) / 4294967296.0; // uniform in (0, 1)
        p[d] = (k[d] + 0.5 + amplitude * (2.0 * u - 1.0)) * dx;
      }
      x.push_back(p);
      int d = 0;
      while (d < Dim && ++k[d] >= cells)
        k[d++] = 0;
      if (d == Dim) break;
    }
    seep::CellListSearch<Dim> search(kernel.support(), box);
    list = search.build(x);
    pairs.compute(list, x, box, kernel);
    const auto n = seep::number_density(list, pairs, kernel);
    for (double ni : n)
      volume.push_back(1.0 / ni);
  }

  // The whole kernel support lies inside the particle cloud.
  bool interior(std::size_t i) const {
    for (int d = 0; d < Dim; ++d)
      if (x[i][d] < kernel.support() + dx || x[i][d] > cells * dx - kernel.support() - dx)
        return false;
    return true;
  }
};

template <int Dim> void check_quadratic_laplacian() {
  PerturbedLattice<Dim> lat(0.25);
  // f = 1 + a.x + x^T B x with a full symmetric B: lap f = 2 trace(B).
  seep::Vec<Dim> a;
  seep::Mat<Dim> B;
  for (int d = 0; d < Dim; ++d) {
    a[d] = 0.8 - 0.3 * d;
    for (int e = 0; e < Dim; ++e)
      B(d, e) = d == e ? 1.0 + 0.5 * d : 0.3 + 0.1 * (d + e);
  }
  const double exact = 2.0 * B.trace();
  std::vector<double> f(lat.x.size());
  for (std::size_t i = 0; i < f.size(); ++i)
    f[i] = 1.0 + a.dot(lat.x[i]) + lat.x[i].dot(B * lat.x[i]);
  const auto weights = seep::least_squares_laplacian_weights(lat.list, lat.pairs);
  int interior = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!lat.interior(i)) continue;
    ++interior;
    const double lap = seep::laplacian_least_squares(static_cast<std::int64_t>(i), lat.list,
                                                     weights, std::span<const double>(f));
    EXPECT_NEAR(lap, exact, 1e-10 * std::abs(exact)) << "particle " << i;
  }
  EXPECT_GT(interior, 0);
}

TEST(CorrectedOperators, LeastSquaresLaplacianExactForQuadratic2D) {
  check_quadratic_laplacian<2>();
}
TEST(CorrectedOperators, LeastSquaresLaplacianExactForQuadratic3D) {
  check_quadratic_laplacian<3>();
}

template <int Dim> void check_linear_divergence() {
  PerturbedLattice<Dim> lat(0.25);
  // v = c + A x: div v = trace(A).
  seep::Vec<Dim> c;
  seep::Mat<Dim> A;
  for (int d = 0; d < Dim; ++d) {
    c[d] = 0.5 + d;
    for (int e = 0; e < Dim; ++e)
      A(d, e) = d == e ? 2.0 - 1.5 * d : 0.7 - 0.2 * (d - e);
  }
  std::vector<seep::Vec<Dim>> v(lat.x.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = c + A * lat.x[i];
  const auto L = seep::gradient_correction(lat.list, lat.pairs, lat.volume);
  int interior = 0;
  double worst_uncorrected = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!lat.interior(i)) continue;
    ++interior;
    const auto i64 = static_cast<std::int64_t>(i);
    const std::span<const seep::Vec<Dim>> vs(v);
    const double div = seep::divergence_corrected(i64, lat.list, lat.pairs, lat.volume, vs, L[i]);
    EXPECT_NEAR(div, A.trace(), 1e-10 * A.norm()) << "particle " << i;
    worst_uncorrected =
        std::max(worst_uncorrected,
                 std::abs(seep::divergence(i64, lat.list, lat.pairs, lat.volume, vs) - A.trace()));
  }
  EXPECT_GT(interior, 0);
  // The uncorrected form is not exact on disordered particles (what the correction is for).
  EXPECT_GT(worst_uncorrected, 1e-3 * A.norm());
}

TEST(CorrectedOperators, CorrectedDivergenceExactForLinear2D) {
  check_linear_divergence<2>();
}
TEST(CorrectedOperators, CorrectedDivergenceExactForLinear3D) {
  check_linear_divergence<3>();
}

TEST(CorrectedOperators, LeastSquaresLaplacianIllPosedIsNaN) {
  // Three collinear points: no quadratic fit in 2D, so the Laplacian is NaN, not a number.
  const seep::Kernel<2> kernel(seep::KernelType::cubic_spline, 1.0);
  const seep::PeriodicBox<2> box;
  const std::vector<seep::Vec<2>> x{{0.0, 0.0}, {0.5, 0.0}, {1.0, 0.0}};
  seep::CellListSearch<2> search(kernel.support(), box);
  const auto list = search.build(x);
  seep::PairData<2> pairs;
  pairs.compute(list, x, box, kernel);
  const auto weights = seep::least_squares_laplacian_weights(list, pairs);
  const std::vector<double> f{0.0, 0.25, 1.0};
  EXPECT_TRUE(std::isnan(seep::laplacian_least_squares(1, list, weights, f)));
}

} // namespace
