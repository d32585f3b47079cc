// Observed order of convergence: least-squares slope of log(error) against log(dx), and the
// orders between successive resolutions.
#pragma once

#include <cmath>
#include <stdexcept>
#include <vector>

namespace seep::verification {

/// Slope of the least-squares line through (log dx_k, log e_k); needs >= 2 points, e_k > 0.
inline double fitted_order(const std::vector<double>& dx, const std::vector<double>& err) {
  if (dx.size() != err.size() || dx.size() < 2)
    throw std::invalid_argument("fitted_order needs >= 2 (dx, error) pairs");
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(dx.size());
  for (std::size_t k = 0; k < dx.size(); ++k) {
    if (!(dx[k] > 0) || !(err[k] > 0)) return std::nan("");
    const double x = std::log(dx[k]), y = std::log(err[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// log(e_k / e_{k+1}) / log(dx_k / dx_{k+1}) for successive pairs.
inline std::vector<double> pairwise_orders(const std::vector<double>& dx,
                                           const std::vector<double>& err) {
  std::vector<double> p;
  for (std::size_t k = 0; k + 1 < dx.size(); ++k)
    p.push_back(std::log(err[k] / err[k + 1]) / std::log(dx[k] / dx[k + 1]));
  return p;
}

} // namespace seep::verification
