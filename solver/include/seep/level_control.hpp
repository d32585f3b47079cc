// Water levels: the level of a water column from its water volume, and the inflow/outflow
// zones that hold a level by adding water particles at the top of the zone or removing the
// highest ones ([[level_zones]]; docs/method.md, section 13).
#pragma once

#include "seep/particles.hpp"
#include "seep/scene.hpp"

#include <algorithm>
#include <cmath>
#include <map>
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

/// What a zone did in one step.
struct LevelAction {
  int added = 0, removed = 0;
};

/// Holds the level of each [[level_zones]] entry. After each step: the deficit in particles,
/// (target - level) area / dx^dim, is rounded toward zero; that many particles (at most one per
/// lattice column of the zone per step) are added on top of the lowest columns, one lattice
/// spacing above the column's highest particle, with its velocity, or the highest particles
/// are removed. So the level dithers within one particle's share of the target.
template <int Dim> class LevelController {
public:
  LevelController(const Scene& s) : dx_(s.dx), domain_lo_(s.domain_lo), domain_hi_(s.domain_hi) {
    for (const LevelZone& z : s.level_zones) {
      Zone zone;
      zone.spec = z;
      for (int d = 0; d < Dim; ++d)
        zone.box.lo[d] = z.lo[d], zone.box.hi[d] = z.hi[d];
      // Soft edges inside the domain (water flows through them), hard ones on its walls.
      for (int d = 0; d + 1 < Dim; ++d) {
        const double tol = 1e-9 * dx_;
        zone.box.ramp_lo[d] = z.lo[d] > s.domain_lo[d] + tol ? dx_ : 0.0;
        zone.box.ramp_hi[d] = z.hi[d] < s.domain_hi[d] - tol ? dx_ : 0.0;
      }
      // Lattice columns of the domain lattice inside the zone (horizontal coordinates).
      std::array<std::vector<double>, Dim - 1> axis;
      for (int d = 0; d + 1 < Dim; ++d) {
        const long first = std::lround(std::ceil((z.lo[d] - s.domain_lo[d]) / dx_ - 0.5 - 1e-9));
        for (long k = std::max(0L, first);; ++k) {
          const double x = s.domain_lo[d] + (k + 0.5) * dx_;
          if (x > z.hi[d] + 1e-9 * dx_) break;
          axis[d].push_back(x);
        }
      }
      std::array<std::size_t, Dim - 1> k{};
      while (!axis[0].empty()) {
        Vec<Dim - 1> c;
        for (int d = 0; d + 1 < Dim; ++d)
          c[d] = axis[d][k[d]];
        zone.columns.push_back(c);
        int d = 0;
        while (d + 1 < Dim && ++k[d] >= axis[d].size())
          k[d++] = 0;
        if (d + 1 == Dim) break;
      }
      zones_.push_back(std::move(zone));
    }
  }

  bool empty() const { return zones_.empty(); }
  std::size_t size() const { return zones_.size(); }
  const LevelZone& zone(std::size_t k) const { return zones_[k].spec; }

  /// Records the levels at t = 0, from which the targets ramp.
  void start(const ParticleStore<Dim>& p) {
    for (Zone& z : zones_)
      z.start_level = column_level(p, z.box, dx_);
  }

  /// The levels recorded by start(), for a checkpoint; restore_start_levels puts them back.
  std::vector<double> start_levels() const {
    std::vector<double> out;
    for (const Zone& z : zones_)
      out.push_back(z.start_level);
    return out;
  }
  void restore_start_levels(const std::vector<double>& levels) {
    if (levels.size() != zones_.size())
      throw SceneError("checkpoint holds " + std::to_string(levels.size()) +
                       " level-zone start levels; the scene has " + std::to_string(zones_.size()) +
                       " [[level_zones]]");
    for (std::size_t k = 0; k < zones_.size(); ++k)
      zones_[k].start_level = levels[k];
  }

  double level(const ParticleStore<Dim>& p, std::size_t k) const {
    return column_level(p, zones_[k].box, dx_);
  }

  double target(std::size_t k, double t) const {
    const Zone& z = zones_[k];
    if (z.spec.ramp_time <= 0.0 || t >= z.spec.ramp_time) return z.spec.level;
    return z.start_level + (z.spec.level - z.start_level) * t / z.spec.ramp_time;
  }

  /// Damps the zones' velocities over a step dt, then adds or removes water in every zone for
  /// the targets at time t.
  std::vector<LevelAction> apply(ParticleStore<Dim>& p, double t, double dt, double mass) {
    std::vector<LevelAction> actions(zones_.size());
    std::vector<std::uint8_t> drop;
    for (std::size_t k = 0; k < zones_.size(); ++k) {
      const Zone& z = zones_[k];
      if (z.spec.damping_time > 0.0) {
        // Weighted by the zone's window, so the damping fades in over its soft edges.
        const double rate = (1.0 - std::exp(-dt / z.spec.damping_time));
        for (std::size_t i = 0; i < p.size(); ++i)
          if (p.type[i] == ParticleType::fluid)
            if (const double w = z.box.weight(p.position[i]); w > 0)
              p.velocity[i] *= 1.0 - rate * w;
      }
      const double per_particle = std::pow(dx_, Dim) / z.box.horizontal_area();
      const double deficit = (target(k, t) - level(p, k)) / per_particle;
      const auto count = static_cast<long>(
          std::min<double>(std::abs(std::trunc(deficit)), static_cast<double>(z.columns.size())));
      if (count == 0) continue;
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
    WaterColumn<Dim> box;
    std::vector<Vec<Dim - 1>> columns;
    double start_level = 0.0;
  };

  // New water goes one spacing above the highest water particle within one spacing of the
  // column's axis (so never into the water, where a particle closer than dx to its neighbors
  // would be squeezed out by the density term), with that particle's velocity.
  int add(ParticleStore<Dim>& p, const Zone& z, long count, double mass) {
    const int up = Dim - 1;
    std::vector<double> top(z.columns.size(), -1e300);
    std::vector<long> top_index(z.columns.size(), -1);
    std::vector<std::size_t> near; // every particle near the zone, water or boundary
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec<Dim>& x = p.position[i];
      bool close = true;
      for (int d = 0; d < Dim; ++d)
        close = close && x[d] > z.box.lo[d] - 2 * dx_ && x[d] < z.box.hi[d] + 2 * dx_;
      if (close) near.push_back(i);
    }
    for (std::size_t c = 0; c < z.columns.size(); ++c)
      for (std::size_t i : near) {
        if (p.type[i] != ParticleType::fluid) continue;
        bool in = true;
        for (int d = 0; d < up; ++d)
          in = in && std::abs(p.position[i][d] - z.columns[c][d]) < dx_;
        if (in && p.position[i][up] > top[c]) {
          top[c] = p.position[i][up];
          top_index[c] = static_cast<long>(i);
        }
      }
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
      x[up] = top_index[c] >= 0
                  ? top[c] + dx_
                  : domain_lo_[up] +
                        (std::ceil((z.box.lo[up] - domain_lo_[up]) / dx_ - 0.5) + 0.5) * dx_;
      if (x[up] > z.box.hi[up] || x[up] > domain_hi_[up]) continue;
      bool free = true;
      for (std::size_t i : near)
        free = free && (p.position[i] - x).squaredNorm() > 0.81 * dx_ * dx_; // 0.9 dx
      if (!free) continue;
      p.add(x, ParticleType::fluid, mass);
      if (top_index[c] >= 0) p.velocity.back() = p.velocity[top_index[c]];
      near.push_back(p.size() - 1);
      ++added;
    }
    return added;
  }

  int mark_highest(const ParticleStore<Dim>& p, const Zone& z, long count,
                   std::vector<std::uint8_t>& drop) const {
    std::vector<std::size_t> in;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == ParticleType::fluid && z.box.contains(p.position[i])) in.push_back(i);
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
