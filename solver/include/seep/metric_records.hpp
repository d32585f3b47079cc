// Metric records (docs/metric-records.md): one JSON object per line, appended to
// <results>/metrics.jsonl, read by the report generator with pandas.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace seep {

struct MetricRecord {
  std::string suite; // verification | validation | benchmark
  std::string case_name;
  std::string variant;
  int dim = 2;
  double dx = 0.0;
  long n_particles = 0;
  long steps = 0;
  double dt = 0.0;
  double t_end = 0.0;
  std::string metric;
  std::optional<double> value; // absent (null) only when the run did not produce it
  std::optional<double> tolerance;
  std::optional<bool> passed;
  std::string comparison = "<="; // how value is judged against tolerance: <= or >=
  double wall_s = 0.0;
  int threads = 1;
  std::string status = "ok"; // ok | diverged | failed
  std::string message;
};

/// Sets passed from value, tolerance and comparison; a non-ok status or a missing value fails.
void judge(MetricRecord& r);

/// Appends records to <dir>/metrics.jsonl (creating dir), adding git commit and ISO time.
/// Throws std::runtime_error if the file cannot be written. A non-finite value is written as
/// null with status failed: records never hold NaN.
void append_metric_records(const std::filesystem::path& dir,
                           const std::vector<MetricRecord>& records);

/// Threads OpenMP will use.
int omp_threads();

} // namespace seep
