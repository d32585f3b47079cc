// Piping criteria (markers.criterion): which gradient of a marker's sample is compared with
// Terzaghi's critical gradient i_c = (Gs - 1)(1 - eps). One class per criterion, chosen from the
// scene; each reads the markers' series only (geometry and one sample's fields), so a case can
// read a run's series under every criterion, not only the one that decided it.
// The vertical is the last coordinate, as in the head P/(rho g) + z (mound_markers.hpp).
#pragma once

#include "seep/run_file.hpp"
#include "seep/scene_choices.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace seep {

/// A piping criterion: per marker, the gradient that a marker's i_c is compared with.
class PipingCriterionRule {
public:
  virtual ~PipingCriterionRule() = default;
  /// The gradient of every marker at sample k of `fields` (NaN where the marker is dry).
  virtual std::vector<double> driving_gradient(const MarkerFields& fields, std::size_t k) const = 0;
};

/// Goda & Asai (section 4): |i|, the gradient's magnitude, in any direction.
class MagnitudeCriterion final : public PipingCriterionRule {
public:
  explicit MagnitudeCriterion(const MarkerSeries& s) : m_(s.size()), dim_(s.dim) {}
  std::vector<double> driving_gradient(const MarkerFields& f, std::size_t k) const override {
    std::vector<double> out(m_);
    for (std::size_t j = 0; j < m_; ++j) {
      double sq = 0.0;
      for (int d = 0; d < dim_; ++d)
        sq += f.gradient[(k * m_ + j) * dim_ + d] * f.gradient[(k * m_ + j) * dim_ + d];
      out[j] = std::isnan(f.head[k * m_ + j]) ? std::nan("") : std::sqrt(sq);
    }
    return out;
  }

private:
  std::size_t m_;
  int dim_;
};

/// Terzaghi: the upward component of the seepage gradient, -dh/dz. The seepage force per unit
/// volume is rho g (-grad h); only its vertical part works against the grains' buoyant weight
/// (Gs - 1)(1 - eps) rho g. Downward and horizontal flow never lifts the grains.
class UpwardCriterion final : public PipingCriterionRule {
public:
  explicit UpwardCriterion(const MarkerSeries& s) : m_(s.size()), dim_(s.dim) {}
  std::vector<double> driving_gradient(const MarkerFields& f, std::size_t k) const override {
    std::vector<double> out(m_);
    for (std::size_t j = 0; j < m_; ++j)
      out[j] = std::isnan(f.head[k * m_ + j]) ? std::nan("")
                                              : -f.gradient[(k * m_ + j) * dim_ + dim_ - 1];
    return out;
  }

private:
  std::size_t m_;
  int dim_;
};

/// Terzaghi (1943), heave of a prism at the exit: the soil above a marker is lifted when the
/// seepage force on the prism over it, rho g (h - h_exit) per unit area, exceeds the prism's
/// buoyant weight, (Gs - 1)(1 - eps) rho g d per unit area, d the prism's depth: i.e. when the
/// mean upward gradient (h - h_exit)/d exceeds i_c (factor of safety i_c d / (h - h_exit) < 1).
/// The prism is the vertical from the marker to its region's top (MarkerSeries::prism_depth);
/// h_exit is the head of the water the seepage leaves into, read beyond the top
/// (MarkerFields::exit_head, mound_markers.hpp). A marker with no exit (a solid above: the
/// caisson holds the soil under it down; prism_depth NaN) has no reading.
class HeavePrismCriterion final : public PipingCriterionRule {
public:
  explicit HeavePrismCriterion(const MarkerSeries& s) : m_(s.size()), depth_(s.prism_depth) {}
  std::vector<double> driving_gradient(const MarkerFields& f, std::size_t k) const override {
    std::vector<double> out(m_, std::numeric_limits<double>::quiet_NaN());
    if (depth_.size() != m_ || f.exit_head.size() < (k + 1) * m_) return out;
    for (std::size_t j = 0; j < m_; ++j)
      if (depth_[j] > 0) out[j] = (f.head[k * m_ + j] - f.exit_head[k * m_ + j]) / depth_[j];
    return out;
  }

private:
  std::size_t m_;
  std::vector<double> depth_;
};

/// The criterion a scene names, for the markers of `series` (their geometry, no samples needed).
inline std::shared_ptr<const PipingCriterionRule>
make_piping_criterion(PipingCriterion c, const MarkerSeries& series) {
  switch (c) {
  case PipingCriterion::magnitude:
    return std::make_shared<MagnitudeCriterion>(series);
  case PipingCriterion::upward:
    return std::make_shared<UpwardCriterion>(series);
  case PipingCriterion::heave_prism:
    return std::make_shared<HeavePrismCriterion>(series);
  }
  return nullptr; // a value outside the enum: a cast gone wrong
}

/// The state at sample k under `rule`: movable where the driving gradient exceeds i_c (a dry
/// marker, NaN, stays fixed).
inline std::vector<std::int8_t> movable_under(const PipingCriterionRule& rule,
                                              const MarkerSeries& series, const MarkerFields& f,
                                              std::size_t k) {
  const std::vector<double> driving = rule.driving_gradient(f, k);
  std::vector<std::int8_t> out(driving.size());
  for (std::size_t j = 0; j < driving.size(); ++j)
    out[j] = driving[j] > series.critical_gradient[j];
  return out;
}

} // namespace seep
