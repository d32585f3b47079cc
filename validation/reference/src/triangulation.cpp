#include "seep/reference/triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

namespace seep::reference {
namespace {

// A triangulation with neighbour links, built by ear clipping and made (constrained)
// Delaunay by Lawson flips; interior points go in one at a time with flips after each.
// Boundary edges have no neighbour (-1) and are never flipped: they are the constraints.
class DelaunayTriangulation {
public:
  DelaunayTriangulation(std::vector<Point> loop, double tol) : points_(std::move(loop)), tol_(tol) {
    ear_clip();
    link_neighbours();
    flip_until_delaunay();
  }

  const std::vector<Point>& points() const { return points_; }
  const std::vector<std::array<int, 3>>& triangles() const { return vertices_; }

  /// Inserts p; returns its point index (an existing one if p coincides with a point).
  int insert(const Point& p) {
    for (std::size_t t = 0; t < vertices_.size(); ++t) {
      const auto& v = vertices_[t];
      std::array<double, 3> o;
      for (int k = 0; k < 3; ++k)
        o[k] = orientation(points_[v[(k + 1) % 3]], points_[v[(k + 2) % 3]], p);
      if (o[0] < -tol_ || o[1] < -tol_ || o[2] < -tol_) continue;
      int on_edge = -1, zeros = 0;
      for (int k = 0; k < 3; ++k)
        if (o[k] <= tol_) {
          on_edge = k;
          ++zeros;
        }
      if (zeros >= 2) { // p is a vertex of t
        for (int k = 0; k < 3; ++k)
          if (o[(k + 1) % 3] <= tol_ && o[(k + 2) % 3] <= tol_) return v[k];
      }
      const int index = static_cast<int>(points_.size());
      points_.push_back(p);
      if (zeros == 0)
        split_triangle(static_cast<int>(t), index);
      else
        split_edge(static_cast<int>(t), on_edge, index);
      return index;
    }
    throw std::logic_error("triangulation: point to insert lies outside every triangle");
  }

  /// Moves point i to p if every triangle around it keeps at least min_twice_area; then
  /// restores the Delaunay property. Returns whether it moved.
  bool try_move(int i, const Point& p, const std::vector<int>& incident, double min_twice_area) {
    for (int t : incident) {
      std::array<Point, 3> q;
      for (int k = 0; k < 3; ++k)
        q[k] = vertices_[t][k] == i ? p : points_[vertices_[t][k]];
      if (orientation(q[0], q[1], q[2]) < min_twice_area) return false;
    }
    points_[i] = p;
    return true;
  }

  void flip_until_delaunay() {
    for (int sweep = 0; sweep < 1000; ++sweep) {
      bool flipped = false;
      for (std::size_t t = 0; t < vertices_.size(); ++t)
        for (int k = 0; k < 3; ++k)
          if (violates_delaunay(static_cast<int>(t), k)) {
            flip(static_cast<int>(t), k);
            flipped = true;
          }
      if (!flipped) return;
    }
    throw std::logic_error("triangulation: Lawson flips did not terminate");
  }

private:
  std::vector<Point> points_;
  std::vector<std::array<int, 3>> vertices_;   // counter-clockwise
  std::vector<std::array<int, 3>> neighbours_; // neighbours_[t][k]: across the edge opposite k
  double tol_;

  void ear_clip() {
    std::vector<int> ring(points_.size());
    for (std::size_t i = 0; i < ring.size(); ++i)
      ring[i] = static_cast<int>(i);
    while (ring.size() > 3) {
      bool clipped = false;
      const std::size_t m = ring.size();
      for (std::size_t i = 0; i < m && !clipped; ++i) {
        const int a = ring[(i + m - 1) % m], b = ring[i], c = ring[(i + 1) % m];
        if (orientation(points_[a], points_[b], points_[c]) <= tol_) continue; // not convex
        bool empty = true;
        for (int r : ring) {
          if (r == a || r == b || r == c) continue;
          const Point& p = points_[r];
          if (orientation(points_[a], points_[b], p) >= -tol_ &&
              orientation(points_[b], points_[c], p) >= -tol_ &&
              orientation(points_[c], points_[a], p) >= -tol_) {
            empty = false;
            break;
          }
        }
        if (!empty) continue;
        vertices_.push_back({a, b, c});
        ring.erase(ring.begin() + static_cast<long>(i));
        clipped = true;
      }
      if (!clipped) throw std::logic_error("triangulation: ear clipping found no ear");
    }
    vertices_.push_back({ring[0], ring[1], ring[2]});
  }

  void link_neighbours() {
    std::map<std::pair<int, int>, std::pair<int, int>> edge_owner; // (from, to) -> (t, k)
    neighbours_.assign(vertices_.size(), {-1, -1, -1});
    for (std::size_t t = 0; t < vertices_.size(); ++t)
      for (int k = 0; k < 3; ++k)
        edge_owner[{vertices_[t][(k + 1) % 3], vertices_[t][(k + 2) % 3]}] = {static_cast<int>(t),
                                                                              k};
    for (std::size_t t = 0; t < vertices_.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const auto twin = edge_owner.find({vertices_[t][(k + 2) % 3], vertices_[t][(k + 1) % 3]});
        if (twin != edge_owner.end()) neighbours_[t][k] = twin->second.first;
      }
  }

  int opposite_index(int u, int a, int b) const {
    for (int j = 0; j < 3; ++j)
      if (vertices_[u][j] != a && vertices_[u][j] != b) return j;
    throw std::logic_error("triangulation: broken neighbour link");
  }

  void replace_neighbour(int t, int from, int to) {
    if (t < 0) return;
    for (int k = 0; k < 3; ++k)
      if (neighbours_[t][k] == from) {
        neighbours_[t][k] = to;
        return;
      }
    throw std::logic_error("triangulation: broken neighbour link");
  }

  // The point opposite edge k of t, in the neighbour, lies strictly inside t's circumcircle.
  bool violates_delaunay(int t, int k) const {
    const int u = neighbours_[t][k];
    if (u < 0) return false;
    const auto& v = vertices_[t];
    const int d = vertices_[u][opposite_index(u, v[(k + 1) % 3], v[(k + 2) % 3])];
    const Point &a = points_[v[0]], &b = points_[v[1]], &c = points_[v[2]], &p = points_[d];
    const double ax = a.x() - p.x(), ay = a.y() - p.y(), bx = b.x() - p.x(), by = b.y() - p.y(),
                 cx = c.x() - p.x(), cy = c.y() - p.y();
    const double det = (ax * ax + ay * ay) * (bx * cy - cx * by) -
                       (bx * bx + by * by) * (ax * cy - cx * ay) +
                       (cx * cx + cy * cy) * (ax * by - bx * ay);
    // Relative threshold: co-circular points (a lattice) must not flip back and forth.
    const double size = (ax * ax + ay * ay) + (bx * bx + by * by) + (cx * cx + cy * cy);
    return det > 1e-10 * size * size;
  }

  // t = (a, b, c) and its neighbour across b-c, u = (d, c, b), become (a, b, d) and (a, d, c).
  void flip(int t, int k) {
    const int u = neighbours_[t][k];
    const int a = vertices_[t][k], b = vertices_[t][(k + 1) % 3], c = vertices_[t][(k + 2) % 3];
    const int j = opposite_index(u, b, c);
    const int d = vertices_[u][j];
    const int t_ca = neighbours_[t][(k + 1) % 3], t_ab = neighbours_[t][(k + 2) % 3];
    const int u_bd = neighbours_[u][(j + 1) % 3], u_dc = neighbours_[u][(j + 2) % 3];
    vertices_[t] = {a, b, d};
    neighbours_[t] = {u_bd, u, t_ab};
    vertices_[u] = {a, d, c};
    neighbours_[u] = {u_dc, t_ca, t};
    replace_neighbour(u_bd, u, t);
    replace_neighbour(t_ca, t, u);
  }

  void legalize(std::vector<std::pair<int, int>> stack) {
    while (!stack.empty()) {
      const auto [t, k] = stack.back();
      stack.pop_back();
      if (!violates_delaunay(t, k)) continue;
      const int u = neighbours_[t][k];
      flip(t, k); // the new point stays at index 0 of both
      stack.push_back({t, 0});
      stack.push_back({u, 0});
    }
  }

  // p strictly inside t = (a, b, c): (p, b, c), (p, c, a), (p, a, b).
  void split_triangle(int t, int p) {
    const auto [a, b, c] = vertices_[t];
    const auto [n_a, n_b, n_c] = neighbours_[t];
    const int t2 = static_cast<int>(vertices_.size()), t3 = t2 + 1;
    vertices_[t] = {p, b, c};
    neighbours_[t] = {n_a, t2, t3};
    vertices_.push_back({p, c, a});
    neighbours_.push_back({n_b, t3, t});
    vertices_.push_back({p, a, b});
    neighbours_.push_back({n_c, t, t2});
    replace_neighbour(n_b, t, t2);
    replace_neighbour(n_c, t, t3);
    legalize({{t, 0}, {t2, 0}, {t3, 0}});
  }

  // p on the edge of t opposite vertex k, shared with u: four triangles around p.
  void split_edge(int t, int k, int p) {
    const int u = neighbours_[t][k];
    if (u < 0) throw std::logic_error("triangulation: an interior point lies on the boundary");
    const int a = vertices_[t][k], b = vertices_[t][(k + 1) % 3], c = vertices_[t][(k + 2) % 3];
    const int j = opposite_index(u, b, c);
    const int d = vertices_[u][j];
    const int t_ca = neighbours_[t][(k + 1) % 3], t_ab = neighbours_[t][(k + 2) % 3];
    const int u_bd = neighbours_[u][(j + 1) % 3], u_dc = neighbours_[u][(j + 2) % 3];
    const int t2 = static_cast<int>(vertices_.size()), t4 = t2 + 1;
    vertices_[t] = {p, a, b};
    neighbours_[t] = {t_ab, u, t2};
    vertices_.push_back({p, c, a});
    neighbours_.push_back({t_ca, t, t4});
    vertices_[u] = {p, b, d};
    neighbours_[u] = {u_bd, t4, t};
    vertices_.push_back({p, d, c});
    neighbours_.push_back({u_dc, t2, u});
    replace_neighbour(t_ca, t, t2);
    replace_neighbour(u_dc, u, t4);
    legalize({{t, 0}, {t2, 0}, {u, 0}, {t4, 0}});
  }
};

double distance_to_segment(const Point& p, const Point& a, const Point& b) {
  const Point ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

bool inside_polygon(const Point& p, const std::vector<Point>& polygon) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Point &a = polygon[i], &b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

std::string point_text(const Point& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", p.x(), p.y());
  return buf;
}

// A boundary point of the loop and the segment of the boundary edge that leaves it.
struct LoopPoint {
  Point position;
  int next_segment;
  int query = -1; // the query point it is, if any
};

} // namespace

TriangleMesh build_base_mesh(const SeepageProblem& problem, double h) {
  validate(problem);
  if (!(h > 0.0)) throw InputError("grid spacing must be > 0");
  const auto& vertices = problem.vertices;
  const std::size_t n = vertices.size();
  double scale = 0.0;
  for (const Point& p : vertices)
    scale = std::max({scale, std::abs(p.x()), std::abs(p.y())});
  const double length_tol = 1e-9 * scale;

  TriangleMesh mesh;
  mesh.spacing = h;
  std::vector<int> first_segment(n);
  for (std::size_t e = 0; e < n; ++e) {
    first_segment[e] = static_cast<int>(mesh.segments.size());
    for (std::size_t k = 0; k < problem.edges[e].segments.size(); ++k)
      mesh.segments.push_back(
          {static_cast<int>(e), static_cast<int>(k), problem.edges[e].segments[k]});
  }

  // Which query points lie on the boundary (they become boundary points of their edge).
  const std::size_t nq = problem.query_points.size();
  std::vector<int> query_edge(nq, -1);
  for (std::size_t q = 0; q < nq; ++q) {
    const Point& p = problem.query_points[q].position;
    for (std::size_t e = 0; e < n && query_edge[q] < 0; ++e)
      if (distance_to_segment(p, vertices[e], vertices[(e + 1) % n]) <= length_tol)
        query_edge[q] = static_cast<int>(e);
    if (query_edge[q] < 0 && !inside_polygon(p, vertices))
      throw InputError("query point '" + problem.query_points[q].name + "' " + point_text(p) +
                       " lies outside the polygon");
  }

  // The boundary loop in the problem's vertex order: vertices, split points and boundary
  // query points, with each piece between them divided into ceil(length / h) equal parts.
  std::vector<LoopPoint> loop;
  for (std::size_t e = 0; e < n; ++e) {
    const Point &a = vertices[e], &b = vertices[(e + 1) % n];
    const double length = (b - a).norm();
    struct Breakpoint {
      double t;
      bool split;
      int query;
    };
    std::vector<Breakpoint> breaks{{0.0, false, -1}};
    for (const Point& s : problem.edges[e].split_points)
      breaks.push_back({(s - a).dot(b - a) / (length * length), true, -1});
    for (std::size_t q = 0; q < nq; ++q) {
      if (query_edge[q] != static_cast<int>(e)) continue;
      const double t = (problem.query_points[q].position - a).dot(b - a) / (length * length);
      breaks.push_back({t, false, static_cast<int>(q)});
    }
    std::stable_sort(breaks.begin(), breaks.end(),
                     [](const Breakpoint& x, const Breakpoint& y) { return x.t < y.t; });
    // A query point on a vertex or a split point is that point.
    std::vector<Breakpoint> distinct;
    for (const Breakpoint& bp : breaks) {
      if (!distinct.empty() && (bp.t - distinct.back().t) * length <= length_tol) {
        distinct.back().split = distinct.back().split || bp.split;
        if (bp.query >= 0 && distinct.back().query < 0) distinct.back().query = bp.query;
        if (bp.query >= 0 && distinct.back().query != bp.query) query_edge[bp.query] = -2;
        continue;
      }
      distinct.push_back(bp);
    }
    int piece = 0;
    for (std::size_t i = 0; i < distinct.size(); ++i) {
      if (distinct[i].split) ++piece;
      const double t0 = distinct[i].t, t1 = i + 1 < distinct.size() ? distinct[i + 1].t : 1.0;
      if ((t1 - t0) * length <= length_tol) continue; // a query point on the end vertex
      const int parts = std::max(1, static_cast<int>(std::ceil((t1 - t0) * length / h - 1e-9)));
      for (int k = 0; k < parts; ++k) {
        const double t = t0 + (t1 - t0) * k / parts;
        loop.push_back(
            {a + t * (b - a), first_segment[e] + piece, k == 0 ? distinct[i].query : -1});
      }
    }
  }
  // A query point on a vertex: the vertex is the first point of its edge's list.
  for (std::size_t q = 0; q < nq; ++q) {
    if (query_edge[q] < 0) continue;
    bool found = false;
    for (const LoopPoint& lp : loop)
      found = found || lp.query == static_cast<int>(q);
    if (found) continue;
    for (LoopPoint& lp : loop)
      if ((lp.position - problem.query_points[q].position).norm() <= length_tol && lp.query < 0) {
        lp.query = static_cast<int>(q);
        found = true;
        break;
      }
    if (!found) query_edge[q] = -2; // shares a point with another query point
  }

  // Counter-clockwise for the triangulation; the segment of an edge moves with it.
  if (signed_area(vertices) < 0) {
    std::vector<LoopPoint> reversed;
    const std::size_t m = loop.size();
    for (std::size_t i = 0; i < m; ++i) {
      const LoopPoint& p = loop[(m - i) % m];
      const LoopPoint& before = loop[(2 * m - i - 1) % m];
      reversed.push_back({p.position, before.next_segment, p.query});
    }
    loop = std::move(reversed);
  }

  std::vector<Point> loop_points;
  for (const LoopPoint& lp : loop)
    loop_points.push_back(lp.position);
  const double area_tol = 1e-12 * scale * scale;
  DelaunayTriangulation dt(loop_points, area_tol);

  mesh.query_nodes.assign(nq, -1);
  for (std::size_t i = 0; i < loop.size(); ++i)
    if (loop[i].query >= 0) mesh.query_nodes[loop[i].query] = static_cast<int>(i);
  std::vector<Point> fixed_interior; // interior query points: no lattice point comes near
  for (std::size_t q = 0; q < nq; ++q) {
    if (query_edge[q] == -1) {
      mesh.query_nodes[q] = dt.insert(problem.query_points[q].position);
      fixed_interior.push_back(problem.query_points[q].position);
    }
  }
  for (std::size_t q = 0; q < nq; ++q) // coincident query points share a node
    if (mesh.query_nodes[q] < 0)
      for (std::size_t r = 0; r < nq; ++r)
        if (mesh.query_nodes[r] >= 0 &&
            (problem.query_points[q].position - problem.query_points[r].position).norm() <=
                length_tol)
          mesh.query_nodes[q] = mesh.query_nodes[r];

  // Interior: an equilateral lattice of spacing h, kept half a spacing from the boundary and
  // from the query points so that no sliver forms next to them.
  Point lo = vertices[0], hi = vertices[0];
  for (const Point& p : vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double row = h * std::sqrt(3.0) / 2.0;
  const int first_lattice = static_cast<int>(dt.points().size());
  for (int j = 0; lo.y() + (j + 0.5) * row < hi.y(); ++j) {
    const double z = lo.y() + (j + 0.5) * row;
    for (int i = 0; lo.x() + (i + 0.25 + 0.5 * (j % 2)) * h < hi.x(); ++i) {
      const Point p(lo.x() + (i + 0.25 + 0.5 * (j % 2)) * h, z);
      if (!inside_polygon(p, vertices)) continue;
      bool clear = true;
      for (std::size_t e = 0; e < n && clear; ++e)
        clear = distance_to_segment(p, vertices[e], vertices[(e + 1) % n]) >= 0.55 * h;
      for (const Point& f : fixed_interior)
        clear = clear && (p - f).norm() >= 0.55 * h;
      if (clear) dt.insert(p);
    }
  }

  // A few passes of Laplacian smoothing of the lattice points (each moved only if no triangle
  // around it degenerates), Delaunay restored after each: evens out the cells next to the
  // boundary and the query points.
  for (int pass = 0; pass < 5; ++pass) {
    const auto& tris = dt.triangles();
    const int np = static_cast<int>(dt.points().size());
    std::vector<std::vector<int>> incident(np);
    std::vector<Point> neighbour_sum(np, Point::Zero());
    std::vector<int> neighbour_count(np, 0);
    for (std::size_t t = 0; t < tris.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int v = tris[t][k];
        incident[v].push_back(static_cast<int>(t));
        // Each interior edge is seen from both of its triangles: the count doubles evenly.
        neighbour_sum[v] += dt.points()[tris[t][(k + 1) % 3]] + dt.points()[tris[t][(k + 2) % 3]];
        neighbour_count[v] += 2;
      }
    for (int v = first_lattice; v < np; ++v)
      dt.try_move(v, neighbour_sum[v] / neighbour_count[v], incident[v], 0.1 * h * h);
    dt.flip_until_delaunay();
  }

  mesh.nodes = dt.points();
  mesh.triangles = dt.triangles();
  const std::size_t m = loop.size();
  mesh.node_segment.assign(mesh.nodes.size(), -1);
  for (std::size_t i = 0; i < m; ++i) {
    mesh.boundary_edges.push_back({static_cast<int>(i), static_cast<int>((i + 1) % m)});
    mesh.boundary_edge_segment.push_back(loop[i].next_segment);
    const BoundarySegment& in = mesh.segments[loop[(i + m - 1) % m].next_segment];
    const BoundarySegment& out = mesh.segments[loop[i].next_segment];
    const bool in_head = in.condition.type == BoundaryType::head;
    const bool out_head = out.condition.type == BoundaryType::head;
    const Point& p = loop[i].position;
    if (in_head && out_head) {
      const double h_in = in.condition.head(p), h_out = out.condition.head(p);
      if (std::abs(h_in - h_out) > 1e-12 * std::max({1.0, std::abs(h_in), std::abs(h_out)}))
        throw InputError("head pieces '" + in.condition.name + "' and '" + out.condition.name +
                         "' meet at " + point_text(p) + " with different heads (" +
                         std::to_string(h_in) + ", " + std::to_string(h_out) +
                         "): put a no-flow piece between them or make the heads agree");
    }
    mesh.node_segment[i] =
        out_head || !in_head ? loop[i].next_segment : loop[(i + m - 1) % m].next_segment;
    if (in_head != out_head) mesh.condition_switch_points.push_back(p);
  }
  return mesh;
}

TriangleMesh subdivide(const TriangleMesh& base, int n) {
  if (n < 1) throw InputError("subdivision must be >= 1");
  TriangleMesh mesh;
  mesh.segments = base.segments;
  mesh.query_nodes = base.query_nodes; // base nodes keep their numbers
  mesh.condition_switch_points = base.condition_switch_points;
  mesh.spacing = base.spacing / n;
  mesh.subdivision = base.subdivision * n;
  mesh.nodes = base.nodes;
  mesh.node_segment = base.node_segment;

  // The n - 1 inner nodes of each base edge, numbered from its lower to its higher end.
  std::map<std::pair<int, int>, int> edge_first_node;
  const auto edge_node = [&](int p, int q, int k) { // node k of n along p -> q, 0 < k < n
    const auto key = std::minmax(p, q);
    auto it = edge_first_node.find({key.first, key.second});
    if (it == edge_first_node.end()) {
      const int first = static_cast<int>(mesh.nodes.size());
      for (int s = 1; s < n; ++s) {
        mesh.nodes.push_back(base.nodes[key.first] +
                             (static_cast<double>(s) / n) *
                                 (base.nodes[key.second] - base.nodes[key.first]));
        mesh.node_segment.push_back(-1);
      }
      it = edge_first_node.emplace(std::make_pair(key.first, key.second), first).first;
    }
    return it->second + (p == key.first ? k - 1 : n - k - 1);
  };

  for (std::size_t e = 0; e < base.boundary_edges.size(); ++e) {
    const auto [p, q] = base.boundary_edges[e];
    const int segment = base.boundary_edge_segment[e];
    std::vector<int> chain{p};
    for (int k = 1; k < n; ++k) {
      chain.push_back(edge_node(p, q, k));
      mesh.node_segment[chain.back()] = segment;
    }
    chain.push_back(q);
    for (int k = 0; k < n; ++k) {
      mesh.boundary_edges.push_back({chain[k], chain[k + 1]});
      mesh.boundary_edge_segment.push_back(segment);
    }
  }

  for (const auto& tri : base.triangles) {
    const int A = tri[0], B = tri[1], C = tri[2];
    // Lattice node (i, j) at A + (i/n)(B - A) + (j/n)(C - A), i + j <= n.
    std::vector<int> inner(static_cast<std::size_t>((n + 1) * (n + 1)), -1);
    const auto node = [&](int i, int j) {
      if (i == 0 && j == 0) return A;
      if (i == n && j == 0) return B;
      if (i == 0 && j == n) return C;
      if (j == 0) return edge_node(A, B, i);
      if (i == 0) return edge_node(A, C, j);
      if (i + j == n) return edge_node(B, C, j);
      int& id = inner[static_cast<std::size_t>(i * (n + 1) + j)];
      if (id < 0) {
        id = static_cast<int>(mesh.nodes.size());
        mesh.nodes.push_back(base.nodes[A] +
                             (static_cast<double>(i) / n) * (base.nodes[B] - base.nodes[A]) +
                             (static_cast<double>(j) / n) * (base.nodes[C] - base.nodes[A]));
        mesh.node_segment.push_back(-1);
      }
      return id;
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        mesh.triangles.push_back({node(i, j), node(i + 1, j), node(i, j + 1)});
        if (i + j + 2 <= n)
          mesh.triangles.push_back({node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)});
      }
  }
  return mesh;
}

MeshQuality mesh_quality(const TriangleMesh& mesh) {
  MeshQuality q;
  q.min_angle_deg = 180.0;
  for (const auto& t : mesh.triangles) {
    const Point &a = mesh.nodes[t[0]], &b = mesh.nodes[t[1]], &c = mesh.nodes[t[2]];
    q.area += 0.5 * orientation(a, b, c);
    const std::array<Point, 3> p{a, b, c};
    for (int k = 0; k < 3; ++k) {
      const Point u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
      const double angle = std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0)) *
                           180.0 / std::numbers::pi;
      q.min_angle_deg = std::min(q.min_angle_deg, angle);
      q.max_angle_deg = std::max(q.max_angle_deg, angle);
    }
  }
  return q;
}

} // namespace seep::reference
