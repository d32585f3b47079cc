// The drag law: coefficients from their formulas, the exact inversion against the forward
// law, the Darcy limit, Newton's differential conductivity against a difference quotient.
#include "seep/reference/forchheimer_law.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace seep::reference;

namespace {
PorousMaterial kasama_material() {
  PorousMaterial m;
  m.porosity = 0.45;
  m.d50 = 0.010;
  m.drag_law = "irmay";
  return with_named_coefficients(m);
}
} // namespace

TEST(ForchheimerLaw, CoefficientsFollowTheirFormulas) {
  const ForchheimerLaw law(kasama_material());
  const double eps = 0.45, d = 0.010, nu = 1e-6;
  EXPECT_NEAR(law.a(), 100.0 * nu * 0.55 * 0.55 / (eps * eps * eps * d * d), 1e-12 * law.a());
  EXPECT_NEAR(law.b(), 1.1 * 0.55 / (eps * eps * eps * d), 1e-12 * law.b());
  EXPECT_NEAR(law.c(), 9.81 / eps, 1e-14);
  EXPECT_NEAR(law.darcy_conductivity(), 9.81 / (eps * law.a()), 1e-12);
  // The Kasama-type material: a = 3.320 1/s, b = 663.9 1/m.
  EXPECT_NEAR(law.a(), 3.3196, 1e-4);
  EXPECT_NEAR(law.b(), 663.92, 1e-2);
}

TEST(ForchheimerLaw, NamedLawsSetTheirConstants) {
  PorousMaterial m = kasama_material();
  m.drag_law = "ergun";
  m = with_named_coefficients(m);
  EXPECT_EQ(m.alpha_c, 150.0);
  EXPECT_EQ(m.beta_c, 1.75);
  m.drag_law = "van_gent";
  m = with_named_coefficients(m);
  EXPECT_EQ(m.alpha_c, 1000.0);
  EXPECT_EQ(m.beta_c, 1.1);
  m.drag_law = "custom";
  m.alpha_c = 42.0;
  m.beta_c = 0.0;
  m = with_named_coefficients(m);
  EXPECT_EQ(m.alpha_c, 42.0);
  m.drag_law = "darcy";
  EXPECT_THROW(with_named_coefficients(m), InputError);
  m = kasama_material();
  m.porosity = 1.0;
  EXPECT_THROW(with_named_coefficients(m), InputError);
}

TEST(ForchheimerLaw, InversionReproducesTheForwardLaw) {
  const ForchheimerLaw law(kasama_material());
  for (double s = 1e-10; s < 100.0; s *= 3.7) {
    const double v = law.speed(s);
    EXPECT_NEAR(law.gradient(v), s, 1e-13 * s) << "s = " << s;
    // Closed form of the brief: (-a + sqrt(a^2 + 4 b (g/eps) s)) / (2 b), fine where no
    // cancellation occurs.
    if (law.b() * law.c() * s > 1e-3 * law.a() * law.a()) {
      EXPECT_NEAR(v,
                  (-law.a() + std::sqrt(law.a() * law.a() + 4.0 * law.b() * law.c() * s)) /
                      (2.0 * law.b()),
                  1e-12 * v);
    }
  }
}

TEST(ForchheimerLaw, DarcyLimitAtSmallGradients) {
  const ForchheimerLaw law(kasama_material());
  const double s = 1e-12;
  EXPECT_NEAR(law.conductivity(s), law.darcy_conductivity(), 1e-8 * law.darcy_conductivity());
  EXPECT_EQ(law.conductivity(0.0), law.darcy_conductivity());
  PorousMaterial darcy = kasama_material();
  darcy.drag_law = "custom";
  darcy.alpha_c = 100.0;
  darcy.beta_c = 0.0;
  const ForchheimerLaw linear(with_named_coefficients(darcy));
  EXPECT_DOUBLE_EQ(linear.conductivity(5.0), linear.darcy_conductivity());
}

TEST(ForchheimerLaw, DifferentialConductivityIsTheDerivativeOfTheSpeed) {
  const ForchheimerLaw law(kasama_material());
  for (double s : {1e-6, 1e-3, 0.05, 0.5, 3.0}) {
    const double ds = 1e-6 * s;
    const double fd = (law.speed(s + ds) - law.speed(s - ds)) / (2.0 * ds);
    EXPECT_NEAR(law.differential_conductivity(s), fd, 1e-7 * fd) << "s = " << s;
    EXPECT_LE(law.differential_conductivity(s), law.conductivity(s)); // convex energy, K falls
  }
}

TEST(ForchheimerLaw, TerzaghiCriticalGradient) {
  // Gs = 2.03, eps = 0.45: e = 0.818, i_c = 1.03 / 1.818 = 0.5665.
  EXPECT_NEAR(critical_gradient(2.03, 0.45), 0.5665, 5e-5);
}
