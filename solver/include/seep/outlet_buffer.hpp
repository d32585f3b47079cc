// Outlets ([[outlets]]): a buffer box under a drained face (a seepage face at atmospheric
// pressure, the falling-head permeameter's base) through which water leaves the model. The
// water in the box is no free surface: it carries the Dirichlet value of the outlet's pressure
// condition and moves with the water just above the face, so the rows above the face keep a full,
// unstretched support. Without it the water that leaves the soil hangs below it and falls away,
// the PPE's tension there is clamped, and P = 0 reaches rows into the soil (docs/method.md,
// section 10). One class per pressure condition, chosen by outlets[].pressure.
#pragma once

#include "seep/particles.hpp"
#include "seep/scene_choices.hpp"
#include "seep/sph_operators.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace seep {

/// One outlet: the buffer box; its top (hi along the last axis) is the face the water leaves
/// through, downward.
template <int Dim> struct OutletBox {
  Vec<Dim> lo, hi;
  OutletPressure pressure = OutletPressure::extrapolated;
};

/// The buffer's Dirichlet values from the last step's pressure of the water above the face.
template <int Dim> class OutletPressureCondition {
public:
  virtual ~OutletPressureCondition() = default;
  /// P at depth `below` (> 0) under the face, given the slope dP/dz of the water above it.
  virtual double value(double below, double slope) const = 0;
};

/// P = -slope * below: the pressure above the face continued linearly through it, so that P = 0
/// sits on the face itself (a linear field is then an exact discrete solution across it; the
/// values below the face are negative, a boundary condition and no water's tension).
template <int Dim> class ExtrapolatedOutletPressure final : public OutletPressureCondition<Dim> {
public:
  double value(double below, double slope) const override { return -slope * below; }
};

/// P = 0 in the whole buffer: the zero sits about half a spacing under the face (the first
/// Dirichlet row), an O(dx) longer column.
template <int Dim> class ZeroOutletPressure final : public OutletPressureCondition<Dim> {
public:
  double value(double, double) const override { return 0.0; }
};

/// Removes the water that has left a buffer through its bottom: it has left the model (a level
/// zone below would keep the first particles out of the buffer, which then feel its negative
/// values beside their own P = 0). Returns how many.
template <int Dim>
long remove_outflow(ParticleStore<Dim>& p, const std::vector<OutletBox<Dim>>& boxes) {
  constexpr int up = Dim - 1;
  std::vector<std::uint8_t> drop(p.size(), 0);
  long count = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != ParticleType::fluid) continue;
    for (const OutletBox<Dim>& box : boxes) {
      bool across = p.position[i][up] < box.lo[up];
      for (int d = 0; d < up; ++d)
        across = across && p.position[i][d] >= box.lo[d] && p.position[i][d] <= box.hi[d];
      if (across) drop[i] = 1;
    }
    count += drop[i];
  }
  if (count > 0) p.erase(drop);
  return count;
}

template <int Dim> class Outlets {
public:
  /// band: the height above each face from which its slope and velocity are read (a kernel
  /// support, the reach of the buffer's water into the rows above).
  Outlets(std::vector<OutletBox<Dim>> boxes, double band) : boxes_(std::move(boxes)), band_(band) {
    for (const OutletBox<Dim>& b : boxes_)
      if (b.pressure == OutletPressure::zero)
        conditions_.push_back(std::make_unique<ZeroOutletPressure<Dim>>());
      else
        conditions_.push_back(std::make_unique<ExtrapolatedOutletPressure<Dim>>());
  }
  bool empty() const { return boxes_.empty(); }

  /// The geometry of this step: which water is in a buffer (a Dirichlet particle) and which is
  /// in the band above its face, and each band's slope dP/dz (least squares, P^n).
  void update(const ParticleStore<Dim>& p, std::vector<std::uint8_t>& surface) {
    if (boxes_.empty()) return; // no per-particle state in scenes without outlets
    const std::size_t n = p.size();
    buffer_of_.assign(n, -1);
    band_of_.assign(n, -1);
    slope_.assign(boxes_.size(), 0.0);
    for (std::size_t b = 0; b < boxes_.size(); ++b) {
      const OutletBox<Dim>& box = boxes_[b];
      const double face = box.hi[up];
      double sz = 0, sp = 0, szz = 0, szp = 0;
      long count = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (p.type[i] != ParticleType::fluid || !across(box, p.position[i])) continue;
        const double z = p.position[i][up] - face;
        if (z < 0 && p.position[i][up] >= box.lo[up]) {
          buffer_of_[i] = static_cast<int>(b);
          surface[i] = 1;
        } else if (z >= 0 && z < band_) {
          band_of_[i] = static_cast<int>(b);
          sz += z, sp += p.pressure[i], szz += z * z, szp += z * p.pressure[i];
          ++count;
        }
      }
      const double var = count > 1 ? szz - sz * sz / count : 0.0;
      slope_[b] = var > 0 ? (szp - sz * sp / count) / var : 0.0; // a dry face: 0
    }
  }

  /// The buffer's Dirichlet values (after the free-surface condition set the others').
  void set_pressure(const ParticleStore<Dim>& p, std::vector<double>& ps) const {
    for (std::size_t i = 0; i < buffer_of_.size(); ++i)
      if (const int b = buffer_of_[i]; b >= 0)
        ps[i] = conditions_[b]->value(boxes_[b].hi[up] - p.position[i][up], slope_[b]);
  }

  /// Undoes the tension rule on the buffer: its values are a boundary condition.
  void restore(ParticleStore<Dim>& p, std::vector<double>& increment,
               const std::vector<double>& ps) const {
    for (std::size_t i = 0; i < buffer_of_.size(); ++i)
      if (buffer_of_[i] >= 0) {
        increment[i] += ps[i] - p.pressure[i];
        p.pressure[i] = ps[i];
      }
  }

  /// The buffer's water moves with the water above its face: it leaves as the column crosses
  /// the face, neither stretched by free fall nor left behind.
  /// The band's mean velocity after the corrector (none: the buffer keeps its own).
  void carry_velocity(ParticleStore<Dim>& p) const {
    std::vector<Vec<Dim>> sum(boxes_.size(), Vec<Dim>::Zero());
    std::vector<long> count(boxes_.size(), 0);
    for (std::size_t i = 0; i < band_of_.size(); ++i)
      if (const int b = band_of_[i]; b >= 0) sum[b] += p.velocity[i], ++count[b];
    for (std::size_t i = 0; i < buffer_of_.size(); ++i)
      if (const int b = buffer_of_[i]; b >= 0 && count[b] > 0)
        p.velocity[i] = sum[b] / static_cast<double>(count[b]);
  }

private:
  static constexpr int up = Dim - 1;
  bool across(const OutletBox<Dim>& box, const Vec<Dim>& x) const {
    for (int d = 0; d < up; ++d)
      if (x[d] < box.lo[d] || x[d] > box.hi[d]) return false;
    return true;
  }
  std::vector<OutletBox<Dim>> boxes_;
  std::vector<std::unique_ptr<OutletPressureCondition<Dim>>> conditions_;
  double band_;
  std::vector<int> buffer_of_, band_of_; // [i]: the outlet whose buffer (band) holds i, or -1
  std::vector<double> slope_;            // [b]: dP/dz above the face, from P^n
};

} // namespace seep
