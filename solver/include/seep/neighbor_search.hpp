// Cell-linked-list neighbor search producing compact (CSR) neighbor lists, OpenMP-parallel,
// with optional periodic directions (minimum-image convention).
#pragma once

#include "seep/particles.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <omp.h>
#include <stdexcept>
#include <vector>

namespace seep {

/// Periodic box: directions with periodic[d] wrap at [lo[d], hi[d]).
template <int Dim> struct PeriodicBox {
  std::array<bool, Dim> periodic{};
  Vec<Dim> lo = Vec<Dim>::Zero();
  Vec<Dim> hi = Vec<Dim>::Zero();

  /// x_i - x_j under the minimum-image convention.
  Vec<Dim> separation(const Vec<Dim>& xi, const Vec<Dim>& xj) const {
    Vec<Dim> r = xi - xj;
    for (int d = 0; d < Dim; ++d)
      if (periodic[d]) {
        const double len = hi[d] - lo[d];
        // Within half a length the image is the pair itself: skip the division and rounding
        // (the neighbor search's inner loop; the result is the same to the bit).
        if (std::abs(r[d]) >= 0.5 * len) r[d] -= len * std::round(r[d] / len);
      }
    return r;
  }

  /// Whether r lies within half a length along every periodic direction (so that it is the
  /// minimum image).
  bool within_half(const Vec<Dim>& r) const {
    for (int d = 0; d < Dim; ++d)
      if (periodic[d] && std::abs(r[d]) >= 0.5 * (hi[d] - lo[d])) return false;
    return true;
  }

  /// The image of x_j nearest x_i: x_j itself, shifted by whole lengths along the periodic
  /// directions where it lies over half a length away.
  Vec<Dim> nearest_image(const Vec<Dim>& xi, Vec<Dim> xj) const {
    for (int d = 0; d < Dim; ++d)
      if (periodic[d]) {
        const double len = hi[d] - lo[d], r = xi[d] - xj[d];
        if (std::abs(r) >= 0.5 * len) xj[d] += len * std::round(r / len);
      }
    return xj;
  }

  /// Wraps a position back into the box along periodic directions.
  void wrap(Vec<Dim>& x) const {
    for (int d = 0; d < Dim; ++d)
      if (periodic[d]) {
        const double len = hi[d] - lo[d];
        x[d] -= len * std::floor((x[d] - lo[d]) / len);
      }
  }
};

/// The domain's walled faces (the faces with a wall lattice beyond them).
template <int Dim> struct WallFaces {
  Vec<Dim> lo = Vec<Dim>::Zero(), hi = Vec<Dim>::Zero();
  std::array<std::array<bool, 2>, Dim> walled{}; // [d][0]: the lower face, [d][1]: the upper

  /// Whether x lies beyond a walled face (in or past its wall).
  bool beyond(const Vec<Dim>& x) const {
    for (int d = 0; d < Dim; ++d)
      if ((walled[d][0] && x[d] < lo[d]) || (walled[d][1] && x[d] > hi[d])) return true;
    return false;
  }
};

/// Neighbors of particle i are index[offset[i] .. offset[i+1]), i itself excluded, all j with
/// |x_i - x_j| < radius.
struct NeighborList {
  std::vector<std::int64_t> offset;
  std::vector<std::int32_t> index;

  std::size_t size() const { return offset.empty() ? 0 : offset.size() - 1; }
  std::int64_t begin(std::size_t i) const { return offset[i]; }
  std::int64_t end(std::size_t i) const { return offset[i + 1]; }
};

/// The entries of a list for which keep(i, j) holds (e.g. pairs within a pair-dependent radius).
template <class Keep> NeighborList filter_neighbors(const NeighborList& in, Keep&& keep) {
  NeighborList out;
  const std::size_t n = in.size();
  out.offset.assign(n + 1, 0);
  out.index.reserve(in.index.size());
  for (std::size_t i = 0; i < n; ++i) {
    for (std::int64_t k = in.begin(i); k < in.end(i); ++k)
      if (keep(static_cast<std::int64_t>(i), in.index[k])) out.index.push_back(in.index[k]);
    out.offset[i + 1] = static_cast<std::int64_t>(out.index.size());
  }
  return out;
}

template <int Dim> class CellListSearch {
public:
  CellListSearch(double radius, PeriodicBox<Dim> box) : radius_(radius), box_(box) {
    if (!(radius > 0)) throw std::invalid_argument("neighbor search radius must be > 0");
    for (int d = 0; d < Dim; ++d)
      if (box_.periodic[d] && (box_.hi[d] - box_.lo[d]) < 3.0 * radius)
        throw std::invalid_argument("periodic length must be at least 3 search radii");
  }

  /// Builds the neighbor lists of all points (every point is also a query point).
  NeighborList build(const std::vector<Vec<Dim>>& x) {
    bin(x);
    return lists(x, {}, true);
  }

  /// Neighbor lists of other points among x: for query k, every j with |q_k - x_j| < radius,
  /// except j = skip[k] where skip is given (a query that is itself one of x).
  NeighborList query(const std::vector<Vec<Dim>>& x, const std::vector<Vec<Dim>>& queries,
                     const std::vector<std::int64_t>& skip = {}) {
    bin_points(x);
    return query_binned(queries, skip);
  }

  /// query() in two parts, for several query sets over the same points: bin_points bins x
  /// (a copy: x may change after it), query_binned lists queries over what was binned last.
  void bin_points(const std::vector<Vec<Dim>>& x) { bin(x); }
  NeighborList query_binned(const std::vector<Vec<Dim>>& queries,
                            const std::vector<std::int64_t>& skip = {}) {
    return lists(queries, skip, false);
  }

  double radius() const { return radius_; }
  const PeriodicBox<Dim>& box() const { return box_; }

private:
  using CellIndex = std::array<std::int64_t, Dim>;

  /// The lists of the queries over the binned points, each skipping skip[k] (none when skip
  /// is empty), or itself (self: the queries are x). One pass: each thread gathers the lists
  /// of its contiguous share of the queries (counting first and gathering again tested every
  /// candidate twice). The first thread's buffer, reserved for the whole list, becomes the
  /// list, the others' shares copied after its own; their buffers are reserved for their share
  /// of the last list and some (grown by doubling and kept, they had held up to twice the list
  /// again: in 3D 0.37 KiB a particle).
  NeighborList lists(const std::vector<Vec<Dim>>& queries, const std::vector<std::int64_t>& skip,
                     bool self) {
    const std::size_t n = queries.size();
    auto skipped = [&](std::int64_t k) { return self ? k : skip.empty() ? -1 : skip[k]; };
    NeighborList list;
    list.offset.assign(n + 1, 0);
    found_.resize(static_cast<std::size_t>(omp_get_max_threads()));
    // Entries a query, from the last list (and a start for the first): 5% over, as the
    // neighbor count drifts from step to step.
    const double per_query = last_queries_ > 0 ? 1.05 * static_cast<double>(last_entries_) /
                                                     static_cast<double>(last_queries_)
                                               : 0.0;
    std::vector<std::int32_t>& first = found_[0].index;
    first.clear();
    first.reserve(static_cast<std::size_t>(per_query * static_cast<double>(n)));
#pragma omp parallel
    {
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const auto threads = static_cast<std::size_t>(omp_get_num_threads());
      const std::size_t k0 = n * t / threads, k1 = n * (t + 1) / threads;
      std::vector<std::int32_t>& mine = found_[t].index;
      if (t > 0) {
        const auto share = static_cast<std::size_t>(per_query * static_cast<double>(k1 - k0));
        if (mine.capacity() > share + share / 4 + 1024) std::vector<std::int32_t>().swap(mine);
        mine.clear();
        mine.reserve(share);
      }
      for (std::size_t k = k0; k < k1; ++k) {
        const std::size_t start = mine.size();
        for_each_candidate(queries[k], skipped(static_cast<std::int64_t>(k)),
                           [&](std::int32_t j) { mine.push_back(j); });
        // Sorted neighbors give a deterministic order for sums (repeatable results).
        std::sort(mine.begin() + static_cast<std::ptrdiff_t>(start), mine.end());
        list.offset[k + 1] = static_cast<std::int64_t>(mine.size() - start);
      }
#pragma omp barrier
#pragma omp single
      {
        for (std::size_t k = 0; k < n; ++k)
          list.offset[k + 1] += list.offset[k];
        first.resize(static_cast<std::size_t>(list.offset[n])); // its own share kept
      }
      if (t > 0)
        std::copy(mine.begin(), mine.end(),
                  first.begin() + static_cast<std::ptrdiff_t>(list.offset[k0]));
    }
    list.index = std::move(first);
    last_queries_ = n;
    last_entries_ = list.index.size();
    return list;
  }

  // Cells of at least half the radius: the candidates of a query are the runs of cells along x,
  // one per row of cells its ball reaches (a 5^3 block, less the rows out of reach, holds about
  // half the candidates of a 3^3 block of radius-wide cells).
  void bin(const std::vector<Vec<Dim>>& x) {
    const std::size_t n = x.size();
    const double width = radius_ / kCellsPerRadius;
    origin_ = Vec<Dim>::Zero();
    for (int d = 0; d < Dim; ++d) {
      if (box_.periodic[d]) {
        origin_[d] = box_.lo[d];
        ncell_[d] = std::max<std::int64_t>(
            3 * kCellsPerRadius,
            static_cast<std::int64_t>(std::floor((box_.hi[d] - box_.lo[d]) / width)));
        cell_size_[d] = (box_.hi[d] - box_.lo[d]) / static_cast<double>(ncell_[d]);
      } else {
        double lo = n ? x[0][d] : 0.0, hi = lo;
        for (const auto& p : x) {
          lo = std::min(lo, p[d]);
          hi = std::max(hi, p[d]);
        }
        origin_[d] = lo;
        cell_size_[d] = width;
        ncell_[d] = static_cast<std::int64_t>(std::floor((hi - lo) / width)) + 1;
      }
    }
    std::int64_t total = 1;
    for (int d = 0; d < Dim; ++d)
      total *= ncell_[d];
    cell_start_.assign(static_cast<std::size_t>(total + 1), 0);
    cell_of_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      cell_of_[i] = linear(cell_coords(x[i]));
      ++cell_start_[cell_of_[i] + 1];
    }
    for (std::int64_t c = 0; c < total; ++c)
      cell_start_[c + 1] += cell_start_[c];
    sorted_.resize(n);
    std::vector<std::int64_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      sorted_[fill[cell_of_[i]]++] = static_cast<std::int32_t>(i);
    // The positions in cell order: a run's candidates are read from one contiguous stretch.
    sorted_position_.resize(n);
    for (std::size_t s = 0; s < n; ++s)
      sorted_position_[s] = x[static_cast<std::size_t>(sorted_[s])];
  }

  /// Where a point lies along direction d, in cells from the origin.
  double coordinate(double x, int d) const {
    return (x - origin_[d]) / cell_size_[d];
  }

  CellIndex cell_coords(const Vec<Dim>& p) const {
    CellIndex c;
    for (int d = 0; d < Dim; ++d) {
      auto k = static_cast<std::int64_t>(std::floor(coordinate(p[d], d)));
      if (box_.periodic[d]) k = wrapped(k, d);
      c[d] = std::clamp<std::int64_t>(k, 0, ncell_[d] - 1);
    }
    return c;
  }

  static constexpr int kCellsPerRadius = 2; // cells across a radius

  std::int64_t wrapped(std::int64_t k, int d) const {
    return ((k % ncell_[d]) + ncell_[d]) % ncell_[d];
  }

  std::int64_t linear(const CellIndex& c) const {
    std::int64_t l = 0;
    for (int d = Dim - 1; d >= 0; --d)
      l = l * ncell_[d] + c[d];
    return l;
  }

  /// Calls f(j) for every binned point j within the radius of xi, but skip.
  template <class F> void for_each_candidate(const Vec<Dim>& xi, std::int64_t skip, F&& f) const {
    const double r2 = radius_ * radius_;
    // A margin of cells, so that rounding in the cell coordinates never drops a point just
    // inside the radius (it only adds candidates, which the distance test removes).
    constexpr double margin = 1e-6;
    // The query in cell units, and the cells its ball reaches along each direction (unwrapped
    // along periodic ones; cut to the grid along the others).
    std::array<double, Dim> c;
    CellIndex lo, hi;
    for (int d = 0; d < Dim; ++d) {
      c[d] = coordinate(xi[d], d);
      const double reach = radius_ / cell_size_[d] + margin;
      lo[d] = static_cast<std::int64_t>(std::floor(c[d] - reach));
      hi[d] = static_cast<std::int64_t>(std::floor(c[d] + reach));
      if (!box_.periodic[d]) {
        lo[d] = std::max<std::int64_t>(lo[d], 0);
        hi[d] = std::min<std::int64_t>(hi[d], ncell_[d] - 1);
        if (lo[d] > hi[d]) return;
      }
    }
    // A cell reached across a periodic face (an unwrapped index k = k_w + m ncell) holds the
    // images m lengths away: x_i - x_j is shifted by that for the whole cell, instead of
    // rounding it per candidate (a division and a libm round for every candidate of a seam
    // cell: the 3D slab's search took 1.7x as long as without its periodic y). The same
    // separation to the bit wherever it is under the radius; a candidate still over half a
    // length away (a point outside the box) falls back to the minimum image.
    auto image = [&](std::int64_t k, int d, CellIndex& cell, Vec<Dim>& shift) {
      if (!box_.periodic[d]) {
        cell[d] = k;
        return false;
      }
      cell[d] = wrapped(k, d);
      const auto m = (k - cell[d]) / ncell_[d];
      shift[d] = -static_cast<double>(m) * (box_.hi[d] - box_.lo[d]);
      return m != 0;
    };
    CellIndex row = lo; // the cell of the run along x (row[0] unused)
    while (true) {
      // Rows out of the ball's reach (their nearest distance to it) are skipped. (Cutting each
      // run to the ball's chord at its row as well made the search slower: 3.9 against 3.1 ms
      // at 40k in 2D, 18.6 against 17.1 in 3D.)
      double gap2 = 0.0;
      for (int d = 1; d < Dim; ++d) {
        const auto k = static_cast<double>(row[d]);
        const double gap = std::max({k - c[d], c[d] - (k + 1.0), 0.0}) - margin;
        if (gap > 0) gap2 += gap * gap * cell_size_[d] * cell_size_[d];
      }
      if (gap2 < r2) {
        CellIndex cell;
        Vec<Dim> shift = Vec<Dim>::Zero();
        bool seam = false;
        for (int d = 1; d < Dim; ++d)
          seam |= image(row[d], d, cell, shift);
        std::int64_t x0 = lo[0];
        const std::int64_t x1 = hi[0];
        // The run, in stretches that stay on one side of a periodic x face.
        while (x0 <= x1) {
          const bool seam_x = image(x0, 0, cell, shift);
          const std::int64_t last =
              box_.periodic[0] ? std::min(x1, x0 + (ncell_[0] - 1 - cell[0])) : x1;
          const std::int64_t first_cell = linear(cell);
          const std::int64_t end = cell_start_[first_cell + (last - x0) + 1];
          const bool across = seam || seam_x;
          for (std::int64_t s = cell_start_[first_cell]; s < end; ++s) {
            const std::int32_t j = sorted_[s];
            if (j == skip) continue;
            if (across) {
              Vec<Dim> r = xi - sorted_position_[s];
              r += shift;
              if (!box_.within_half(r)) r = box_.separation(xi, sorted_position_[s]);
              if (r.squaredNorm() < r2) f(j);
            } else if (box_.separation(xi, sorted_position_[s]).squaredNorm() < r2) {
              f(j);
            }
          }
          x0 = last + 1;
        }
      }
      int d = 1;
      while (d < Dim && ++row[d] > hi[d])
        row[d] = lo[d], ++d;
      if (d == Dim) break;
    }
  }

  double radius_;
  PeriodicBox<Dim> box_;
  Vec<Dim> origin_;
  std::array<double, Dim> cell_size_{};
  std::array<std::int64_t, Dim> ncell_{};
  std::vector<std::int64_t> cell_start_;
  std::vector<std::int64_t> cell_of_;
  std::vector<std::int32_t> sorted_;
  std::vector<Vec<Dim>> sorted_position_;
  // Each thread's lists, reused across builds; a cache line each, as every push_back writes
  // the vector's end (adjacent vectors made the search 25% slower).
  struct alignas(64) ThreadLists {
    std::vector<std::int32_t> index;
  };
  std::vector<ThreadLists> found_; // [0] becomes each list
  std::size_t last_queries_ = 0, last_entries_ = 0;
};

} // namespace seep
