// Observed order of convergence: least-squares slope of log(error) against log(dx), and the
// orders between successive resolutions.
#pragma once

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace seep::verification {

/// Least-squares slope and intercept of y against x (>= 2 points with distinct x).
inline std::pair<double, double> line_fit(const std::vector<double>& x,
                                          const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {slope, (sy - slope * sx) / n};
}

/// Slope of the least-squares line through (log dx_k, log e_k); needs >= 2 points, e_k > 0.
inline double fitted_order(const std::vector<double>& dx, const std::vector<double>& err) {
  if (dx.size() != err.size() || dx.size() < 2)
    throw std::invalid_argument("fitted_order needs >= 2 (dx, error) pairs");
  std::vector<double> x, y;
  for (std::size_t k = 0; k < dx.size(); ++k) {
    if (!(dx[k] > 0) || !(err[k] > 0)) return std::nan("");
    x.push_back(std::log(dx[k]));
    y.push_back(std::log(err[k]));
  }
  return line_fit(x, y).first;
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
