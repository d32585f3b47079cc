#include "seep/metric_records.hpp"

#include "seep/version.hpp"

#include <nlohmann/json.hpp>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <stdexcept>

namespace seep {

void judge(MetricRecord& r) {
  if (r.status != "ok" || !r.value || !std::isfinite(*r.value)) {
    r.passed = r.tolerance ? std::optional<bool>(false) : std::nullopt;
    return;
  }
  if (!r.tolerance) {
    r.passed.reset();
    return;
  }
  r.passed = r.comparison == ">=" ? *r.value >= *r.tolerance : *r.value <= *r.tolerance;
}

int omp_threads() {
  return omp_get_max_threads();
}

namespace {
std::string iso_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}
} // namespace

void append_metric_records(const std::filesystem::path& dir,
                           const std::vector<MetricRecord>& records) {
  std::filesystem::create_directories(dir);
  const auto path = dir / "metrics.jsonl";
  std::string lines;
  const std::string time = iso_now();
  for (auto r : records) {
    if (r.value && !std::isfinite(*r.value)) {
      r.value.reset();
      if (r.status == "ok") {
        r.status = "failed";
        r.message = "non-finite value";
      }
    }
    nlohmann::ordered_json j;
    j["suite"] = r.suite;
    j["case"] = r.case_name;
    j["variant"] = r.variant;
    j["dim"] = r.dim;
    j["dx"] = r.dx;
    j["n_particles"] = r.n_particles;
    j["steps"] = r.steps;
    j["dt"] = r.dt;
    j["t_end"] = r.t_end;
    j["metric"] = r.metric;
    j["value"] = r.value ? nlohmann::json(*r.value) : nlohmann::json(nullptr);
    j["tolerance"] = r.tolerance ? nlohmann::json(*r.tolerance) : nlohmann::json(nullptr);
    j["comparison"] = r.comparison;
    j["passed"] = r.passed ? nlohmann::json(*r.passed) : nlohmann::json(nullptr);
    j["wall_s"] = r.wall_s;
    j["threads"] = r.threads;
    j["status"] = r.status;
    j["message"] = r.message;
    j["git"] = git_commit;
    j["time"] = time;
    lines += j.dump() + "\n";
  }
  // One write per batch keeps a case's records together when cases run in parallel.
  std::ofstream out(path, std::ios::app | std::ios::binary);
  if (!out) throw std::runtime_error("cannot open metric records file " + path.string());
  out << lines;
  out.flush();
  if (!out) throw std::runtime_error("cannot write metric records file " + path.string());
}

} // namespace seep
