// Grids for the reference solver: a base triangulation of the polygon (constrained Delaunay,
// boundary points at the base spacing, an equilateral lattice inside, the query points as
// nodes), and its uniform subdivision into n^2 similar triangles per base triangle. The
// boundary is the polygon itself at every level, and the grids are nested with a refinement
// ratio that is exactly the subdivision ratio.
#pragma once

#include "seep/reference/seepage_problem.hpp"

#include <array>
#include <vector>

namespace seep::reference {

/// One piece of the boundary with its condition: piece `piece` of polygon edge `edge`.
struct BoundarySegment {
  int edge = 0;
  int piece = 0;
  BoundaryCondition condition;
};

struct TriangleMesh {
  std::vector<Point> nodes;
  std::vector<std::array<int, 3>> triangles;      // counter-clockwise
  std::vector<std::array<int, 2>> boundary_edges; // counter-clockwise around the polygon
  std::vector<int> boundary_edge_segment;         // index into segments
  /// Segment of each node: -1 inside; at a junction of pieces the head piece (the node
  /// carries its head), of two head pieces the later one in counter-clockwise order.
  std::vector<int> node_segment;
  std::vector<BoundarySegment> segments;
  std::vector<int> query_nodes; // node of each query point, in problem order
  /// Points where a head piece meets a no-flow piece: the head gradient is singular there.
  std::vector<Point> condition_switch_points;
  double spacing = 0.0; // the nominal spacing: base spacing / subdivision
  int subdivision = 1;
};

/// Base triangulation at spacing h. Throws InputError for a bad problem (see validate) and
/// for a query point outside the polygon.
TriangleMesh build_base_mesh(const SeepageProblem& problem, double spacing);

/// Each triangle of base split into n^2 similar ones (n segments per edge); n >= 1.
TriangleMesh subdivide(const TriangleMesh& base, int n);

struct MeshQuality {
  double min_angle_deg = 0.0;
  double max_angle_deg = 0.0;
  double area = 0.0; // total
};
MeshQuality mesh_quality(const TriangleMesh& mesh);

/// Twice the signed area of (a, b, c): positive when counter-clockwise.
inline double orientation(const Point& a, const Point& b, const Point& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

} // namespace seep::reference
