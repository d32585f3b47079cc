// What every verification case does with its figures: judge them against their tolerances,
// append them as metric records, print them as a table, and turn the verdict into an exit code.
#pragma once

#include "convergence.hpp"
#include "seep/metric_records.hpp"
#include "seep/simulation.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace seep::verification {

/// The record of an observed order: the least-squares slope of log(error) against log(step)
/// over all runs, judged >= min_order, with the pairwise orders in the message. `runs` is the
/// number of runs asked for: if fewer produced an error, the record says failed.
inline MetricRecord observed_order_record(MetricRecord base, const std::string& metric,
                                          const std::vector<double>& steps,
                                          const std::vector<double>& errors, std::size_t runs,
                                          std::optional<double> min_order) {
  base.metric = metric;
  base.comparison = ">=";
  base.tolerance = min_order; // none: recorded, not judged
  if (errors.size() == runs && steps.size() == runs) {
    base.value = fitted_order(steps, errors);
    std::ostringstream pairs;
    for (double p : pairwise_orders(steps, errors))
      pairs << p << " ";
    base.message = "pairwise " + pairs.str();
  } else {
    base.status = "failed";
    base.message = "a run did not produce an error";
  }
  return base;
}

/// The run fields of a record (particles, steps, mean dt, time, wall time, threads, status and
/// message) from a run's summary.
inline void fill_run_fields(MetricRecord& r, const RunSummary& run) {
  r.n_particles = static_cast<long>(run.particles);
  r.steps = run.steps;
  r.dt = run.steps ? run.time / run.steps : 0.0;
  r.t_end = run.time;
  r.wall_s = run.wall_seconds;
  r.threads = omp_threads();
  r.status = to_string(run.status);
  r.message = run.message;
}

class CaseRecords {
public:
  explicit CaseRecords(std::filesystem::path results_dir) : dir_(std::move(results_dir)) {}

  /// Adds a record after judging it (passed from value, tolerance, comparison and status).
  void add(MetricRecord r) {
    judge(r);
    records_.push_back(std::move(r));
  }

  /// Adds a metric of the run that `run` describes (run fields and status filled): its value
  /// counts only when the run ended ok, so a diverged run records its status, not a number.
  void add_metric(const MetricRecord& run, const std::string& metric, double value,
                  std::optional<double> tolerance) {
    MetricRecord m = run;
    m.metric = metric;
    if (run.status == "ok") m.value = value;
    m.tolerance = tolerance;
    add(std::move(m));
  }

  /// The record added last (to extend its message).
  MetricRecord& last() { return records_.back(); }

  /// Appends all records, prints them, and returns 0 if none failed, 1 otherwise.
  int finish() const {
    append_metric_records(dir_, records_);
    int failed = 0;
    std::printf("%-14s %-28s %-26s %10s %-2s %10s  %s\n", "case", "variant", "metric", "value", "",
                "tolerance", "verdict");
    for (const auto& r : records_) {
      const bool bad = r.passed.has_value() && !*r.passed;
      failed += bad || r.status != "ok";
      char value[32] = "null"; // a result with no number (e.g. no piping onset), not a zero
      if (r.value) std::snprintf(value, sizeof value, "%.4g", *r.value);
      std::printf("%-14s %-28s %-26s %10s %-2s %10s  %s%s%s\n", r.case_name.c_str(),
                  r.variant.c_str(), r.metric.c_str(), value,
                  r.tolerance ? r.comparison.c_str() : "",
                  r.tolerance ? std::to_string(*r.tolerance).c_str() : "-",
                  r.status != "ok" ? r.status.c_str()
                  : r.passed       ? (*r.passed ? "pass" : "FAIL")
                                   : "recorded",
                  r.message.empty() ? "" : ": ", r.message.c_str());
    }
    std::printf("%zu records, %d failed -> %s\n", records_.size(), failed,
                (dir_ / "metrics.jsonl").c_str());
    return failed == 0 ? 0 : 1;
  }

private:
  std::filesystem::path dir_;
  std::vector<MetricRecord> records_;
};

} // namespace seep::verification
