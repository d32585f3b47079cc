// The drag coefficients of the unified equation: the paper's form against the laws' own
// (head-loss) form, and that the porosity field hands the chosen form to the solver.
#include "seep/porous_media.hpp"
#include "small_tank_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

constexpr double kEps = 0.49, kD50 = 0.0159, kNu = 1.0e-6, kG = 9.81, kC = 0.34;

// Ergun's head loss as published, for the Darcy velocity v:
// -dh/ds = 150 nu (1-eps)^2/(g eps^3 D50^2) v + 1.75 (1-eps)/(g eps^3 D50) v^2.
double ergun_head_loss(double v) {
  const double e3 = kEps * kEps * kEps;
  return (150.0 * kNu * (1 - kEps) * (1 - kEps) / (e3 * kD50 * kD50) * v +
          1.75 * (1 - kEps) / (e3 * kD50) * v * v) /
         kG;
}

// The model's steady head loss (method-notes section 1): -dh/ds = (eps/g)(a v + b v^2).
double model_head_loss(const seep::PorousCoefficients& c, double v) {
  return c.eps / kG * (c.a * v + c.b * v * v);
}

} // namespace

TEST(PorousMedia, HeadLossFormGivesThePublishedHeadLoss) {
  const auto paper = seep::porous_coefficients(kEps, kD50, {150.0, 1.75, false}, kNu, kC);
  const auto own = seep::porous_coefficients(kEps, kD50, {150.0, 1.75, true}, kNu, kC);
  for (double v : {1e-3, 0.05, 0.5}) {
    const double published = ergun_head_loss(v);
    EXPECT_NEAR(model_head_loss(own, v), published, 1e-12 * published) << "v = " << v;
    // The paper's eq. 3 as written: the same constants give eps times the published loss.
    EXPECT_NEAR(model_head_loss(paper, v), kEps * published, 1e-12 * published) << "v = " << v;
  }
  EXPECT_EQ(own.cr, paper.cr); // the form changes the drag only, not the inertia
  const auto water = seep::porous_coefficients(1.0, kD50, {150.0, 1.75, true}, kNu, kC);
  EXPECT_EQ(water.a, 0.0);
  EXPECT_EQ(water.b, 0.0);
}

TEST(PorousMedia, FieldTakesTheRegionsDragForm) {
  seep::Scene s = seep::test::small_tank();
  seep::PorousRegion block;
  block.region.lo = {0.1, 0.0};
  block.region.hi = {0.3, 0.2};
  block.porosity = kEps;
  block.d50 = kD50;
  block.drag_law = seep::DragConstants::ergun;
  block.alpha_c = 150.0;
  block.beta_c = 1.75;
  s.porous = {block};
  s.nu = kNu;
  s.added_mass_coefficient = kC;
  const seep::Kernel<2> kernel(seep::KernelType::cubic_spline, 1.2 * s.dx);
  const seep::Vec<2> inside(0.2, 0.1); // 5 dx from every face: the sharp values
  for (const auto profile :
       {seep::PorosityProfile::sharp, seep::PorosityProfile::smoothed_resistance}) {
    s.porosity_profile = profile;
    s.porous[0].drag_form = seep::DragForm::paper;
    const auto paper = seep::PorosityField<2>(s, kernel).coefficients(inside);
    s.porous[0].drag_form = seep::DragForm::head_loss;
    const auto own = seep::PorosityField<2>(s, kernel).coefficients(inside);
    EXPECT_NEAR(own.a, paper.a / kEps, 1e-9 * own.a) << seep::name_of(profile);
    EXPECT_NEAR(own.b, paper.b / kEps, 1e-9 * own.b) << seep::name_of(profile);
    EXPECT_NEAR(model_head_loss(own, 0.1), ergun_head_loss(0.1), 1e-9) << seep::name_of(profile);
  }
}
