// Kernel normalisation (integral of W over its support = 1) and gradient (dW/dr against a
// central difference) for both kernels in 1D, 2D and 3D.
#include "seep/kernels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using seep::Kernel;
using seep::KernelType;

// Radial integral of W: int_0^2h W(r) * (surface of the unit sphere) r^(dim-1) dr, Simpson rule.
template <int Dim> double integral(const Kernel<Dim>& k) {
  const int n = 20000;
  const double b = k.support(), step = b / n;
  auto f = [&](double r) {
    if constexpr (Dim == 1)
      return 2.0 * k.value(r);
    else if constexpr (Dim == 2)
      return 2.0 * std::numbers::pi * r * k.value(r);
    else
      return 4.0 * std::numbers::pi * r * r * k.value(r);
  };
  double s = f(0) + f(b);
  for (int i = 1; i < n; ++i)
    s += (i % 2 ? 4.0 : 2.0) * f(i * step);
  return s * step / 3.0;
}

template <int Dim> void check_kernel(KernelType type) {
  for (double h : {0.01, 0.37, 2.0}) {
    const Kernel<Dim> k(type, h);
    EXPECT_NEAR(integral(k), 1.0, 1e-9) << "dim " << Dim << " h " << h;
    EXPECT_EQ(k.value(2.0 * h), 0.0);
    EXPECT_EQ(k.derivative(2.0 * h + 1e-12), 0.0);
    for (double q : {0.1, 0.5, 0.99, 1.01, 1.5, 1.9}) {
      const double r = q * h, e = 1e-6 * h;
      const double fd = (k.value(r + e) - k.value(r - e)) / (2 * e);
      EXPECT_NEAR(k.derivative(r), fd, 1e-6 * std::abs(k.value(0)) / h) << "q " << q;
      EXPECT_LT(k.derivative(r), 0.0);
    }
  }
}

TEST(Kernel, CubicSplineNormalisedWithExactGradient1D) {
  check_kernel<1>(KernelType::cubic_spline);
}
TEST(Kernel, CubicSplineNormalisedWithExactGradient2D) {
  check_kernel<2>(KernelType::cubic_spline);
}
TEST(Kernel, CubicSplineNormalisedWithExactGradient3D) {
  check_kernel<3>(KernelType::cubic_spline);
}
TEST(Kernel, WendlandC2NormalisedWithExactGradient1D) {
  check_kernel<1>(KernelType::wendland_c2);
}
TEST(Kernel, WendlandC2NormalisedWithExactGradient2D) {
  check_kernel<2>(KernelType::wendland_c2);
}
TEST(Kernel, WendlandC2NormalisedWithExactGradient3D) {
  check_kernel<3>(KernelType::wendland_c2);
}

TEST(Kernel, CubicSplineValuesFromTheLiterature) {
  // Monaghan & Lattanzio (1985), 2D: W(0) = 10/(7 pi h^2); W(h) = sigma/4.
  const Kernel<2> k(KernelType::cubic_spline, 1.0);
  EXPECT_NEAR(k.value(0.0), 10.0 / (7.0 * std::numbers::pi), 1e-15);
  EXPECT_NEAR(k.value(1.0), 10.0 / (7.0 * std::numbers::pi) / 4.0, 1e-15);
}

} // namespace
