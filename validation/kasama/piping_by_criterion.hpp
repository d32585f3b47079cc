// The piping zone of one run under a piping criterion (piping_criteria.hpp), beside the
// reference solver's under the same criterion: the run's marker series is read again under each
// criterion (the markers are passive, so one run serves all), and the reference's gradient at
// the markers is read as one more sample. Per marker: the onset (first judged sample movable)
// and the state at the last sample; the movable area of both and their overlap.
#pragma once

#include "seep/piping_criteria.hpp"
#include "seep/run_file.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace seep::validation {

struct PipingZone {
  std::vector<double> onset;           // [j] s, NaN: never movable
  std::vector<double> peak_ratio;      // [j] the largest driving gradient over i_c, judged samples
  std::vector<char> movable_end;       // [j] at the last sample
  std::vector<char> reference;         // [j] the reference's state
  std::vector<double> reference_ratio; // [j] the reference's driving gradient over i_c
  double area = 0, reference_area = 0, both_area = 0, total_area = 0; // lattice markers
  double earliest = std::numeric_limits<double>::quiet_NaN();         // over the lattice markers
  std::size_t earliest_marker = 0;
};

/// The reference solution at the markers, as one sample of marker fields: the head and grad h
/// at each marker ([j], [j * dim + d]) and the head at the top of its prism (the exit: on the
/// reference's boundary, where the head is prescribed); NaN outside its domain.
struct ReferenceAtMarkers {
  std::vector<double> head, gradient, exit_head;
};

/// `f`: the series' deciding interpolation.
inline PipingZone piping_zone(PipingCriterion criterion, const MarkerSeries& m,
                              const MarkerFields& f, const ReferenceAtMarkers& reference) {
  const std::size_t nm = m.size();
  const auto rule = make_piping_criterion(criterion, m);
  PipingZone z;
  z.onset.assign(nm, std::numeric_limits<double>::quiet_NaN());
  z.peak_ratio.assign(nm, 0.0);
  z.movable_end.assign(nm, 0);
  for (std::size_t k = 0; k < m.times.size(); ++k) {
    if (m.times[k] < m.judged_from) continue;
    const std::vector<double> driving = rule->driving_gradient(f, k);
    for (std::size_t j = 0; j < nm; ++j) {
      const double ratio = driving[j] / m.critical_gradient[j];
      if (ratio > z.peak_ratio[j]) z.peak_ratio[j] = ratio;
      const bool movable = ratio > 1.0;
      if (movable && std::isnan(z.onset[j])) z.onset[j] = m.times[k];
      if (k + 1 == m.times.size()) z.movable_end[j] = movable;
    }
  }
  // The reference as a series of one sample.
  MarkerFields ref;
  ref.head = reference.head;
  ref.gradient = reference.gradient;
  ref.exit_head = reference.exit_head;
  const std::vector<std::int8_t> ref_movable = movable_under(*rule, m, ref, 0);
  z.reference.assign(ref_movable.begin(), ref_movable.end());
  const std::vector<double> ref_driving = rule->driving_gradient(ref, 0);
  z.reference_ratio.resize(nm);
  for (std::size_t j = 0; j < nm; ++j)
    z.reference_ratio[j] = ref_driving[j] / m.critical_gradient[j];
  for (std::size_t j = 0; j < nm; ++j) {
    if (m.is_gauge[j]) continue;
    if (!std::isnan(z.onset[j]) && !(z.onset[j] >= z.earliest))
      z.earliest = z.onset[j], z.earliest_marker = j;
    z.total_area += m.area[j];
    z.area += z.movable_end[j] ? m.area[j] : 0.0;
    z.reference_area += z.reference[j] ? m.area[j] : 0.0;
    z.both_area += z.movable_end[j] && z.reference[j] ? m.area[j] : 0.0;
  }
  return z;
}

} // namespace seep::validation
