// The rule that classifies one run of a stability sweep, and the record that states it
// (docs/metric-records.md, `stability_class`; reports/stability.py draws the maps):
//   unstable  (divergence check): the solver stopped the run, its own check_state (a non-finite
//             position, velocity or pressure, or a speed beyond 10 x the flow's velocity scale)
//             or a failed pressure solve; or a figure of a finished run is not finite;
//   degraded  (tolerance): the run finished, but a judged figure is beyond its tolerance;
//   stable    (tolerance): every judged figure within its tolerance.
// The tolerances are the studies' own, each from the method's known error (see the study).
#pragma once

#include "../common/case_records.hpp"
#include "../common/number_text.hpp"
#include "seep/metric_records.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace seep::verification {

/// One measured figure of a run: judged (value <= tolerance) when it has a tolerance.
struct Figure {
  std::string metric;
  double value = 0;
  std::optional<double> tolerance;

  /// Judged and within its tolerance (the rule's test of one figure).
  bool within() const { return tolerance && value <= *tolerance; }
};

/// A study's own swept parameters (not scene keys), e.g. a_dt of the drag study.
using StudyParameters = std::map<std::string, double>;

/// What a study measured in one run: the run's record fields (status and message included)
/// and its figures.
struct StudyRun {
  MetricRecord run;
  std::vector<Figure> figures;
};

/// The StudyRun of a finished (or stopped) run of `scene`, its run fields filled, no figures.
inline StudyRun study_run(const Scene& scene, const RunSummary& summary) {
  StudyRun out;
  out.run.dim = scene.dim;
  out.run.dx = scene.dx;
  fill_run_fields(out.run, summary);
  return out;
}

enum class StabilityClass { stable = 0, degraded = 1, unstable = 2 };

inline const char* to_string(StabilityClass c) {
  switch (c) {
  case StabilityClass::stable:
    return "stable";
  case StabilityClass::degraded:
    return "degraded";
  case StabilityClass::unstable:
    return "unstable";
  }
  return "unstable";
}

struct Classification {
  StabilityClass value;
  std::string rule; // the rule's name and what it tested, e.g. "degraded (tolerance): ..."
};

/// The class of a run that ended ok or diverged (a failed run has none: the case reports it).
/// The rule text names the tolerances, not the run's values, so that a sweep has a few
/// distinct rules to show under its map; the values are in the figures' own records.
inline Classification classify(const StudyRun& r) {
  if (r.run.status == "diverged")
    return {StabilityClass::unstable,
            "unstable (divergence check): stopped by the solver (non-finite state, speed > 10 x "
            "the velocity scale, water beyond a wall, or a failed pressure solve)"};
  std::string beyond, within;
  for (const Figure& f : r.figures) {
    if (!std::isfinite(f.value))
      return {StabilityClass::unstable,
              "unstable (non-finite figure): " + f.metric + " of a finished run is not finite"};
    if (!f.tolerance) continue;
    const bool ok = f.within();
    std::string& list = ok ? within : beyond;
    list += (list.empty() ? "" : ", ") + f.metric + (ok ? " <= " : " > ") +
            number_text(*f.tolerance, 3);
  }
  if (!beyond.empty()) return {StabilityClass::degraded, "degraded (tolerance): " + beyond};
  return {StabilityClass::stable, "stable (tolerance): " + within};
}

} // namespace seep::verification
