// The grids: they cover the polygon exactly (area, boundary on the edges), keep split points
// and query points as nodes on every level, subdivide conformingly, and reject bad polygons.
#include "seep/reference/triangulation.hpp"

#include "test_problems.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

using namespace seep::reference;
using namespace seep::reference::testing;

namespace {

double distance_to_polygon(const Point& p, const std::vector<Point>& polygon) {
  double d = 1e300;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point &a = polygon[i], &b = polygon[(i + 1) % polygon.size()];
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    d = std::min(d, (p - (a + t * (b - a))).norm());
  }
  return d;
}

void expect_valid_cover(const SeepageProblem& problem, const TriangleMesh& mesh) {
  const MeshQuality q = mesh_quality(mesh);
  EXPECT_NEAR(q.area, std::abs(signed_area(problem.vertices)), 1e-12);
  for (const auto& t : mesh.triangles)
    EXPECT_GT(orientation(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]]), 0.0);
  for (const auto& e : mesh.boundary_edges) {
    EXPECT_LT(distance_to_polygon(mesh.nodes[e[0]], problem.vertices), 1e-14);
    EXPECT_LT(distance_to_polygon(0.5 * (mesh.nodes[e[0]] + mesh.nodes[e[1]]), problem.vertices),
              1e-14);
  }
  // Every interior edge is shared by exactly two triangles, every boundary edge by one.
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      ++uses[std::minmax(t[k], t[(k + 1) % 3])];
  std::set<std::pair<int, int>> boundary;
  for (const auto& e : mesh.boundary_edges)
    boundary.insert(std::minmax(e[0], e[1]));
  for (const auto& [edge, count] : uses)
    EXPECT_EQ(count, boundary.count(edge) ? 1 : 2);
}

} // namespace

TEST(Triangulation, MoundBaseAndSubdivisionsCoverThePolygon) {
  SeepageProblem p = kasama_mound(0.145);
  p.query_points = {{"G1", {1.10, 0.01}},
                    {"G7", {1.30, 0.03}},
                    {"G25", {1.90, 0.09}},
                    {"crest", {1.50, 0.15}},
                    {"corner", {1.70, 0.15}}};
  const TriangleMesh base = build_base_mesh(p, 0.02);
  expect_valid_cover(p, base);
  EXPECT_GE(mesh_quality(base).min_angle_deg, 20.0);
  EXPECT_EQ(base.condition_switch_points.size(), 4u); // caisson edges and the floor's ends
  for (int n : {2, 3, 4}) {
    const TriangleMesh fine = subdivide(base, n);
    expect_valid_cover(p, fine);
    EXPECT_EQ(fine.triangles.size(), base.triangles.size() * n * n);
    EXPECT_NEAR(mesh_quality(fine).min_angle_deg, mesh_quality(base).min_angle_deg, 1e-9);
    for (std::size_t q = 0; q < p.query_points.size(); ++q)
      EXPECT_EQ(fine.nodes[fine.query_nodes[q]], p.query_points[q].position) << q;
  }
}

TEST(Triangulation, BoundaryNodesCarryTheirPiece) {
  const SeepageProblem p = kasama_mound(0.145);
  const TriangleMesh mesh = subdivide(build_base_mesh(p, 0.02), 2);
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    const Point& x = mesh.nodes[i];
    if (mesh.node_segment[i] < 0) {
      EXPECT_GT(distance_to_polygon(x, p.vertices), 1e-9);
      continue;
    }
    const BoundaryCondition& c = mesh.segments[mesh.node_segment[i]].condition;
    const bool on_crest = std::abs(x.y() - 0.15) < 1e-12;
    if (on_crest && x.x() > 1.30 - 1e-12 && x.x() < 1.70 + 1e-12) {
      // The caisson edges themselves carry the head of their water side.
      if (std::abs(x.x() - 1.30) < 1e-12)
        EXPECT_EQ(c.name, "sea");
      else if (std::abs(x.x() - 1.70) < 1e-12)
        EXPECT_EQ(c.name, "harbour");
      else
        EXPECT_EQ(c.name, "caisson_base");
    } else if (x.y() < 1e-12 && x.x() > 0.90 + 1e-12 && x.x() < 2.10 - 1e-12) {
      EXPECT_EQ(c.name, "floor");
    } else {
      EXPECT_EQ(c.name, x.x() < 1.5 ? "sea" : "harbour") << x.transpose();
    }
  }
}

TEST(Triangulation, NonConvexAndClockwisePolygons) {
  SeepageProblem p;
  p.vertices = {{0, 0}, {0, 1}, {1, 1}, {1, 0.5}, {0.5, 0.5}, {0.5, 0}}; // an L, clockwise
  p.edges.resize(6);
  for (auto& e : p.edges)
    e.segments = {BoundaryCondition::constant_head("all", 1.0)};
  p.query_points = {{"inner", {0.25, 0.75}}, {"edge", {0.75, 1.0}}};
  p.material = kasama_material();
  const TriangleMesh base = build_base_mesh(p, 0.1);
  expect_valid_cover(p, base);
  expect_valid_cover(p, subdivide(base, 3));
  EXPECT_EQ(base.nodes[base.query_nodes[1]], Point(0.75, 1.0));
  EXPECT_GE(base.node_segment[base.query_nodes[1]], 0);
}

TEST(Triangulation, RejectsBadInput) {
  SeepageProblem p = kasama_mound(0.1);
  p.query_points = {{"outside", {0.5, 0.05}}};
  EXPECT_THROW(build_base_mesh(p, 0.02), InputError);

  p = kasama_mound(0.1);
  p.edges[2].split_points[0] = {1.70, 0.16}; // off the crest
  EXPECT_THROW(build_base_mesh(p, 0.02), InputError);

  p = kasama_mound(0.1);
  std::swap(p.edges[2].split_points[0], p.edges[2].split_points[1]); // out of order
  EXPECT_THROW(build_base_mesh(p, 0.02), InputError);

  p = kasama_mound(0.1);
  p.edges[2].segments[1] = BoundaryCondition::constant_head("sea", 0.1); // 0 meets 0.1 at 1.70
  EXPECT_THROW(build_base_mesh(p, 0.02), InputError);

  p = kasama_mound(0.1);
  std::swap(p.vertices[2], p.vertices[3]); // a bow tie
  EXPECT_THROW(build_base_mesh(p, 0.02), InputError);
}
