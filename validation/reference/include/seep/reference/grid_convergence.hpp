// The three-grid discretisation-error estimate of Celik et al. (2008, J. Fluids Eng. 130,
// 078001): observed order p by fixed-point iteration, Richardson extrapolation, and Roache's
// grid convergence index with safety factor Fs = 1.25.
#pragma once

#include <optional>
#include <string>

namespace seep::reference {

struct GciEstimate {
  double finest = 0.0, medium = 0.0, coarse = 0.0; // phi_1, phi_2, phi_3
  double r21 = 0.0, r32 = 0.0;                     // h2/h1, h3/h2
  /// ok | oscillatory (the differences change sign; p from |e32/e21| all the same) |
  /// diverging (|e21| >= |e32|: no order, no estimate) | grid_independent (both differences
  /// at the noise floor: the estimate is the floor) | undetermined (one difference at it).
  std::string status;
  std::optional<double> order;                  // p
  std::optional<double> extrapolated;           // phi_ext^21
  std::optional<double> gci_fine_abs;           // Fs |phi_1 - phi_2| / (r21^p - 1)
  std::optional<double> gci_fine_rel;           // the same / |phi_1| (absent for phi_1 = 0)
  std::optional<double> gci_coarse_rel;         // GCI_32 of the two coarser grids, / |phi_2|
  std::optional<double> approximate_error_rel;  // e_a^21 = |phi_1 - phi_2| / |phi_1|
  std::optional<double> extrapolated_error_rel; // e_ext^21 = |phi_ext - phi_1| / |phi_ext|
  /// Roache's check GCI_32 / (r21^p GCI_21) on relative GCIs, ~1 in the asymptotic range. With
  /// the observed p it equals |phi_1/phi_2| for a constant ratio: near 1 by construction, so
  std::optional<double> asymptotic_ratio;
  /// the same ratio with the formal order instead of p: r^(p - p_formal) for a constant
  /// ratio; ~1 only when the grids are in the range where the formal order shows.
  std::optional<double> asymptotic_ratio_formal;
};

/// phi_k on grids of spacing h_k, h1 < h2 < h3 (1 finest). Differences at or below noise
/// (absolute) count as zero. formal_order: the scheme's order for the formal-order check.
GciEstimate three_grid_gci(double h1, double h2, double h3, double phi1, double phi2, double phi3,
                           double noise = 0.0, double formal_order = 2.0,
                           double safety_factor = 1.25);

} // namespace seep::reference
