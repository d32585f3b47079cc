// What the alpha density term does for water with a free-surface particle in its kernel support,
// whose summation density reads low from the cut-off support, not from any expansion. One class
// per rule, chosen by solver.alpha_near_surface (docs/method.md, sections 3 and 4).
#pragma once

#include <algorithm>
#include <optional>

namespace seep {

class NearSurfaceDensity {
public:
  virtual ~NearSurfaceDensity() = default;
  /// The density deficit rho_target - <rho> the term acts on for such water; none: no term.
  virtual std::optional<double> deficit(double deficit) const = 0;
  /// Whether the rule needs to know which water has a surface particle in its support.
  virtual bool reads_surface() const { return true; }
};

/// No density term there: only the divergence condition holds that water (the former default;
/// the alpha term had pulled the band up every step and stirred still water).
class NoDensityTermNearSurface final : public NearSurfaceDensity {
public:
  std::optional<double> deficit(double) const override { return std::nullopt; }
};

/// Only compression: a cut-off support reads low, so an excess density there is real (robust).
class CompressionNearSurface final : public NearSurfaceDensity {
public:
  std::optional<double> deficit(double d) const override { return std::min(d, 0.0); }
};

/// The term as everywhere else (the paper's literal form).
class FullDensityTermNearSurface final : public NearSurfaceDensity {
public:
  std::optional<double> deficit(double d) const override { return d; }
  bool reads_surface() const override { return false; }
};

} // namespace seep
