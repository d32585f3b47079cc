// Cell-list neighbor search against brute force on random point sets, 2D and 3D, with and
// without periodic directions.
#include "seep/neighbor_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace {

template <int Dim>
void compare_with_brute_force(std::size_t n, double radius, std::array<bool, Dim> periodic,
                              unsigned seed, bool some_outside = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  seep::PeriodicBox<Dim> box;
  box.periodic = periodic;
  for (int d = 0; d < Dim; ++d) {
    box.lo[d] = -0.3 * (d + 1);
    box.hi[d] = box.lo[d] + 1.0 + 0.2 * d;
  }
  std::vector<seep::Vec<Dim>> x(n);
  for (auto& p : x)
    for (int d = 0; d < Dim; ++d)
      p[d] = box.lo[d] + u(rng) * (box.hi[d] - box.lo[d]);
  // Every seventh point moved to an image a length away along the periodic directions (a
  // point not wrapped back into the box): its neighbors are those of the point itself.
  if (some_outside)
    for (std::size_t i = 0; i < n; i += 7)
      for (int d = 0; d < Dim; ++d)
        if (periodic[d]) x[i][d] += (i % 2 ? 1.0 : -1.0) * (box.hi[d] - box.lo[d]);

  seep::CellListSearch<Dim> search(radius, box);
  const auto list = search.build(x);
  ASSERT_EQ(list.size(), n);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::set<std::int32_t> expected;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && box.separation(x[i], x[j]).norm() < radius)
        expected.insert(static_cast<std::int32_t>(j));
    std::set<std::int32_t> got(list.index.begin() + list.begin(i),
                               list.index.begin() + list.end(i));
    ASSERT_EQ(got.size(), static_cast<std::size_t>(list.end(i) - list.begin(i))) << "duplicates";
    ASSERT_EQ(got, expected) << "particle " << i;
    pairs += got.size();
  }
  EXPECT_GT(pairs, n); // the test means something: points do have neighbors

  // Queries among the same points: every third point skipping itself (its list must equal its
  // build() list), and new points skipping nothing, inside the box and around it, against
  // brute force; lists sorted.
  std::vector<seep::Vec<Dim>> queries;
  std::vector<std::int64_t> skip;
  for (std::size_t i = 0; i < n; i += 3)
    queries.push_back(x[i]), skip.push_back(static_cast<std::int64_t>(i));
  for (std::size_t k = 0; k < 200; ++k) {
    seep::Vec<Dim> q;
    for (int d = 0; d < Dim; ++d)
      q[d] = box.lo[d] + u(rng) * (box.hi[d] - box.lo[d]);
    queries.push_back(q), skip.push_back(-1);
  }
  // And points up to 1.5 radii outside the box (beyond the binned points' cells).
  for (std::size_t k = 0; k < 200; ++k) {
    seep::Vec<Dim> q;
    for (int d = 0; d < Dim; ++d)
      q[d] = box.lo[d] - 1.5 * radius + u(rng) * (box.hi[d] - box.lo[d] + 3.0 * radius);
    queries.push_back(q), skip.push_back(-1);
  }
  const auto found = search.query(x, queries, skip);
  ASSERT_EQ(found.size(), queries.size());
  for (std::size_t k = 0; k < queries.size(); ++k) {
    std::vector<std::int32_t> expected;
    for (std::size_t j = 0; j < n; ++j)
      if (static_cast<std::int64_t>(j) != skip[k] &&
          box.separation(queries[k], x[j]).norm() < radius)
        expected.push_back(static_cast<std::int32_t>(j));
    const std::vector<std::int32_t> got(found.index.begin() + found.begin(k),
                                        found.index.begin() + found.end(k));
    ASSERT_EQ(got, expected) << "query " << k;
  }
}

// The minimum image skips its rounding within half a length: the same bits as the rounded
// formula, on both sides of the half length and at it.
TEST(NeighborSearch, MinimumImageIsTheRoundedFormula) {
  seep::PeriodicBox<1> box;
  box.periodic = {true};
  box.lo[0] = -0.3;
  box.hi[0] = 0.7;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.3, 0.7);
  const double len = 1.0;
  std::vector<std::pair<double, double>> pairs = {{0.2, -0.3}, {-0.3, 0.2}, {0.7, 0.2}};
  for (int k = 0; k < 10000; ++k)
    pairs.emplace_back(u(rng), u(rng));
  for (const auto& [a, b] : pairs) {
    const double r = a - b;
    const double expected = r - len * std::round(r / len);
    EXPECT_EQ(box.separation(seep::Vec<1>(a), seep::Vec<1>(b))[0], expected) << a << " " << b;
  }
}

TEST(NeighborSearch, MatchesBruteForce2D) {
  compare_with_brute_force<2>(2000, 0.05, {}, 1);
}
TEST(NeighborSearch, MatchesBruteForce3D) {
  compare_with_brute_force<3>(3000, 0.12, {}, 2);
}
TEST(NeighborSearch, MatchesBruteForcePeriodic2D) {
  compare_with_brute_force<2>(2000, 0.06, {true, false}, 3);
  compare_with_brute_force<2>(2000, 0.06, {true, true}, 4);
}
TEST(NeighborSearch, MatchesBruteForcePeriodic3D) {
  compare_with_brute_force<3>(3000, 0.15, {true, false, true}, 5);
}
TEST(NeighborSearch, MatchesBruteForceWithPointsOutsideThePeriodicBox) {
  compare_with_brute_force<2>(2000, 0.06, {true, true}, 6, true);
  compare_with_brute_force<3>(3000, 0.15, {false, true, false}, 7, true);
}
TEST(NeighborSearch, PeriodicBoxShorterThanThreeRadiiIsRefused) {
  seep::PeriodicBox<2> box;
  box.periodic = {true, false};
  box.hi = seep::Vec<2>(0.2, 1.0);
  EXPECT_THROW(seep::CellListSearch<2>(0.1, box), std::invalid_argument);
}

} // namespace
