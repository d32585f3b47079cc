// Operator exactness on regular lattices: the corrected gradient is exact for linear fields
// everywhere (even where the support is cut), the Morris Laplacian of a linear field vanishes
// in the interior, and the lattice number density equals n_0 there.
#include "seep/scene_builder.hpp"
#include "seep/sph_operators.hpp"

#include <gtest/gtest.h>

namespace {

template <int Dim> struct Lattice {
  std::vector<seep::Vec<Dim>> x;
  seep::Kernel<Dim> kernel{seep::KernelType::cubic_spline, 1.2 * 0.1};
  seep::PeriodicBox<Dim> box;
  seep::NeighborList list;
  seep::PairData<Dim> pairs;
  std::vector<double> volume;
  double dx = 0.1;
  int cells = 12;

  Lattice() {
    std::array<int, Dim> k{};
    while (true) {
      seep::Vec<Dim> p;
      for (int d = 0; d < Dim; ++d)
        p[d] = (k[d] + 0.5) * dx;
      x.push_back(p);
      int d = 0;
      while (d < Dim && ++k[d] >= cells)
        k[d++] = 0;
      if (d == Dim) break;
    }
    seep::CellListSearch<Dim> search(kernel.support(), box);
    list = search.build(x);
    pairs.compute(list, x, box, kernel);
    volume.assign(x.size(), 1.0 / seep::lattice_number_density(kernel, dx));
  }

  // Interior: the whole kernel support lies inside the lattice.
  bool interior(std::size_t i) const {
    for (int d = 0; d < Dim; ++d)
      if (x[i][d] < kernel.support() + dx || x[i][d] > cells * dx - kernel.support() - dx)
        return false;
    return true;
  }
};

template <int Dim> void check_linear_exactness() {
  Lattice<Dim> lat;
  seep::Vec<Dim> a;
  for (int d = 0; d < Dim; ++d)
    a[d] = 1.5 - 0.7 * d;
  std::vector<double> f(lat.x.size());
  for (std::size_t i = 0; i < f.size(); ++i)
    f[i] = 3.0 + a.dot(lat.x[i]);
  const auto L = seep::gradient_correction(lat.list, lat.pairs, lat.volume);
  const auto n = seep::number_density(lat.list, lat.pairs, lat.kernel);
  const double n0 = seep::lattice_number_density(lat.kernel, lat.dx);
  const double eta2 = 0.01 * lat.kernel.h() * lat.kernel.h();
  int interior = 0;
  double moment = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const auto i64 = static_cast<std::int64_t>(i);
    const auto g = seep::gradient_difference(i64, lat.list, lat.pairs, lat.volume,
                                             std::span<const double>(f), &L[i]);
    EXPECT_LT((g - a).norm(), 1e-10 * a.norm()) << "corrected gradient at " << i;
    if (!lat.interior(i)) continue;
    ++interior;
    EXPECT_NEAR(n[i], n0, 1e-12 * n0);
    const double lap =
        seep::laplacian(i64, lat.list, lat.pairs, lat.volume, std::span<const double>(f), eta2);
    EXPECT_NEAR(lap, 0.0, 1e-9 * a.norm() / lat.dx);
    // Uncorrected gradient on the full lattice: exactly m a, m the lattice moment
    // sum_j V_j (dW/dr) r_x^2 / r, the same for every interior particle by symmetry.
    const auto g0 =
        seep::gradient_difference(i64, lat.list, lat.pairs, lat.volume, std::span<const double>(f));
    if (interior == 1) moment = g0.dot(a) / a.squaredNorm();
    EXPECT_LT((g0 - moment * a).norm(), 1e-10 * a.norm());
  }
  EXPECT_GT(interior, 0);
  // The cubic spline's lattice moment at h/dx = 1.2 is within 3% of 1 (2D ~0.1%, 3D ~1.9%):
  // the uncorrected operator's constant error on a perfect lattice.
  EXPECT_NEAR(moment, 1.0, 0.03);
}

TEST(SphOperators, LinearFieldsExactOnLattice2D) {
  check_linear_exactness<2>();
}
TEST(SphOperators, LinearFieldsExactOnLattice3D) {
  check_linear_exactness<3>();
}

// lap(|x|^2) = 2 dim. On a lattice the Morris form is low by the lattice moment m2 (the eta
// regularisation and the quadrature at fixed h/dx): m2 is exactly that factor, so dividing by
// it makes the quadratic exact to round-off, in 2D and 3D (m2 = 0.980925 at h = 1.2 dx in 2D,
// as the PPE manufactured case measures).
template <int Dim> void laplacian_moment_normalises_quadratic() {
  Lattice<Dim> lat;
  const double m2 = seep::lattice_laplacian_moment(lat.kernel, lat.dx);
  EXPECT_GT(m2, 0.95);
  EXPECT_LT(m2, 1.0);
  std::vector<double> f(lat.x.size());
  for (std::size_t i = 0; i < f.size(); ++i)
    f[i] = lat.x[i].squaredNorm();
  const double eta2 = 0.01 * lat.kernel.h() * lat.kernel.h();
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!lat.interior(i)) continue;
    const double lap = seep::laplacian(static_cast<std::int64_t>(i), lat.list, lat.pairs,
                                       lat.volume, std::span<const double>(f), eta2);
    EXPECT_NEAR(lap / m2, 2.0 * Dim, 1e-10);
  }
}
// A list a little longer than the last (the pair count drifts from step to step) is computed
// without doubling the pairs' storage (a doubled array, with the old copied beside it, was
// 168 MB of the 3D run's peak at 390k particles), and to the same values as fresh pairs.
TEST(SphOperators, PairsOnALongerListKeepAFewPercentInHand) {
  Lattice<2> lat;
  std::vector<seep::Vec<2>> x = lat.x; // two particles more, in the middle
  x.push_back(seep::Vec<2>(0.53, 0.61));
  x.push_back(seep::Vec<2>(0.67, 0.49));
  seep::CellListSearch<2> search(lat.kernel.support(), lat.box);
  const seep::NeighborList longer = search.build(x);
  const std::size_t m = longer.index.size();
  ASSERT_GT(m, lat.list.index.size());
  ASSERT_LT(m, lat.list.index.size() + lat.list.index.size() / 20);
  lat.pairs.compute(longer, x, lat.box, lat.kernel);
  EXPECT_EQ(lat.pairs.slope.size(), m);
  EXPECT_LE(lat.pairs.slope.capacity(), m + m / 20);
  seep::PairData<2> fresh;
  fresh.compute(longer, x, lat.box, lat.kernel);
  EXPECT_EQ(lat.pairs.slope, fresh.slope);
}

TEST(SphOperators, LatticeLaplacianMomentNormalisesQuadratic2D) {
  laplacian_moment_normalises_quadratic<2>();
  EXPECT_NEAR(
      seep::lattice_laplacian_moment(seep::Kernel<2>(seep::KernelType::cubic_spline, 1.2), 1.0),
      0.980925, 1e-6);
}
TEST(SphOperators, LatticeLaplacianMomentNormalisesQuadratic3D) {
  laplacian_moment_normalises_quadratic<3>();
}

TEST(SphOperators, DivergenceOfLinearVelocity2D) {
  Lattice<2> lat;
  std::vector<seep::Vec<2>> v(lat.x.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = seep::Vec<2>(2.0 * lat.x[i][0], -0.5 * lat.x[i][1]);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!lat.interior(i)) continue;
    const double div = seep::divergence(static_cast<std::int64_t>(i), lat.list, lat.pairs,
                                        lat.volume, std::span<const seep::Vec<2>>(v));
    EXPECT_NEAR(div, 1.5, 1.5e-2);
  }
}

TEST(SphOperators, SymmetricGradientOfConstantVanishesInInterior) {
  Lattice<2> lat;
  std::vector<double> f(lat.x.size(), 7.0), m(lat.x.size(), 1.0), rho(lat.x.size(), 1.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!lat.interior(i)) continue;
    const auto g = seep::gradient_symmetric(
        static_cast<std::int64_t>(i), lat.list, lat.pairs, std::span<const double>(m),
        std::span<const double>(rho), std::span<const double>(f));
    EXPECT_LT(g.norm(), 1e-9);
  }
}

TEST(SphOperators, SmagorinskyViscosityOfSimpleShear) {
  // u = (gamma y, 0): S_xy = gamma/2, |S| = sqrt(2 S:S) = gamma, so nu_T = (Cs dx)^2 gamma
  // exactly (the corrected gradient is exact for linear fields), also at the lattice edge.
  Lattice<2> lat;
  const double gamma = 3.0, length = 0.12 * lat.dx;
  std::vector<seep::Vec<2>> v(lat.x.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = seep::Vec<2>(gamma * lat.x[i][1], 0.0);
  const auto L = seep::gradient_correction(lat.list, lat.pairs, lat.volume);
  const auto nu_t = seep::smagorinsky_viscosity(lat.list, lat.pairs, lat.volume,
                                                std::span<const seep::Vec<2>>(v), L, length);
  for (double nu : nu_t)
    EXPECT_NEAR(nu, length * length * gamma, 1e-9 * length * length * gamma);
  // Rigid translation: no strain, no eddy viscosity.
  std::fill(v.begin(), v.end(), seep::Vec<2>(1.0, -2.0));
  const auto still = seep::smagorinsky_viscosity(lat.list, lat.pairs, lat.volume,
                                                 std::span<const seep::Vec<2>>(v), L, length);
  for (double nu : still)
    EXPECT_NEAR(nu, 0.0, 1e-15);
}

} // namespace
