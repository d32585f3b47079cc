#include "seep/reference/seepage_problem.hpp"

#include "seep/reference/triangulation.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace seep::reference {

double signed_area(const std::vector<Point>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point& p = polygon[i];
    const Point& q = polygon[(i + 1) % polygon.size()];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * twice;
}

namespace {

std::string point_text(const Point& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", p.x(), p.y());
  return buf;
}

// Closed segments [a, b] and [c, d] share a point (tolerance tol on twice the area).
bool segments_touch(const Point& a, const Point& b, const Point& c, const Point& d, double tol) {
  const double o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const double o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  const auto on_segment = [tol](const Point& p, const Point& q, const Point& r, double o) {
    // r on the segment p-q, given orientation(p, q, r) = o
    return std::abs(o) <= tol && r.x() >= std::min(p.x(), q.x()) - 1e-12 &&
           r.x() <= std::max(p.x(), q.x()) + 1e-12 && r.y() >= std::min(p.y(), q.y()) - 1e-12 &&
           r.y() <= std::max(p.y(), q.y()) + 1e-12;
  };
  if (((o1 > tol && o2 < -tol) || (o1 < -tol && o2 > tol)) &&
      ((o3 > tol && o4 < -tol) || (o3 < -tol && o4 > tol)))
    return true;
  return on_segment(a, b, c, o1) || on_segment(a, b, d, o2) || on_segment(c, d, a, o3) ||
         on_segment(c, d, b, o4);
}

} // namespace

void validate(const SeepageProblem& problem) {
  const auto& v = problem.vertices;
  const std::size_t n = v.size();
  if (n < 3) throw InputError("geometry.vertices: a polygon needs at least 3 vertices");
  if (problem.edges.size() != n)
    throw InputError("geometry.edges: " + std::to_string(problem.edges.size()) +
                     " edges given for " + std::to_string(n) + " vertices (one per vertex)");
  double scale = 0.0;
  for (const Point& p : v) {
    if (!p.allFinite()) throw InputError("geometry.vertices: non-finite coordinate");
    scale = std::max({scale, std::abs(p.x()), std::abs(p.y())});
  }
  const double area = signed_area(v);
  if (!(std::abs(area) > 1e-12 * scale * scale))
    throw InputError("geometry.vertices: the polygon has no area");
  const double tol = 1e-12 * scale * scale;

  for (std::size_t i = 0; i < n; ++i) {
    const Point &a = v[i], &b = v[(i + 1) % n];
    if ((b - a).norm() <= 1e-12 * scale)
      throw InputError("geometry.vertices: vertex " + std::to_string(i) + " " + point_text(a) +
                       " repeats the next one");
    for (std::size_t j = i + 1; j < n; ++j) {
      const Point &c = v[j], &d = v[(j + 1) % n];
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (adjacent) {
        // Adjacent edges share one vertex; they must not fold back onto each other.
        const Point& shared = j == i + 1 ? b : a;
        const Point& p = j == i + 1 ? a : b;
        const Point& q = j == i + 1 ? d : c;
        if (std::abs(orientation(p, shared, q)) <= tol && (p - shared).dot(q - shared) > 0)
          throw InputError("geometry.vertices: edges " + std::to_string(i) + " and " +
                           std::to_string(j) + " fold back at " + point_text(shared));
      } else if (segments_touch(a, b, c, d, tol)) {
        throw InputError("geometry.vertices: edges " + std::to_string(i) + " and " +
                         std::to_string(j) + " cross or touch: the polygon must be simple");
      }
    }
  }

  for (std::size_t i = 0; i < n; ++i) {
    const PolygonEdge& e = problem.edges[i];
    const std::string where = "geometry.edges[" + std::to_string(i) + "]";
    if (e.segments.size() != e.split_points.size() + 1)
      throw InputError(where + ": " + std::to_string(e.segments.size()) + " segments for " +
                       std::to_string(e.split_points.size()) +
                       " split points (need split points + 1)");
    const Point &a = v[i], &b = v[(i + 1) % n];
    const double length = (b - a).norm();
    double last_t = 0.0;
    for (const Point& s : e.split_points) {
      const double t = (s - a).dot(b - a) / (length * length);
      const double off_line = std::abs(orientation(a, b, s)) / length;
      if (off_line > 1e-9 * length || !(t > last_t + 1e-9) || !(t < 1.0 - 1e-9))
        throw InputError(where + ".split_at: " + point_text(s) + " is not on the edge " +
                         point_text(a) + " -> " + point_text(b) +
                         " between the previous split point and its end");
      last_t = t;
    }
    for (std::size_t k = 0; k < e.segments.size(); ++k)
      if (e.segments[k].type == BoundaryType::head && !e.segments[k].head)
        throw InputError(where + ".segments[" + std::to_string(k) + "]: a head piece needs a head");
  }
  with_named_coefficients(problem.material); // throws for a non-physical material
}

} // namespace seep::reference
