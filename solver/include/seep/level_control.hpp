// Water levels: the level of a water column from its water volume, its surface particles or
// the head of the water beneath, and the inflow/outflow zones that hold a level by adding water
// particles at the top of the zone or removing the highest ones ([[level_zones]];
// docs/method.md, section 13).
#pragma once

#include "seep/kernels.hpp"
#include "seep/particles.hpp"
#include "seep/scene.hpp"
#include "seep/scene_builder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace seep {

/// A box of water columns, lo..hi along every axis (the last one vertical), seen through a
/// window that is 1 inside and falls linearly to 0 over [edge - ramp, edge + ramp] at each
/// horizontal edge with a ramp. A hard edge would count whole columns of particles in or out
/// as they cross it: with columns of H/dx particles, a jump of H dx / width in the level.
template <int Dim> struct WaterColumn {
  Vec<Dim> lo, hi;
  Vec<Dim> ramp_lo = Vec<Dim>::Zero(), ramp_hi = Vec<Dim>::Zero();

  /// The window's weight at x (0 outside).
  double weight(const Vec<Dim>& x) const {
    if (x[Dim - 1] < lo[Dim - 1] || x[Dim - 1] > hi[Dim - 1]) return 0.0;
    double w = 1.0;
    for (int d = 0; d + 1 < Dim; ++d) {
      const double below = x[d] - lo[d], above = hi[d] - x[d]; // > 0 inside
      auto edge = [](double inside, double ramp) {
        if (ramp <= 0.0) return inside >= 0.0 ? 1.0 : 0.0;
        return std::clamp(0.5 + 0.5 * inside / ramp, 0.0, 1.0);
      };
      w *= std::min(edge(below, ramp_lo[d]), edge(above, ramp_hi[d]));
      if (w == 0.0) return 0.0;
    }
    return w;
  }
  bool contains(const Vec<Dim>& x) const {
    for (int d = 0; d < Dim; ++d)
      if (x[d] < lo[d] || x[d] > hi[d]) return false;
    return true;
  }
  /// The window's integral over the horizontal directions: its area, ramps or not.
  double horizontal_area() const {
    double a = 1.0;
    for (int d = 0; d + 1 < Dim; ++d)
      a *= hi[d] - lo[d];
    return a;
  }
};

/// Level of the water in a column: its floor plus the water volume seen through the window
/// over the window's area, each water particle standing for dx^dim of open water. Exact for a
/// column filled on the lattice; unlike the highest particle, not stepped by dx.
template <int Dim>
double column_level(const ParticleStore<Dim>& p, const WaterColumn<Dim>& c, double dx) {
  double n = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid) n += c.weight(p.position[i]);
  return c.lo[Dim - 1] + n * std::pow(dx, Dim) / c.horizontal_area();
}

/// The column of a level gauge: a triangular window of base [x - width/2, x + width/2] along
/// x (the whole domain across the other horizontal directions), the domain's height.
template <int Dim> WaterColumn<Dim> gauge_column(const Scene& s, const LevelGauge& g) {
  WaterColumn<Dim> c;
  for (int d = 0; d < Dim; ++d)
    c.lo[d] = s.domain_lo[d], c.hi[d] = s.domain_hi[d];
  const double quarter = 0.25 * (g.width > 0 ? g.width : 4.0 * s.dx);
  c.lo[0] = g.x - quarter;
  c.hi[0] = g.x + quarter;
  c.ramp_lo[0] = c.ramp_hi[0] = quarter;
  return c;
}

/// The columns of the domain's lattice (axes at lo + (k + 1/2) dx along each horizontal axis)
/// whose axes lie in [lo, hi] horizontally: a box of column indices.
template <int Dim> struct ColumnGrid {
  std::array<long, Dim - 1> first{}, count{};
  std::array<double, Dim - 1> origin{};
  double dx = 0.0;

  ColumnGrid() = default;
  ColumnGrid(const Scene& s, const Vec<Dim>& lo, const Vec<Dim>& hi) : dx(s.dx) {
    for (int d = 0; d + 1 < Dim; ++d) {
      origin[d] = s.domain_lo[d];
      first[d] = std::max(0L, std::lround(std::ceil((lo[d] - origin[d]) / dx - 0.5 - 1e-9)));
      const long last = std::lround(std::floor((hi[d] - origin[d]) / dx - 0.5 + 1e-9));
      count[d] = std::max(0L, last - first[d] + 1);
    }
  }
  std::size_t size() const {
    std::size_t n = 1;
    for (long c : count)
      n *= static_cast<std::size_t>(c);
    return n;
  }
  /// Horizontal position of column `flat` (first axis fastest).
  Vec<Dim - 1> axis(std::size_t flat) const {
    Vec<Dim - 1> a;
    for (int d = 0; d + 1 < Dim; ++d) {
      const auto c = static_cast<std::size_t>(count[d]);
      a[d] = origin[d] + (first[d] + static_cast<long>(flat % c) + 0.5) * dx;
      flat /= c;
    }
    return a;
  }
  /// The column whose axis is within half a spacing of x, or -1.
  long slot(const Vec<Dim>& x) const {
    long flat = 0, stride = 1;
    for (int d = 0; d + 1 < Dim; ++d) {
      const long k = std::lround(std::floor((x[d] - origin[d]) / dx)) - first[d];
      if (k < 0 || k >= count[d]) return -1;
      flat += k * stride;
      stride *= count[d];
    }
    return flat;
  }
};

/// Level of the water's surface in a window: over the lattice columns, weighted by the window
/// at their axes, the highest water particle within half a spacing of the axis plus half a
/// spacing (the water's edge above a row of centres; a dry column reads the window's floor).
/// Unlike column_level it does not count the water's volume: where the solver lets the water
/// compress, the surface, and the pressure beneath it, sit lower than the volume says. Open
/// water only (the half spacing is dx).
template <int Dim>
double surface_level(const ParticleStore<Dim>& p, const WaterColumn<Dim>& c,
                     const ColumnGrid<Dim>& grid) {
  const int up = Dim - 1;
  std::vector<double> top(grid.size(), -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != ParticleType::fluid) continue;
    const Vec<Dim>& x = p.position[i];
    if (x[up] < c.lo[up] || x[up] > c.hi[up]) continue;
    if (const long k = grid.slot(x); k >= 0) top[k] = std::max(top[k], x[up]);
  }
  double sum = 0.0, weights = 0.0;
  for (std::size_t k = 0; k < top.size(); ++k) {
    Vec<Dim> at;
    const Vec<Dim - 1> a = grid.axis(k);
    for (int d = 0; d < up; ++d)
      at[d] = a[d];
    at[up] = c.lo[up];
    const double w = c.weight(at);
    sum += w * (std::isfinite(top[k]) ? top[k] + 0.5 * grid.dx : c.lo[up]);
    weights += w;
  }
  return weights > 0 ? sum / weights : c.lo[up];
}

/// The water fraction of the kernel, c(x) = sum_j W(x - x_j) / S over the water particles,
/// S the same sum at a point half a spacing above a row of an unbounded lattice: so c = 1/2
/// exactly at the water's edge of a flat lattice (the half-space's sum is half the whole one by
/// symmetry), and c varies smoothly as particles move. The water beyond a side wall is the
/// mirror image of the water before it (a flat surface reads flat up to the wall), beyond a
/// periodic side its periodic image.
template <int Dim> struct WaterFraction {
  enum class Side { open, wall, periodic };
  Kernel<Dim> kernel{KernelType::cubic_spline, 1.0};
  double half_row_sum = 1.0;
  std::array<double, Dim> lo{}, hi{};
  std::array<Side, Dim> side_lo{}, side_hi{};

  WaterFraction() = default;
  explicit WaterFraction(const Scene& s) : kernel(s.kernel, s.h_over_dx * s.dx) {
    Vec<Dim> half_row = Vec<Dim>::Zero();
    half_row[Dim - 1] = 0.5 * s.dx;
    half_row_sum = 0.0;
    for_each_lattice_offset(kernel, s.dx, [&](const Vec<Dim>& r) {
      half_row_sum += kernel.value((r + half_row).norm());
    });
    for (int d = 0; d < Dim; ++d) {
      lo[d] = s.domain_lo[d];
      hi[d] = s.domain_hi[d];
      const bool periodic = d < static_cast<int>(s.periodic.size()) && s.periodic[d];
      side_lo[d] = periodic ? Side::periodic : has_wall_face(s, d, false) ? Side::wall : Side::open;
      side_hi[d] = periodic ? Side::periodic : has_wall_face(s, d, true) ? Side::wall : Side::open;
    }
  }

  /// Calls f for x and for each of its images across the horizontal sides within the support
  /// of x (at most 2^(Dim-1) points; no allocation, as it runs for every particle).
  template <class F> void for_each_image(const Vec<Dim>& x, F&& f) const {
    std::array<Vec<Dim>, 1 << (Dim - 1)> out;
    std::size_t n = 0;
    out[n++] = x;
    const double r = kernel.support();
    for (int d = 0; d + 1 < Dim; ++d) {
      const std::size_t m = n;
      for (std::size_t q = 0; q < m; ++q) {
        Vec<Dim> y = out[q];
        if (y[d] - lo[d] < r && side_lo[d] != Side::open)
          y[d] = side_lo[d] == Side::wall ? 2 * lo[d] - y[d] : y[d] + (hi[d] - lo[d]);
        else if (hi[d] - y[d] < r && side_hi[d] != Side::open)
          y[d] = side_hi[d] == Side::wall ? 2 * hi[d] - y[d] : y[d] - (hi[d] - lo[d]);
        else
          continue;
        out[n++] = y;
      }
    }
    for (std::size_t q = 0; q < n; ++q)
      f(out[q]);
  }
};

/// Level of the water's edge in a window: over the lattice columns, weighted by the window at
/// their axes, the highest height on the axis where the water fraction (WaterFraction) is 1/2
/// (a column whose fraction stays below 1/2 reads the window's floor). Equal to surface_level
/// on the lattice; unlike it, it does not depend on which column a surface particle's centre
/// falls in, which reads a disordered surface low by a share of dx (the highest particle of a
/// column whose surface particle sits just outside it is a row lower) and makes the reading
/// jump as particles cross the columns' borders. Its noise is the surface's own motion. The
/// criterion is that of DualSPHysics' water-level gauges (kernel-interpolated mass at half its
/// reference). Open water only.
template <int Dim>
double fraction_level(const ParticleStore<Dim>& p, const WaterColumn<Dim>& c,
                      const ColumnGrid<Dim>& grid, const WaterFraction<Dim>& fraction) {
  const int up = Dim - 1;
  const double support = fraction.kernel.support();
  const double dx = grid.dx;
  // Each column's water particles within the support of its axis, by height.
  std::vector<std::vector<Vec<Dim>>> near(grid.size());
  const int reach = static_cast<int>(std::ceil(support / dx));
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != ParticleType::fluid) continue;
    if (p.position[i][up] < c.lo[up] - support || p.position[i][up] > c.hi[up] + support) continue;
    fraction.for_each_image(p.position[i], [&](const Vec<Dim>& x) {
      // The columns whose axes are within the support horizontally: a box of column offsets.
      std::array<int, Dim - 1> k{};
      k.fill(-reach);
      for (;;) {
        Vec<Dim> shifted = x;
        for (int d = 0; d < up; ++d)
          shifted[d] += k[d] * dx;
        if (const long slot = grid.slot(shifted); slot >= 0) {
          const Vec<Dim - 1> a = grid.axis(static_cast<std::size_t>(slot));
          double r2 = 0.0;
          for (int d = 0; d < up; ++d)
            r2 += (x[d] - a[d]) * (x[d] - a[d]);
          if (r2 < support * support) near[static_cast<std::size_t>(slot)].push_back(x);
        }
        int d = 0;
        while (d < up && ++k[d] > reach)
          k[d++] = -reach;
        if (d == up) break;
      }
    });
  }
  double sum = 0.0, weights = 0.0;
  for (std::size_t slot = 0; slot < near.size(); ++slot) {
    auto& column = near[slot];
    std::sort(column.begin(), column.end(),
              [](const Vec<Dim>& a, const Vec<Dim>& b) { return a[Dim - 1] < b[Dim - 1]; });
    Vec<Dim> at;
    const Vec<Dim - 1> a = grid.axis(slot);
    for (int d = 0; d < up; ++d)
      at[d] = a[d];
    auto fraction_at = [&](double z) {
      at[up] = z;
      auto first = std::lower_bound(column.begin(), column.end(), z - support,
                                    [](const Vec<Dim>& x, double v) { return x[Dim - 1] < v; });
      double w = 0.0;
      for (auto it = first; it != column.end() && (*it)[up] < z + support; ++it)
        w += fraction.kernel.value((*it - at).norm());
      return w / fraction.half_row_sum;
    };
    double level = c.lo[up];
    if (!column.empty()) {
      // Down from above the highest particle in quarter spacings to the first height with
      // fraction >= 1/2, then bisect the last interval.
      double z = column.back()[up] + support;
      while (z > c.lo[up] && fraction_at(z) < 0.5)
        z -= 0.25 * dx;
      if (z > c.lo[up]) {
        double lo = z, hi = z + 0.25 * dx;
        for (int it = 0; it < 40 && hi - lo > 1e-9 * dx; ++it) {
          const double mid = 0.5 * (lo + hi);
          (fraction_at(mid) >= 0.5 ? lo : hi) = mid;
        }
        level = 0.5 * (lo + hi);
      }
    }
    at[up] = c.lo[up];
    const double w = c.weight(at);
    sum += w * level;
    weights += w;
  }
  return weights > 0 ? sum / weights : c.lo[up];
}

/// Hydraulic level under a window: the window-weighted mean of P/(rho g) + z over its open-water
/// particles deeper than 3 dx below its volume level `volume` (column_level; the surface band's
/// pressure is the half-spacing value, not a reading of the head). NaN where there are none.
template <int Dim>
double hydraulic_level(const ParticleStore<Dim>& p, const WaterColumn<Dim>& c, double volume,
                       double dx, double rho_g) {
  const int up = Dim - 1;
  const double below = volume - 3.0 * dx;
  double sum = 0.0, weights = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != ParticleType::fluid || p.porosity[i] < 1.0 - 1e-9) continue;
    if (p.position[i][up] > below) continue;
    if (const double w = c.weight(p.position[i]); w > 0) {
      sum += w * (p.pressure[i] / rho_g + p.position[i][up]);
      weights += w;
    }
  }
  return weights > 0 ? sum / weights : std::numeric_limits<double>::quiet_NaN();
}

/// A window and how its level is read: "volume" (column_level), "surface" (surface_level),
/// "fraction" (fraction_level) or "hydraulic" (hydraulic_level). A level zone filters all but
/// the first in time (LevelController).
template <int Dim> struct LevelMeter {
  WaterColumn<Dim> window;
  ColumnGrid<Dim> grid;
  LevelMeasure measure = LevelMeasure::volume;
  WaterFraction<Dim> fraction;
  double dx = 0.0, rho_g = 1.0;

  LevelMeter() = default;
  // The grid spans the window's ramps too: the columns there count with their weight.
  LevelMeter(const Scene& s, const WaterColumn<Dim>& c, LevelMeasure how)
      : window(c), grid(s, c.lo - c.ramp_lo, c.hi + c.ramp_hi), measure(how), fraction(s),
        dx(s.dx) {
    double g2 = 0.0;
    for (double g : s.gravity)
      g2 += g * g;
    rho_g = g2 > 0 ? s.rho * std::sqrt(g2) : 1.0;
  }
  double level(const ParticleStore<Dim>& p) const {
    return reading(p, column_level(p, window, dx));
  }
  /// The level, given the window's volume level (column_level) already counted.
  double reading(const ParticleStore<Dim>& p, double volume) const {
    switch (measure) {
    case LevelMeasure::surface:
      return surface_level(p, window, grid);
    case LevelMeasure::fraction:
      return fraction_level(p, window, grid, fraction);
    case LevelMeasure::hydraulic:
      return hydraulic_level(p, window, volume, dx, rho_g);
    case LevelMeasure::volume:
      break;
    }
    return volume;
  }
};

/// The top of the water in a column of particle heights: counted up from the lowest, the last
/// height before a gap wider than max_gap (spray above the surface is not part of it). Sorts
/// the heights; -inf for none.
inline double water_top(std::vector<double>& heights, double max_gap) {
  std::sort(heights.begin(), heights.end());
  double top = -std::numeric_limits<double>::infinity();
  for (double z : heights) {
    if (std::isfinite(top) && z - top > max_gap) break;
    top = z;
  }
  return top;
}

/// What a zone did in one step.
struct LevelAction {
  int added = 0, removed = 0;
};

/// Holds the level of each [[level_zones]] entry. After each step: the deficit in particles,
/// (target - level) area / dx^dim, is rounded toward zero (level: the volume count plus the
/// reading's filtered offset from it, `filter_time`); that many particles (at most one per
/// lattice column of the zone per step) are added on top of the lowest columns, one lattice
/// spacing above the column's highest particle, at rest, or the highest particles
/// are removed. So the level dithers within one particle's share of the target. A zone whose
/// role is "inflow" only adds, one whose role is "outflow" only removes. A zone with a sensor
/// (a level gauge) steers to its target plus a trim, from the end of the ramp on, so the level
/// held is the gauge's, whatever the zone's own reading makes of the water it adds and damps:
/// the trim integrates the gauge's miss ("integral") or is the time-averaged difference of the
/// zone's reading and the gauge's ("offset": a bias estimate, which forgets a surge at the gauge
/// instead of winding up on it).
template <int Dim> class LevelController {
public:
  LevelController(const Scene& s) : dx_(s.dx), domain_lo_(s.domain_lo), domain_hi_(s.domain_hi) {
    for (const LevelZone& z : s.level_zones) {
      Zone zone;
      zone.spec = z;
      WaterColumn<Dim> box;
      for (int d = 0; d < Dim; ++d)
        box.lo[d] = z.lo[d], box.hi[d] = z.hi[d];
      // Soft edges inside the domain (water flows through them), hard ones on its walls.
      for (int d = 0; d + 1 < Dim; ++d) {
        const double tol = 1e-9 * dx_;
        box.ramp_lo[d] = z.lo[d] > s.domain_lo[d] + tol ? dx_ : 0.0;
        box.ramp_hi[d] = z.hi[d] < s.domain_hi[d] - tol ? dx_ : 0.0;
      }
      zone.meter = LevelMeter<Dim>(s, box, z.measure);
      for (const LevelGauge& g : s.level_gauges)
        if (g.name == z.sensor)
          zone.sensor = LevelMeter<Dim>(s, gauge_column<Dim>(s, g), g.measure);
      // Lattice columns of the domain lattice inside the zone (horizontal coordinates): where
      // water is added.
      const ColumnGrid<Dim> inside(s, box.lo, box.hi);
      for (std::size_t c = 0; c < inside.size(); ++c)
        zone.columns.push_back(inside.axis(c));
      zones_.push_back(std::move(zone));
    }
  }

  bool empty() const { return zones_.empty(); }
  std::size_t size() const { return zones_.size(); }
  const LevelZone& zone(std::size_t k) const { return zones_[k].spec; }

  /// Records the levels at t = 0, from which the targets ramp.
  void start(const ParticleStore<Dim>& p) {
    for (Zone& z : zones_)
      z.start_level = z.meter.level(p);
  }

  /// The levels recorded by start(), for a checkpoint; restore_start_levels puts them back.
  std::vector<double> start_levels() const { return per_zone(&Zone::start_level); }
  void restore_start_levels(const std::vector<double>& levels) {
    restore_per_zone(levels, &Zone::start_level, "start levels");
  }

  /// The zone's level. Surface or hydraulic with a filter: the volume level plus the filtered
  /// offset of the reading from it (the reading jitters step to step by more than one
  /// particle's share, the count is blind to the column's compression).
  double level(const ParticleStore<Dim>& p, std::size_t k) const {
    const Zone& z = zones_[k];
    if (!filtered(z)) return z.meter.level(p);
    return column_level(p, z.meter.window, dx_) + z.offset;
  }

  /// The filtered zones' offsets, for a checkpoint; restore_offsets puts them back.
  std::vector<double> offsets() const { return per_zone(&Zone::offset); }
  void restore_offsets(const std::vector<double>& offsets) {
    restore_per_zone(offsets, &Zone::offset, "offsets");
  }

  /// The level the zone steers its own reading to at time t: the ramped target plus the trim.
  double target(std::size_t k, double t) const {
    return scene_target(zones_[k], t) + zones_[k].trim;
  }

  /// The sensor zones' trims (0 for the others), for a checkpoint; restore_trims puts them back.
  std::vector<double> trims() const { return per_zone(&Zone::trim); }
  void restore_trims(const std::vector<double>& trims) {
    restore_per_zone(trims, &Zone::trim, "trims");
  }

  /// Damps the zones' velocities over a step dt, then adds or removes water in every zone for
  /// the targets at time t.
  std::vector<LevelAction> apply(ParticleStore<Dim>& p, double t, double dt, double mass) {
    std::vector<LevelAction> actions(zones_.size());
    std::vector<std::uint8_t> drop;
    for (std::size_t k = 0; k < zones_.size(); ++k) {
      Zone& z = zones_[k];
      // The level before the damping, which moves no particle: one volume count per step.
      double now;
      if (filtered(z)) {
        const double volume = column_level(p, z.meter.window, dx_);
        const double sample = z.meter.reading(p, volume) - volume;
        if (std::isfinite(sample))
          z.offset += (1.0 - std::exp(-dt / z.spec.filter_time)) * (sample - z.offset);
        now = volume + z.offset;
      } else {
        now = z.meter.level(p);
      }
      // Not during the ramp: the gauge lags the rising zone, and the trim would wind up.
      if (z.sensor && t >= z.spec.ramp_time)
        if (const double reading = z.sensor->level(p); std::isfinite(reading)) {
          if (z.spec.sensor_trim == LevelSensorTrim::offset)
            z.trim += (1.0 - std::exp(-dt / z.spec.sensor_time)) * (now - reading - z.trim);
          else
            z.trim += dt / z.spec.sensor_time * (z.spec.level - reading);
        }
      if (z.spec.damping_time > 0.0) {
        // Weighted by the zone's window, so the damping fades in over its soft edges.
        const double rate = (1.0 - std::exp(-dt / z.spec.damping_time));
        for (std::size_t i = 0; i < p.size(); ++i)
          if (p.type[i] == ParticleType::fluid)
            if (const double w = z.meter.window.weight(p.position[i]); w > 0)
              p.velocity[i] *= 1.0 - rate * w;
      }
      const double per_particle = std::pow(dx_, Dim) / z.meter.window.horizontal_area();
      const double deficit = (target(k, t) - now) / per_particle;
      const auto count = static_cast<long>(
          std::min<double>(std::abs(std::trunc(deficit)), static_cast<double>(z.columns.size())));
      // An inflow zone only adds, an outflow zone only removes.
      if (count == 0 ||
          (deficit > 0 ? z.spec.role == LevelRole::outflow : z.spec.role == LevelRole::inflow))
        continue;
      if (deficit > 0)
        actions[k].added = add(p, z, count, mass);
      else
        actions[k].removed = mark_highest(p, z, count, drop);
    }
    if (!drop.empty()) p.erase(drop);
    return actions;
  }

private:
  struct Zone {
    LevelZone spec;
    LevelMeter<Dim> meter;
    double offset = 0.0; // filtered: the reading minus the volume level, filtered in time
    std::optional<LevelMeter<Dim>> sensor; // the gauge whose level the zone holds
    double trim = 0.0; // added to the target: the sensor's integrated miss or averaged offset
    std::vector<Vec<Dim - 1>> columns;
    double start_level = 0.0;
  };

  static double scene_target(const Zone& z, double t) {
    if (z.spec.ramp_time <= 0.0 || t >= z.spec.ramp_time) return z.spec.level;
    return z.start_level + (z.spec.level - z.start_level) * t / z.spec.ramp_time;
  }

  // Whether the zone steers by its volume level plus a filtered offset (a start on the lattice
  // has offset 0: there the three readings agree).
  static bool filtered(const Zone& z) {
    return z.meter.measure != LevelMeasure::volume && z.spec.filter_time > 0.0;
  }

  // One value of every zone, for a checkpoint, and back; a count that is not the scene's is a
  // foreign checkpoint.
  std::vector<double> per_zone(double Zone::*field) const {
    std::vector<double> out;
    for (const Zone& z : zones_)
      out.push_back(z.*field);
    return out;
  }
  void restore_per_zone(const std::vector<double>& values, double Zone::*field,
                        const std::string& what) {
    if (values.size() != zones_.size())
      throw SceneError("checkpoint holds " + std::to_string(values.size()) + " level-zone " + what +
                       "; the scene has " + std::to_string(zones_.size()) + " [[level_zones]]");
    for (std::size_t k = 0; k < zones_.size(); ++k)
      zones_[k].*field = values[k];
  }

  // New water goes one spacing above the top of the water within one spacing of the column's
  // axis (so never into the water, where a particle closer than dx to its neighbors would be
  // squeezed out by the density term), at rest: reservoir water. (With the velocity of the
  // particle below, water added where the surface was drawn down, at the zone's open edge, kept
  // its downward motion: a plunging jet there that stirred the Kasama sea basin to 0.5 m/s rms,
  // against 0.15 m/s at rest; docs/method.md, section 13.) The top of the water is the last
  // height of the column's particles, counted up from its lowest, before a gap of more than two
  // spacings (a band two spacings wide holds about two particles per spacing of height): spray
  // above it is not water to stand on. Stacked on the highest particle instead, new water fell
  // from the spray's height and fed it: at dx = 5 mm the Kasama sea zone rained, its surface
  // reading held at the target by falling drops while the water beneath stood 7.5 cm lower.
  int add(ParticleStore<Dim>& p, const Zone& z, long count, double mass) {
    const int up = Dim - 1;
    std::vector<std::size_t> near; // every particle near the zone, water or boundary
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec<Dim>& x = p.position[i];
      bool close = true;
      for (int d = 0; d < Dim; ++d)
        close =
            close && x[d] > z.meter.window.lo[d] - 2 * dx_ && x[d] < z.meter.window.hi[d] + 2 * dx_;
      if (close) near.push_back(i);
    }
    std::vector<std::vector<double>> heights(z.columns.size());
    for (std::size_t c = 0; c < z.columns.size(); ++c)
      for (std::size_t i : near) {
        if (p.type[i] != ParticleType::fluid) continue;
        bool in = true;
        for (int d = 0; d < up; ++d)
          in = in && std::abs(p.position[i][d] - z.columns[c][d]) < dx_;
        if (in) heights[c].push_back(p.position[i][up]);
      }
    std::vector<double> top(z.columns.size());
    for (std::size_t c = 0; c < z.columns.size(); ++c)
      top[c] = water_top(heights[c], 2.0 * dx_);
    std::vector<std::size_t> order(z.columns.size());
    for (std::size_t c = 0; c < order.size(); ++c)
      order[c] = c;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return top[a] < top[b]; });
    int added = 0;
    for (std::size_t c : order) {
      if (added == count) break;
      Vec<Dim> x;
      for (int d = 0; d < up; ++d)
        x[d] = z.columns[c][d];
      // A dry column starts at the zone's lowest lattice point.
      x[up] =
          !heights[c].empty()
              ? top[c] + dx_
              : domain_lo_[up] +
                    (std::ceil((z.meter.window.lo[up] - domain_lo_[up]) / dx_ - 0.5) + 0.5) * dx_;
      if (x[up] > z.meter.window.hi[up] || x[up] > domain_hi_[up]) continue;
      bool free = true;
      for (std::size_t i : near)
        free = free && (p.position[i] - x).squaredNorm() > 0.81 * dx_ * dx_; // 0.9 dx
      if (!free) continue;
      p.add(x, ParticleType::fluid, mass);
      near.push_back(p.size() - 1);
      ++added;
    }
    return added;
  }

  int mark_highest(const ParticleStore<Dim>& p, const Zone& z, long count,
                   std::vector<std::uint8_t>& drop) const {
    std::vector<std::size_t> in;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == ParticleType::fluid && z.meter.window.contains(p.position[i]))
        in.push_back(i);
    count = std::min<long>(count, static_cast<long>(in.size()));
    std::partial_sort(in.begin(), in.begin() + count, in.end(), [&](std::size_t a, std::size_t b) {
      return p.position[a][Dim - 1] > p.position[b][Dim - 1];
    });
    drop.resize(p.size(), 0);
    for (long q = 0; q < count; ++q)
      drop[in[q]] = 1;
    return static_cast<int>(count);
  }

  double dx_;
  std::vector<double> domain_lo_, domain_hi_;
  std::vector<Zone> zones_;
};

} // namespace seep
