// What the water does with a negative (gauge) pressure after the solve. One class per rule,
// chosen by solver.negative_pressure (docs/method.md, section 4).
#pragma once

#include "seep/particles.hpp"

#include <vector>

namespace seep {

template <int Dim> class TensionRule {
public:
  virtual ~TensionRule() = default;
  /// Adjusts the water's pressure P^(n+1) and the increment dP the corrector uses. has_surface:
  /// whether the step has a free surface (without one the pressure's level is arbitrary).
  virtual void apply(ParticleStore<Dim>& p, std::vector<double>& increment,
                     bool has_surface) const = 0;
};

/// Negative pressures kept (the paper's).
template <int Dim> class AllowTension final : public TensionRule<Dim> {
public:
  void apply(ParticleStore<Dim>&, std::vector<double>&, bool) const override {}
};

/// No tension: water does not hold a negative gauge pressure; the clumps that one pulls together
/// at a front are what diverges. P < 0 is set to 0, and the increment with it. Without a free
/// surface (a closed or periodic box) the level is pinned arbitrarily: nothing to clamp.
template <int Dim> class ClampTension final : public TensionRule<Dim> {
public:
  void apply(ParticleStore<Dim>& p, std::vector<double>& increment,
             bool has_surface) const override {
    if (!has_surface) return;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == ParticleType::fluid && p.pressure[i] < 0.0) {
        increment[i] -= p.pressure[i];
        p.pressure[i] = 0.0;
      }
  }
};

} // namespace seep
