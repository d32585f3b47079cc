// Builds the particle set of a scene: fluid on a lattice of spacing dx inside the fluid regions,
// wall/dummy layers outside each wall face of the domain, and the surface layers of solids.
#pragma once

#include "seep/kernels.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"
#include "seep/scene.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace seep {

/// Whether point x lies in region r (boxes: closed; polygons: crossing-number test in the
/// (x, vertical) section, within the bounding box where the scene reader has set it).
template <int Dim> bool region_contains(const Region& r, const Vec<Dim>& x) {
  if (r.shape == Region::Shape::box || r.lo.size() == Dim) {
    for (int d = 0; d < Dim; ++d)
      if (x[d] < r.lo[d] || x[d] > r.hi[d]) return false;
    if (r.shape == Region::Shape::box) return true;
  }
  constexpr int up = Dim - 1;
  bool inside = false;
  const auto& v = r.vertices;
  for (std::size_t a = 0, b = v.size() - 1; a < v.size(); b = a++) {
    if ((v[a][1] > x[up]) != (v[b][1] > x[up]) &&
        x[0] < (v[b][0] - v[a][0]) * (x[up] - v[a][1]) / (v[b][1] - v[a][1]) + v[a][0])
      inside = !inside;
  }
  return inside;
}

/// Distance from x, a point inside region r, to r's boundary (a prism's: to its sides; its
/// ends are the domain's faces across y).
template <int Dim> double depth_inside(const Region& r, const Vec<Dim>& x) {
  double depth = 1e300;
  if (r.shape == Region::Shape::box) {
    for (int d = 0; d < Dim; ++d)
      depth = std::min({depth, x[d] - r.lo[d], r.hi[d] - x[d]});
    return depth;
  }
  const auto& v = r.vertices;
  const Eigen::Vector2d q(x[0], x[Dim - 1]);
  for (std::size_t a = 0, b = v.size() - 1; a < v.size(); b = a++) {
    const Eigen::Vector2d p0(v[b][0], v[b][1]), e = Eigen::Vector2d(v[a][0], v[a][1]) - p0;
    const double t = std::clamp((q - p0).dot(e) / e.squaredNorm(), 0.0, 1.0);
    depth = std::min(depth, (q - p0 - t * e).norm());
  }
  return depth;
}

/// Calls f(r) for every offset r of the regular lattice of spacing dx within the kernel's
/// support (and a cell beyond), the origin included.
template <int Dim, class F>
void for_each_lattice_offset(const Kernel<Dim>& kernel, double dx, F&& f) {
  const int m = static_cast<int>(std::ceil(kernel.support() / dx)) + 1;
  std::array<int, Dim> k;
  k.fill(-m);
  while (true) {
    Vec<Dim> r;
    for (int d = 0; d < Dim; ++d)
      r[d] = k[d] * dx;
    f(r);
    int d = 0;
    while (d < Dim && ++k[d] > m)
      k[d++] = -m;
    if (d == Dim) break;
  }
}

/// Number density of a full, regular lattice of spacing dx: the reference n_0 against which
/// densities and the free-surface threshold are measured (so still water has <rho> = rho_0
/// exactly, not a lattice-dependent 1-3% off).
template <int Dim> double lattice_number_density(const Kernel<Dim>& kernel, double dx) {
  double n = 0.0;
  for_each_lattice_offset(kernel, dx, [&](const Vec<Dim>& r) { n += kernel.value(r.norm()); });
  return n;
}

/// Neighbors of a particle of a full, regular lattice of spacing dx: the lattice points other
/// than itself inside the kernel's support (20 for the cubic spline at h = 1.2 dx in 2D).
template <int Dim> int lattice_neighbor_count(const Kernel<Dim>& kernel, double dx) {
  int count = 0;
  for_each_lattice_offset(kernel, dx, [&](const Vec<Dim>& r) {
    const double d = r.norm();
    count += d > 0 && kernel.value(d) > 0;
  });
  return count;
}

/// Divergence of position, div r_i = -sum_j V_j r_ij . grad W_ij with V_j = 1/n_0, on the
/// full regular lattice: Dim for an exact kernel sum (1.98 for the cubic spline at h = 1.2 dx in
/// 2D); the free-surface test by position divergence is measured against it.
template <int Dim> double lattice_position_divergence(const Kernel<Dim>& kernel, double dx) {
  double s = 0.0;
  for_each_lattice_offset(kernel, dx, [&](const Vec<Dim>& r) {
    const double d = r.norm();
    if (d > 0) s += -d * kernel.derivative(d);
  });
  return s / lattice_number_density(kernel, dx);
}

/// Second moment m2 = (1/n_0) sum_j w_ij x_j^2 / 2 of the Morris Laplacian weights
/// (laplacian_weight, eta = 0.1 h) on the full regular lattice: the factor by which that
/// Laplacian of a quadratic is off at fixed h/dx (0.981 for the cubic spline at h = 1.2 dx in
/// 2D; Quinlan et al. 2006), constant as dx shrinks.
template <int Dim> double lattice_laplacian_moment(const Kernel<Dim>& kernel, double dx) {
  const double eta2 = 0.01 * kernel.h() * kernel.h();
  double s2 = 0.0;
  for_each_lattice_offset(kernel, dx, [&](const Vec<Dim>& r) {
    const double d = r.norm();
    if (d > 0) s2 += -2.0 * d * kernel.derivative(d) / (d * d + eta2) * r[0] * r[0] / 2;
  });
  return s2 / lattice_number_density(kernel, dx);
}

/// Whether the domain face of direction d (upper or lower) is a solid wall.
inline bool has_wall_face(const Scene& s, int d, bool upper) {
  const char* axes = "xyz";
  const std::string face = std::string(1, axes[d]) + (upper ? "+" : "-");
  return std::find(s.wall_faces.begin(), s.wall_faces.end(), face) != s.wall_faces.end();
}

/// The scene's domain and which of its faces are walls.
template <int Dim> WallFaces<Dim> wall_faces(const Scene& s) {
  WallFaces<Dim> f;
  for (int d = 0; d < Dim; ++d) {
    f.lo[d] = s.domain_lo.at(d);
    f.hi[d] = s.domain_hi.at(d);
    f.walled[d] = {has_wall_face(s, d, false), has_wall_face(s, d, true)};
  }
  return f;
}

/// Number of boundary layers that completes the kernel support of fluid at the wall.
inline int wall_layer_count(const Scene& s) {
  return s.wall_layers > 0 ? s.wall_layers : static_cast<int>(std::ceil(2.0 * s.h_over_dx));
}

template <int Dim> PeriodicBox<Dim> periodic_box(const Scene& s) {
  PeriodicBox<Dim> box;
  for (int d = 0; d < Dim; ++d) {
    box.periodic[d] = s.periodic[d];
    box.lo[d] = s.domain_lo[d];
    box.hi[d] = s.domain_hi[d];
  }
  return box;
}

/// The lattice of pore water in a porous region: first point lo + step/2, n points per
/// direction. The spacing is dx eps^(-1/dim), fitted to the region's bounding box so that
/// particles meet the region's faces (and close on themselves across periodic directions).
template <int Dim> struct PoreLattice {
  Vec<Dim> lo;
  Vec<Dim> step;
  std::array<long, Dim> n;
  /// The porosity the lattice really represents, dx^dim / prod(step): the target of the
  /// density-invariance term (eps up to the fitting, an O(dx) difference).
  double porosity(double dx) const {
    double cell = 1.0;
    for (int d = 0; d < Dim; ++d)
      cell *= step[d] / dx;
    return 1.0 / cell;
  }
};

/// The bounding box (lo, hi) of a region: a box's corners, a polygon's box as the scene
/// reader set it (or, in 2D, from its vertices).
template <int Dim> std::pair<Vec<Dim>, Vec<Dim>> region_bounds(const Region& r) {
  Vec<Dim> lo, hi;
  if (r.lo.size() == Dim) {
    for (int d = 0; d < Dim; ++d)
      lo[d] = r.lo[d], hi[d] = r.hi[d];
    return {lo, hi};
  }
  lo.setConstant(1e300);
  hi.setConstant(-1e300);
  for (const auto& v : r.vertices)
    for (int k = 0; k < 2; ++k) {
      const int d = k == 0 ? 0 : Dim - 1;
      lo[d] = std::min(lo[d], v[k]), hi[d] = std::max(hi[d], v[k]);
    }
  return {lo, hi};
}

template <int Dim> PoreLattice<Dim> pore_lattice(const Scene& s, const PorousRegion& pr) {
  const auto [lo, hi] = region_bounds<Dim>(pr.region);
  PoreLattice<Dim> lattice;
  lattice.lo = lo;
  const double target = s.dx * std::pow(pr.porosity, -1.0 / Dim);
  for (int d = 0; d < Dim; ++d) {
    lattice.n[d] = std::max(1L, std::lround((hi[d] - lo[d]) / target));
    lattice.step[d] = (hi[d] - lo[d]) / lattice.n[d];
  }
  return lattice;
}

/// Fills the store: fluid first (pore water, then open water), then boundary particles. Every
/// particle gets mass m = rho/n_0.
template <int Dim> ParticleStore<Dim> build_particles(const Scene& s, double n0) {
  const double dx = s.dx;
  const int layers = wall_layer_count(s);
  const double mass = s.rho / n0;

  // Per direction: lattice coordinates with their layer depth (-1 inside the domain).
  std::array<std::vector<std::pair<double, int>>, Dim> coords;
  for (int d = 0; d < Dim; ++d) {
    const double lo = s.domain_lo[d], hi = s.domain_hi[d];
    if (has_wall_face(s, d, false))
      for (int k = layers - 1; k >= 0; --k)
        coords[d].push_back({lo - (k + 0.5) * dx, k});
    const auto cells = static_cast<long>(std::floor((hi - lo) / dx + 1e-9));
    for (long i = 0; i < cells; ++i)
      coords[d].push_back({lo + (i + 0.5) * dx, -1});
    if (has_wall_face(s, d, true))
      for (int k = 0; k < layers; ++k)
        coords[d].push_back({hi + (k + 0.5) * dx, k});
  }

  // Solids: the domain lattice's points inside a solid within the wall depth of its surface
  // are boundary particles (the first layer wall, the others dummy); deeper ones are left out
  // (no water reaches them), and no water starts inside a solid.
  auto solid_depth = [&](const Vec<Dim>& x) {
    double depth = -1.0;
    for (const auto& r : s.solids)
      if (region_contains<Dim>(r, x)) depth = std::max(depth, depth_inside<Dim>(r, x));
    return depth;
  };
  auto in_any_fluid = [&](const Vec<Dim>& x) {
    if (solid_depth(x) >= 0.0) return false;
    for (const auto& r : s.fluid)
      if (region_contains<Dim>(r, x)) return true;
    return false;
  };
  // Open-water lattice points on a porous region's boundary stay: the pore-water lattice
  // inside starts half a spacing in, so the two lattices meet without a gap.
  // With Darcy-velocity advection one lattice fills open water and mound alike.
  const bool pore_lattices = s.mound_advection == MoundAdvection::pore;
  auto in_any_porous = [&](const Vec<Dim>& x) {
    if (!pore_lattices) return false;
    for (const auto& r : s.porous) {
      if (r.region.shape != Region::Shape::box) {
        if (region_contains<Dim>(r.region, x)) return true;
        continue;
      }
      bool inside = true;
      for (int d = 0; d < Dim; ++d)
        inside = inside && x[d] > r.region.lo[d] + 0.25 * dx && x[d] < r.region.hi[d] - 0.25 * dx;
      if (inside) return true;
    }
    return false;
  };

  ParticleStore<Dim> fluid, boundary;
  // Pore water: the same particle mass at eps times the number density (docs/method.md,
  // "Porous regions").
  for (const auto& pr : s.porous) {
    if (!pore_lattices) break;
    const auto [lo, step, n] = pore_lattice<Dim>(s, pr);
    std::array<long, Dim> k{};
    while (true) {
      Vec<Dim> x;
      for (int d = 0; d < Dim; ++d)
        x[d] = lo[d] + (k[d] + 0.5) * step[d];
      if (region_contains<Dim>(pr.region, x) && in_any_fluid(x))
        fluid.add(x, ParticleType::fluid, mass);
      int d = 0;
      while (d < Dim && ++k[d] >= n[d])
        k[d++] = 0;
      if (d == Dim) break;
    }
  }
  std::array<std::size_t, Dim> idx{};
  while (true) {
    Vec<Dim> x;
    int depth = -1;
    for (int d = 0; d < Dim; ++d) {
      x[d] = coords[d][idx[d]].first;
      depth = std::max(depth, coords[d][idx[d]].second);
    }
    if (depth < 0) {
      if (const double in_solid = solid_depth(x); in_solid >= 0.0) {
        if (in_solid < layers * dx)
          boundary.add(x, in_solid < dx ? ParticleType::wall : ParticleType::dummy, mass);
      } else if (in_any_fluid(x) && !in_any_porous(x)) {
        fluid.add(x, ParticleType::fluid, mass);
      }
    } else {
      boundary.add(x, depth == 0 ? ParticleType::wall : ParticleType::dummy, mass);
    }
    int d = 0;
    while (d < Dim && ++idx[d] >= coords[d].size())
      idx[d++] = 0;
    if (d == Dim) break;
  }

  ParticleStore<Dim> all = std::move(fluid);
  all.reserve(all.size() + boundary.size());
  for (std::size_t i = 0; i < boundary.size(); ++i)
    all.add(boundary.position[i], boundary.type[i], mass);
  return all;
}

} // namespace seep
