// A steady seepage problem: a polygon of one porous material, a boundary condition on every
// piece of its boundary (a prescribed piezometric head, or no flow), and the points to report.
#pragma once

#include "seep/reference/forchheimer_law.hpp"

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

namespace seep::reference {

using Point = Eigen::Vector2d; // (x, z)
using ScalarField = std::function<double(const Point&)>;

enum class BoundaryType { head, no_flow };

/// The condition on one piece of a polygon edge.
struct BoundaryCondition {
  BoundaryType type = BoundaryType::no_flow;
  std::string name; // head pieces of one name are one boundary for the flux report
  ScalarField head; // head pieces: the prescribed piezometric head (m)

  static BoundaryCondition no_flow(std::string name) {
    return {BoundaryType::no_flow, std::move(name), {}};
  }
  static BoundaryCondition constant_head(std::string name, double value) {
    return {BoundaryType::head, std::move(name), [value](const Point&) { return value; }};
  }
};

/// Edge k of the polygon runs from vertex k to vertex k+1 (cyclically). split_points lie on
/// it in order from its first vertex; segments[j] holds between split point j-1 and j, so
/// segments.size() == split_points.size() + 1.
struct PolygonEdge {
  std::vector<Point> split_points;
  std::vector<BoundaryCondition> segments;
};

struct QueryPoint {
  std::string name;
  Point position;
};

struct SeepageProblem {
  std::string name;
  std::vector<Point> vertices;    // a simple polygon, either orientation
  std::vector<PolygonEdge> edges; // one per vertex
  PorousMaterial material;
  /// Optional volume source (1/s: div v = source); only manufactured-solution tests use it.
  ScalarField source;
  /// Points inside the polygon or on its boundary; they become nodes of every grid.
  std::vector<QueryPoint> query_points;
};

/// Throws InputError unless the polygon is simple, the edges and segments match, split points
/// lie on their edges in order, and every head piece has a head.
void validate(const SeepageProblem& problem);

/// Signed area (positive for counter-clockwise vertices).
double signed_area(const std::vector<Point>& polygon);

} // namespace seep::reference
