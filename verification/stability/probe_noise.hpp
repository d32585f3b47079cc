// Pressure noise of a probe signal: the RMS of its high-frequency part, the signal less its
// centred moving mean over a window W (fluctuations faster than W; each study states its W
// against the flow's own time scale, so the physical signal stays in the mean).
#pragma once

#include "seep/run_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace seep::verification {

/// RMS of p_k - mean{p_j : |t_j - t_k| <= W/2} over the samples from index `first` on (the
/// sample at t = 0 precedes the first pressure solve) whose t_k lies in [from, to] (the means
/// still over all samples). 0 for fewer than two samples.
inline double high_frequency_rms(const std::vector<double>& t, const std::vector<double>& p,
                                 double window, std::size_t first = 1,
                                 double from = -std::numeric_limits<double>::infinity(),
                                 double to = std::numeric_limits<double>::infinity()) {
  const std::size_t n = std::min(t.size(), p.size());
  if (n < first + 2) return 0.0;
  std::vector<double> prefix(n + 1, 0.0); // prefix sums of p from `first`
  for (std::size_t k = first; k < n; ++k)
    prefix[k + 1] = prefix[k] + p[k];
  double sum2 = 0;
  std::size_t counted = 0;
  std::size_t lo = first, hi = first; // window [lo, hi)
  for (std::size_t k = first; k < n; ++k) {
    while (t[lo] < t[k] - 0.5 * window)
      ++lo;
    while (hi < n && t[hi] <= t[k] + 0.5 * window)
      ++hi;
    if (t[k] < from || t[k] > to) continue;
    const double mean = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
    sum2 += (p[k] - mean) * (p[k] - mean);
    ++counted;
  }
  return counted ? std::sqrt(sum2 / static_cast<double>(counted)) : 0.0;
}

/// The same for the pressure of one probe of a run's series.
inline double high_frequency_rms(const ProbeSeries& s, std::size_t probe, double window) {
  return high_frequency_rms(s.times, s.pressure.at(probe), window);
}

} // namespace seep::verification
