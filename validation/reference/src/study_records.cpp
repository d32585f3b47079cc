#include "seep/reference/study_records.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <stdexcept>

namespace seep::reference {

// The commit the library was built from (generated at every build: cmake/WriteGitCommit.cmake).
extern const char* const git_commit;

namespace {

struct RecordRun {
  std::string variant;
  double dx = 0.0;
  long nodes = 0;
  long steps = 0;
  double wall_s = 0.0;
};

nlohmann::ordered_json
record(const std::string& case_name, const RecordRun& run, const std::string& metric,
       std::optional<double> value, std::optional<double> tolerance = std::nullopt,
       const std::string& comparison = "<=", const std::string& message = "") {
  // Plain values, not optionals, from here: GCC 12 misreads optional<double> copies as
  // maybe-uninitialized (-Werror).
  const bool finite = value.has_value() && std::isfinite(*value);
  const double v = finite ? *value : 0.0;
  const std::string status = value && !finite ? "failed" : "ok"; // records never hold NaN
  const std::string why = value && !finite ? "non-finite value" : message;
  std::optional<bool> passed;
  if (tolerance)
    passed = status == "ok" && finite && (comparison == ">=" ? v >= *tolerance : v <= *tolerance);
  nlohmann::ordered_json j;
  j["suite"] = "validation";
  j["case"] = case_name;
  j["variant"] = run.variant;
  j["dim"] = 2;
  j["dx"] = run.dx;
  j["n_particles"] = run.nodes;
  j["steps"] = run.steps;
  j["dt"] = 0.0;
  j["t_end"] = 0.0;
  j["metric"] = metric;
  j["value"] = finite ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
  j["tolerance"] = tolerance ? nlohmann::ordered_json(*tolerance) : nlohmann::ordered_json(nullptr);
  j["comparison"] = comparison;
  j["passed"] = passed ? nlohmann::ordered_json(*passed) : nlohmann::ordered_json(nullptr);
  j["wall_s"] = run.wall_s;
  j["threads"] = 1;
  j["status"] = status;
  j["message"] = why;
  return j;
}

std::string iso_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string gci_message(const GciEstimate& g) {
  return g.status == "ok" ? std::string() : "GCI status " + g.status;
}

} // namespace

int RecordSet::failures() const {
  int n = 0;
  for (const auto& r : records)
    n += r["status"] != "ok" || (r["passed"].is_boolean() && !r["passed"].get<bool>());
  return n;
}

RecordSet study_records(const ConvergenceStudy& s, const Acceptance& acceptance,
                        const std::string& case_name, const std::string& variant) {
  RecordSet set{case_name, variant, {}};
  auto& out = set.records;
  for (const GridResult& g : s.grids) {
    const RecordRun run{variant + ",grid=h/" + std::to_string(g.subdivision), g.spacing, g.nodes,
                        g.iterations, g.wall_s};
    out.push_back(record(case_name, run, "nonlinear_iterations", g.iterations));
    out.push_back(record(case_name, run, "flux_balance_rel",
                         g.flux_magnitude > 0 ? std::abs(g.balance) / g.flux_magnitude : 0.0,
                         acceptance.flux_balance_rel_max));
    for (const auto& f : g.outflow)
      out.push_back(record(case_name, run, "outflow_" + f.name, f.outflow));
    out.push_back(record(case_name, run, "max_gradient", g.gradient.max, std::nullopt,
                         "<=", "at a singular point it grows with refinement"));
    out.push_back(record(case_name, run, "max_gradient_outside_singular", g.gradient.max_outside));
    if (g.gradient.critical_area_fraction) {
      out.push_back(
          record(case_name, run, "critical_area_fraction", *g.gradient.critical_area_fraction));
      out.push_back(record(case_name, run, "critical_max_distance_from_singular",
                           g.gradient.critical_max_distance));
    }
    out.push_back(record(case_name, run, "min_angle_deg", g.quality.min_angle_deg));
  }
  if (s.grids.size() < 3) return set;

  const GridResult& fine = s.grids.back();
  const RecordRun run{variant + ",gci", fine.spacing, fine.nodes, fine.iterations, s.wall_s};
  std::optional<double> head_gci_tolerance;
  if (acceptance.head_gci_max_over_head_scale)
    head_gci_tolerance = *acceptance.head_gci_max_over_head_scale * fine.head_scale;
  double gci_max = 0.0, gci_rel_scale_max = 0.0;
  std::vector<double> orders;
  bool all_estimated = true;
  double gauge_gradient_max = 0.0;
  for (const QueryPoint& q : s.query_points) {
    const QuantityConvergence* head = find_quantity(s, "head", q.name);
    const QuantityConvergence* gradient = find_quantity(s, "gradient", q.name);
    const GciEstimate& h = head->triplets.back();
    out.push_back(record(case_name, run, "head_" + q.name, h.finest));
    out.push_back(record(case_name, run, "head_" + q.name + "_gci_abs", h.gci_fine_abs,
                         head_gci_tolerance, "<=", gci_message(h)));
    out.push_back(record(case_name, run, "gradient_" + q.name, gradient->triplets.back().finest));
    gauge_gradient_max = std::max(gauge_gradient_max, gradient->triplets.back().finest);
    if (h.gci_fine_abs) {
      gci_max = std::max(gci_max, *h.gci_fine_abs);
      gci_rel_scale_max = std::max(gci_rel_scale_max, *h.gci_fine_abs / fine.head_scale);
    } else {
      all_estimated = false;
    }
    if (h.order) orders.push_back(*h.order);
  }
  if (!s.query_points.empty()) {
    out.push_back(record(case_name, run, "head_gci_abs_max",
                         all_estimated ? std::optional<double>(gci_max) : std::nullopt));
    out.push_back(record(case_name, run, "head_gci_abs_max_over_head_scale",
                         all_estimated ? std::optional<double>(gci_rel_scale_max) : std::nullopt,
                         acceptance.head_gci_max_over_head_scale,
                         "<=", all_estimated ? "" : "some point has no estimate"));
    if (!orders.empty()) {
      std::sort(orders.begin(), orders.end());
      out.push_back(record(case_name, run, "head_order_min", orders.front(),
                           acceptance.head_order_min, ">="));
      out.push_back(record(case_name, run, "head_order_median", orders[orders.size() / 2]));
    }
    out.push_back(record(case_name, run, "gauge_gradient_max", gauge_gradient_max));
    if (s.critical_gradient)
      out.push_back(record(case_name, run, "gauge_gradient_max_over_ic",
                           gauge_gradient_max / *s.critical_gradient));
  }
  for (const auto& q : s.quantities) {
    const GciEstimate& g = q.triplets.back();
    if (q.kind == "outflow") {
      out.push_back(record(case_name, run, "outflow_" + q.name, g.finest));
      out.push_back(record(case_name, run, "outflow_" + q.name + "_extrapolated", g.extrapolated));
      out.push_back(record(case_name, run, "outflow_" + q.name + "_gci_rel", g.gci_fine_rel,
                           acceptance.outflow_gci_rel_max, "<=", gci_message(g)));
    } else if (q.kind == "max_gradient_outside") {
      out.push_back(record(case_name, run, "max_gradient_outside_singular", g.finest));
      out.push_back(record(case_name, run, "max_gradient_outside_singular_gci_rel", g.gci_fine_rel,
                           std::nullopt, "<=", gci_message(g)));
      if (s.critical_gradient)
        out.push_back(record(case_name, run, "max_gradient_outside_singular_over_ic",
                             g.finest / *s.critical_gradient));
    } else if (q.kind == "critical_area_fraction") {
      out.push_back(record(case_name, run, "critical_area_fraction", g.finest));
      out.push_back(record(case_name, run, "critical_area_fraction_gci_abs", g.gci_fine_abs,
                           std::nullopt, "<=", gci_message(g)));
    }
  }
  return set;
}

RecordSet failure_records(const std::string& case_name, const std::string& variant,
                          const std::string& message) {
  RecordSet set{case_name, variant, {}};
  auto r = record(case_name, RecordRun{variant + ",gci", 0.0, 0, 0, 0.0}, "head_gci_abs_max",
                  std::nullopt, std::nullopt, "<=", message);
  r["status"] = "failed";
  r["passed"] = false;
  set.records.push_back(r);
  return set;
}

void append_records(const std::filesystem::path& dir, const RecordSet& set) {
  std::filesystem::create_directories(dir);
  const auto path = dir / "metrics.jsonl";
  const std::string time = iso_now();
  std::string lines;
  for (auto r : set.records) {
    r["git"] = git_commit;
    r["time"] = time;
    lines += r.dump() + "\n";
  }
  // One write per batch keeps a case's records together when cases run in parallel.
  std::ofstream out(path, std::ios::app | std::ios::binary);
  if (!out) throw std::runtime_error("cannot open metric records file " + path.string());
  out << lines;
  out.flush();
  if (!out) throw std::runtime_error("cannot write metric records file " + path.string());
}

std::string records_table(const RecordSet& set) {
  std::string text;
  char line[512];
  for (const auto& r : set.records) {
    std::string verdict = r["status"] != "ok"        ? r["status"].get<std::string>()
                          : r["passed"].is_boolean() ? (r["passed"].get<bool>() ? "pass" : "FAIL")
                                                     : "recorded";
    std::snprintf(line, sizeof line, "%-28s %-40s %14.6g %-2s %10s  %s%s%s\n",
                  r["variant"].get<std::string>().c_str(), r["metric"].get<std::string>().c_str(),
                  r["value"].is_number() ? r["value"].get<double>() : 0.0,
                  r["tolerance"].is_number() ? r["comparison"].get<std::string>().c_str() : "",
                  r["tolerance"].is_number() ? std::to_string(r["tolerance"].get<double>()).c_str()
                                             : "-",
                  verdict.c_str(), r["message"].get<std::string>().empty() ? "" : ": ",
                  r["message"].get<std::string>().c_str());
    text += line;
  }
  return text;
}

} // namespace seep::reference
