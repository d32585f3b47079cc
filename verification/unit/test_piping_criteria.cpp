// The piping criteria (piping_criteria.hpp) on a hand-made marker series: a 3 x 4 lattice of
// spacing 0.1 (cells centred at x 0.05..0.25, z 0.05..0.35) and a gauge, with prescribed
// gradients; what each criterion compares with i_c and the state it gives.
#include "../../validation/kasama/piping_by_criterion.hpp"
#include "seep/piping_criteria.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

constexpr double kIc = 0.5665; // (2.03 - 1)(1 - 0.45)

// Markers: the gauge "G" at (0.14, 0.17) first, then the lattice M1..M12 column by column.
seep::MarkerSeries lattice_series() {
  seep::MarkerSeries s;
  s.dim = 2;
  auto push = [&](const std::string& name, double x, double z, bool gauge) {
    s.names.push_back(name);
    s.is_gauge.push_back(gauge);
    s.positions.push_back(x);
    s.positions.push_back(z);
    s.critical_gradient.push_back(kIc);
    s.area.push_back(gauge ? 0.0 : 0.01);
  };
  push("G", 0.14, 0.17, true);
  int n = 0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 4; ++r)
      push("M" + std::to_string(++n), 0.05 + 0.1 * c, 0.05 + 0.1 * r, false);
  return s;
}

// One sample: every marker wet (head 0) with gradient (gx, gz) given per marker.
seep::MarkerFields one_sample(const std::vector<std::pair<double, double>>& gradient) {
  seep::MarkerFields f;
  for (const auto& [gx, gz] : gradient) {
    f.head.push_back(0.0);
    f.gradient.push_back(gx);
    f.gradient.push_back(gz);
  }
  return f;
}

TEST(PipingCriteria, MagnitudeReadsAnyDirectionUpwardOnlyTheUpwardComponent) {
  const seep::MarkerSeries s = lattice_series();
  // Horizontal flow of gradient 0.8, downward 0.8, upward 0.8 (grad h points down), and a
  // slanted one of |i| = 0.8 whose upward part is 0.48.
  std::vector<std::pair<double, double>> g(s.size(), {0.0, 0.0});
  g[1] = {0.8, 0.0};
  g[2] = {0.0, 0.8};
  g[3] = {0.0, -0.8};
  g[4] = {0.64, -0.48};
  const seep::MarkerFields f = one_sample(g);
  const seep::MagnitudeCriterion magnitude(s);
  const seep::UpwardCriterion upward(s);
  const auto m = magnitude.driving_gradient(f, 0), u = upward.driving_gradient(f, 0);
  for (int j : {1, 2, 3, 4})
    EXPECT_NEAR(m[j], 0.8, 1e-12) << j;
  EXPECT_DOUBLE_EQ(u[1], 0.0);
  EXPECT_DOUBLE_EQ(u[2], -0.8);
  EXPECT_DOUBLE_EQ(u[3], 0.8);
  EXPECT_DOUBLE_EQ(u[4], 0.48);
  const auto mm = seep::movable_under(magnitude, s, f, 0);
  const auto mu = seep::movable_under(upward, s, f, 0);
  EXPECT_EQ(std::vector<std::int8_t>(mm.begin() + 1, mm.begin() + 5),
            (std::vector<std::int8_t>{1, 1, 1, 1}));
  EXPECT_EQ(std::vector<std::int8_t>(mu.begin() + 1, mu.begin() + 5),
            (std::vector<std::int8_t>{0, 0, 1, 0}));
}

TEST(PipingCriteria, HeavePrismIsTheHeadDropToTheExitOverTheDepth) {
  seep::MarkerSeries s = lattice_series();
  // A region whose top is z = 0.4: each marker's prism reaches from it to there.
  for (std::size_t j = 0; j < s.size(); ++j)
    s.prism_depth.push_back(0.4 - s.positions[2 * j + 1]);
  // Head 0.3 at every marker, 0.1 beyond the exit: a drop of 0.2 over depths 0.05..0.35.
  // M1 (depth 0.35): 0.571 > i_c; M2 (0.25): 0.8; the gauge (0.23): 0.870. Its own gradient
  // (zero here) does not enter: the prism is the soil above the marker as a whole.
  std::vector<std::pair<double, double>> g(s.size(), {0.0, 0.0});
  seep::MarkerFields f = one_sample(g);
  f.head.assign(s.size(), 0.3);
  f.exit_head.assign(s.size(), 0.1);
  const seep::HeavePrismCriterion prism(s);
  const auto d = prism.driving_gradient(f, 0);
  EXPECT_NEAR(d[1], 0.2 / 0.35, 1e-12);
  EXPECT_NEAR(d[2], 0.2 / 0.25, 1e-12);
  EXPECT_NEAR(d[0], 0.2 / 0.23, 1e-12);
  EXPECT_EQ(seep::movable_under(prism, s, f, 0)[1], 1);
  // A heavier prism, a smaller drop: 0.19 / 0.35 = 0.543 < i_c, fixed; the upward reading of
  // the same marker with a local gradient of 0.8 upward says movable.
  f.exit_head[1] = 0.11;
  f.gradient[1 * 2 + 1] = -0.8;
  EXPECT_EQ(seep::movable_under(prism, s, f, 0)[1], 0);
  EXPECT_EQ(seep::movable_under(seep::UpwardCriterion(s), s, f, 0)[1], 1);
  // No exit (a solid above) or a dry marker: no reading, fixed.
  f.exit_head[2] = std::nan("");
  f.head[3] = std::nan("");
  EXPECT_TRUE(std::isnan(prism.driving_gradient(f, 0)[2]));
  EXPECT_TRUE(std::isnan(prism.driving_gradient(f, 0)[3]));
  EXPECT_EQ(seep::movable_under(prism, s, f, 0)[2], 0);
  // A series without depths (written before them) has no prism readings.
  s.prism_depth.clear();
  EXPECT_TRUE(std::isnan(seep::HeavePrismCriterion(s).driving_gradient(f, 0)[1]));
}

TEST(PipingCriteria, ReadTheSampleAskedFor) {
  seep::MarkerSeries s = lattice_series();
  const std::size_t m = s.size();
  s.prism_depth.assign(m, 0.5);
  // Two samples: upward gradient 0.3, then 0.6, and the exit heads that go with them.
  seep::MarkerFields f = one_sample(std::vector<std::pair<double, double>>(m, {0.0, -0.3}));
  const seep::MarkerFields twice = one_sample(std::vector<std::pair<double, double>>(m, {0, -0.6}));
  f.head.insert(f.head.end(), twice.head.begin(), twice.head.end());
  f.gradient.insert(f.gradient.end(), twice.gradient.begin(), twice.gradient.end());
  f.exit_head.assign(m, -0.15);
  f.exit_head.insert(f.exit_head.end(), m, -0.3);
  for (seep::PipingCriterion c : {seep::PipingCriterion::magnitude, seep::PipingCriterion::upward,
                                  seep::PipingCriterion::heave_prism}) {
    const auto rule = seep::make_piping_criterion(c, s);
    EXPECT_NEAR(rule->driving_gradient(f, 0)[3], 0.3, 1e-12) << seep::name_of(c);
    EXPECT_NEAR(rule->driving_gradient(f, 1)[3], 0.6, 1e-12) << seep::name_of(c);
    EXPECT_EQ(seep::movable_under(*rule, s, f, 0)[3], 0) << seep::name_of(c);
    EXPECT_EQ(seep::movable_under(*rule, s, f, 1)[3], 1) << seep::name_of(c);
  }
}

// validation/kasama's zone of the reference (one sample): its reading over i_c at every marker
// beside its state, the state movable exactly where that ratio exceeds 1.
TEST(PipingCriteria, TheReferenceZoneGivesItsReadingBesideItsState) {
  seep::MarkerSeries s = lattice_series();
  const std::size_t m = s.size();
  s.prism_depth.assign(m, 0.5);
  // Upward gradient 0.8 at M1 (index 1), 0.3 at M2, downward 0.8 at M3; exit heads for a drop
  // of the same gradient over the 0.5 prism.
  std::vector<std::pair<double, double>> g(m, {0.0, 0.0});
  g[1] = {0.0, -0.8};
  g[2] = {0.0, -0.3};
  g[3] = {0.0, 0.8};
  const seep::MarkerFields f = one_sample(g);
  seep::validation::ReferenceAtMarkers ref;
  ref.head = f.head;
  ref.gradient = f.gradient;
  ref.exit_head.assign(m, 0.0);
  ref.exit_head[1] = -0.4, ref.exit_head[2] = -0.15, ref.exit_head[3] = 0.4;
  const seep::MarkerFields none; // no ISPH samples: the reference alone
  for (seep::PipingCriterion c : {seep::PipingCriterion::magnitude, seep::PipingCriterion::upward,
                                  seep::PipingCriterion::heave_prism}) {
    const seep::validation::PipingZone z = seep::validation::piping_zone(c, s, none, ref);
    const double at_m3 = c == seep::PipingCriterion::magnitude ? 0.8 : -0.8;
    EXPECT_NEAR(z.reference_ratio[1], 0.8 / kIc, 1e-12) << seep::name_of(c);
    EXPECT_NEAR(z.reference_ratio[2], 0.3 / kIc, 1e-12) << seep::name_of(c);
    EXPECT_NEAR(z.reference_ratio[3], at_m3 / kIc, 1e-12) << seep::name_of(c);
    for (std::size_t j = 0; j < m; ++j)
      EXPECT_EQ(z.reference[j] != 0, z.reference_ratio[j] > 1.0) << seep::name_of(c) << " " << j;
    EXPECT_NEAR(z.reference_area, c == seep::PipingCriterion::magnitude ? 0.02 : 0.01, 1e-12)
        << seep::name_of(c);
  }
}

} // namespace
