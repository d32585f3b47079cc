// The three-grid GCI arithmetic: exact power laws, Celik et al. (2008) Table 1's worked
// example, and the statuses for oscillating, diverging and grid-independent sequences.
#include "seep/reference/grid_convergence.hpp"

#include "seep/reference/forchheimer_law.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace seep::reference;

TEST(GridConvergence, RecoversAnExactSecondOrderLaw) {
  const auto phi = [](double h) { return 1.0 + 0.3 * h * h; };
  const GciEstimate g = three_grid_gci(0.1, 0.2, 0.4, phi(0.1), phi(0.2), phi(0.4));
  EXPECT_EQ(g.status, "ok");
  EXPECT_NEAR(*g.order, 2.0, 1e-10);
  EXPECT_NEAR(*g.extrapolated, 1.0, 1e-12);
  EXPECT_NEAR(*g.gci_fine_abs, 1.25 * (phi(0.2) - phi(0.1)) / 3.0, 1e-14);
  EXPECT_NEAR(*g.asymptotic_ratio_formal, 1.0, 1e-10);
  EXPECT_NEAR(*g.asymptotic_ratio, phi(0.1) / phi(0.2), 1e-10);
}

TEST(GridConvergence, NonConstantRatioByFixedPointIteration) {
  const auto phi = [](double h) { return 2.0 - 0.5 * std::pow(h, 1.5); };
  const double h1 = 0.1, h2 = 0.15, h3 = 0.24; // r21 = 1.5, r32 = 1.6
  const GciEstimate g = three_grid_gci(h1, h2, h3, phi(h1), phi(h2), phi(h3));
  EXPECT_NEAR(*g.order, 1.5, 1e-9);
  EXPECT_NEAR(*g.extrapolated, 2.0, 1e-10);
}

TEST(GridConvergence, CelikTable1Example) {
  // Celik et al. (2008), Table 1, phi = dimensionless reattachment length: N = 18000, 8000,
  // 4500 cells; p = 1.53, phi_ext = 6.1685, e_a = 1.5%, e_ext = 1.7%, GCI_fine = 2.2%.
  const double r21 = std::sqrt(18000.0 / 8000.0), r32 = std::sqrt(8000.0 / 4500.0);
  const GciEstimate g = three_grid_gci(1.0, r21, r21 * r32, 6.063, 5.972, 5.863);
  EXPECT_NEAR(*g.order, 1.53, 0.005);
  EXPECT_NEAR(*g.extrapolated, 6.1685, 5e-5);
  EXPECT_NEAR(*g.approximate_error_rel, 0.015, 5e-4);
  EXPECT_NEAR(*g.extrapolated_error_rel, 0.017, 5e-4);
  EXPECT_NEAR(*g.gci_fine_rel, 0.022, 5e-4);
}

TEST(GridConvergence, Statuses) {
  EXPECT_EQ(three_grid_gci(1, 2, 4, 1.0, 1.1, 0.9).status, "oscillatory");
  const GciEstimate diverging = three_grid_gci(1, 2, 4, 1.0, 1.2, 1.3);
  EXPECT_EQ(diverging.status, "diverging");
  EXPECT_FALSE(diverging.gci_fine_abs.has_value());
  const GciEstimate flat = three_grid_gci(1, 2, 4, 1.0, 1.0 + 1e-15, 1.0, 1e-12);
  EXPECT_EQ(flat.status, "grid_independent");
  EXPECT_NEAR(*flat.gci_fine_abs, 1.25e-12, 1e-20);
  EXPECT_EQ(three_grid_gci(1, 2, 4, 1.0, 1.0, 1.1, 1e-12).status, "undetermined");
  EXPECT_THROW(three_grid_gci(2, 1, 4, 1, 1, 1), InputError);
}
