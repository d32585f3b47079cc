#include "seep/reference/grid_convergence.hpp"

#include "seep/reference/forchheimer_law.hpp"

#include <cmath>

namespace seep::reference {

GciEstimate three_grid_gci(double h1, double h2, double h3, double phi1, double phi2, double phi3,
                           double noise, double formal_order, double fs) {
  if (!(h1 > 0.0 && h2 > h1 && h3 > h2))
    throw InputError("three_grid_gci needs spacings 0 < h1 < h2 < h3");
  GciEstimate g;
  g.finest = phi1;
  g.medium = phi2;
  g.coarse = phi3;
  g.r21 = h2 / h1;
  g.r32 = h3 / h2;
  const double e21 = phi2 - phi1, e32 = phi3 - phi2;
  const bool flat21 = std::abs(e21) <= noise, flat32 = std::abs(e32) <= noise;
  if (flat21 && flat32) {
    g.status = "grid_independent";
    g.extrapolated = phi1;
    g.gci_fine_abs = fs * noise;
    if (phi1 != 0.0) g.gci_fine_rel = fs * noise / std::abs(phi1);
    return g;
  }
  if (flat21 || flat32) {
    g.status = "undetermined";
    return g;
  }
  const double s = e32 / e21 > 0 ? 1.0 : -1.0;
  const double log_ratio = std::log(std::abs(e32 / e21));
  // Celik's fixed point p = (ln|e32/e21| + q(p)) / ln r21, q = ln((r21^p - s)/(r32^p - s));
  // q vanishes for a constant ratio. The sign is kept: p <= 0 means the differences grow.
  double p = log_ratio / std::log(g.r21);
  for (int it = 0; it < 200; ++it) {
    const double q = std::log((std::pow(g.r21, p) - s) / (std::pow(g.r32, p) - s));
    const double next = (log_ratio + q) / std::log(g.r21);
    if (!std::isfinite(next)) break;
    const bool done = std::abs(next - p) <= 1e-12 * std::max(1.0, std::abs(p));
    p = next;
    if (done) break;
  }
  if (!(p > 0.0) || !std::isfinite(p)) {
    g.status = "diverging";
    return g;
  }
  g.status = s > 0 ? "ok" : "oscillatory";
  g.order = p;
  const double r21p = std::pow(g.r21, p), r32p = std::pow(g.r32, p);
  g.extrapolated = (r21p * phi1 - phi2) / (r21p - 1.0);
  g.gci_fine_abs = fs * std::abs(e21) / (r21p - 1.0);
  const double gci_coarse_abs = fs * std::abs(e32) / (r32p - 1.0);
  if (phi1 != 0.0) {
    g.approximate_error_rel = std::abs(e21 / phi1);
    g.gci_fine_rel = *g.gci_fine_abs / std::abs(phi1);
  }
  if (*g.extrapolated != 0.0)
    g.extrapolated_error_rel = std::abs((*g.extrapolated - phi1) / *g.extrapolated);
  if (phi2 != 0.0) g.gci_coarse_rel = gci_coarse_abs / std::abs(phi2);
  if (g.gci_fine_rel && g.gci_coarse_rel && *g.gci_fine_rel > 0.0)
    g.asymptotic_ratio = *g.gci_coarse_rel / (r21p * *g.gci_fine_rel);
  const double r21f = std::pow(g.r21, formal_order), r32f = std::pow(g.r32, formal_order);
  g.asymptotic_ratio_formal =
      (std::abs(e32) / (r32f - 1.0)) / (r21f * std::abs(e21) / (r21f - 1.0));
  return g;
}

} // namespace seep::reference
