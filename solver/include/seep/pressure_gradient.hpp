// Pressure-gradient forms of the corrector, grad P_i. One class per form, chosen by
// solver.pressure_gradient (docs/method.md, section 5). A wall neighbor's pressure is the wall
// model's (wall_pressure.hpp).
#pragma once

#include "seep/neighbor_search.hpp"
#include "seep/particles.hpp"
#include "seep/sph_operators.hpp"
#include "seep/wall_pressure.hpp"

#include <cstdint>
#include <span>

namespace seep {

/// What a gradient form reads: the step's neighbors and pair data, the particles' types,
/// masses and densities, the volumes V_j, the correction matrices L_i (empty unless
/// needs_correction), the free-surface flags and the wall model.
template <int Dim> struct GradientState {
  const ParticleStore<Dim>& particles;
  const NeighborList& list;
  const PairData<Dim>& pairs;
  std::span<const double> volume;
  std::span<const Mat<Dim>> correction;
  std::span<const std::uint8_t> surface;
  const WallPressure<Dim>& walls;
};

template <int Dim> class PressureGradient {
public:
  virtual ~PressureGradient() = default;
  /// grad P at water particle i; hydrostatic: the share of rho g_s.x that P carries (1 for P,
  /// 1 - theta for the increment), for the wall model.
  virtual Vec<Dim> at(const GradientState<Dim>& s, std::int64_t i, std::span<const double> P,
                      double hydrostatic) const = 0;
  /// Whether at() reads the correction matrices L_i (the stepper then builds them).
  virtual bool needs_correction() const { return false; }
};

/// Neighbor k's pressure and density as water particle i sees them: a boundary neighbor's
/// through the wall model.
template <int Dim>
PressureSample neighbor_sample(const GradientState<Dim>& s, std::int64_t i, std::int64_t k,
                               std::span<const double> P, double hydrostatic) {
  const auto& p = s.particles;
  const auto j = s.list.index[k];
  const PressureSample at_j{P[j], p.density[j]};
  if (p.type[j] == ParticleType::fluid) return at_j;
  return s.walls.seen({P[i], p.density[i]}, at_j, s.pairs.r(i, k), hydrostatic, s.surface[i]);
}

/// sum_j V_j (P_j - P_i) grad W_ij (sph_operators.hpp), the wall model's P_j at boundary
/// neighbors.
template <int Dim>
Vec<Dim> difference_sum(const GradientState<Dim>& s, std::int64_t i, std::span<const double> P,
                        double hydrostatic) {
  return difference_gradient_sum(i, s.list, s.pairs, s.volume, P[i], [&](std::int64_t k) {
    return neighbor_sample(s, i, k, P, hydrostatic).pressure;
  });
}

/// L_i sum_j V_j (P_j - P_i) grad W_ij, L_i the kernel-gradient correction (Bonet & Lok 1999):
/// exact for linear fields, even at the cut-off support of the free surface.
template <int Dim> class CorrectedGradient final : public PressureGradient<Dim> {
public:
  Vec<Dim> at(const GradientState<Dim>& s, std::int64_t i, std::span<const double> P,
              double hydrostatic) const override {
    return s.correction[i] * difference_sum(s, i, P, hydrostatic);
  }
  bool needs_correction() const override { return true; }
};

/// rho_i sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) grad W_ij (the paper's eq. 12): conserves
/// momentum, and a positive pressure repels particles from each other.
template <int Dim> class SymmetricGradient final : public PressureGradient<Dim> {
public:
  Vec<Dim> at(const GradientState<Dim>& s, std::int64_t i, std::span<const double> P,
              double hydrostatic) const override {
    const auto& p = s.particles;
    return symmetric_gradient_sum(
        i, s.list, s.pairs, p.mass, P[i], p.density[i],
        [&](std::int64_t k) { return neighbor_sample(s, i, k, P, hydrostatic); });
  }
};

/// sum_j V_j (P_j - P_i) grad W_ij, uncorrected.
template <int Dim> class DifferenceGradient final : public PressureGradient<Dim> {
public:
  Vec<Dim> at(const GradientState<Dim>& s, std::int64_t i, std::span<const double> P,
              double hydrostatic) const override {
    return difference_sum(s, i, P, hydrostatic);
  }
};

} // namespace seep
