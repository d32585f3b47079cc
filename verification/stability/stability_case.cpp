// Stability sweep: runs one study (--study) over the product of the swept values (--sweep,
// the first key the map's x axis, the second its y axis) and classifies every run by the rule
// of stability_rule.hpp, writing its figures and a `stability_class` record per run.
// --expect VARIANT:CLASS states what a run must come out as (e.g. the paper's defaults stable,
// a known-bad setting unstable), --expect VARIANT:within=METRIC that one judged figure of it
// holds its tolerance (a degraded class names only that some figure does not); the exit
// status is 0 only when every expectation holds.
// A run that diverges is a result here, not a failure: the sweep is there to find where.
#include "../common/case_records.hpp"
#include "../common/number_text.hpp"
#include "free_surface_studies.hpp"
#include "porous_studies.hpp"
#include "seep/scene.hpp"
#include "spectrum_study.hpp"
#include "stability_rule.hpp"
#include "vortex_study.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace seep::verification;

using Study = std::function<StudyRun(const std::string&, const std::vector<std::string>&,
                                     const StudyParameters&)>;

const std::map<std::string, Study> studies{
    {"still_tank", still_tank},
    {"dam_break", dam_break},
    {"drag_stiffness", drag_stiffness},
    {"porosity_jump", porosity_jump},
    {"taylor_green_disorder", taylor_green_disorder},
    {"surface_spectrum", surface_spectrum},
};

/// One swept key: a scene key path (with a dot, applied as --set) or a study parameter.
struct Sweep {
  std::string key, name; // name: the variant's key, the path's last part
  std::vector<std::string> values;
};

Sweep parse_sweep(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq + 1 >= text.size())
    throw seep::SceneError("--sweep " + text + ": expected key=v1,v2,...");
  Sweep s;
  s.key = text.substr(0, eq);
  s.name = s.key.substr(s.key.rfind('.') + 1);
  std::string rest = text.substr(eq + 1);
  for (std::size_t at = 0; at <= rest.size();) {
    const auto comma = std::min(rest.find(',', at), rest.size());
    s.values.push_back(rest.substr(at, comma - at));
    at = comma + 1;
  }
  return s;
}

using Pairs = std::vector<std::pair<std::string, std::string>>;

Pairs parse_pairs(const std::string& text) {
  Pairs out;
  for (std::size_t at = 0; at < text.size();) {
    const auto comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw seep::SceneError("'" + item + "' is no key=value");
    out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    at = comma + 1;
  }
  return out;
}

/// --expect "alpha=0.01,cfl=0.2:stable" (a class) or "alpha=0.01:within=density_drift_rel"
/// (a figure within its tolerance): every run whose variant holds these pairs.
struct Expectation {
  Pairs pairs;
  std::string class_name, within; // one of the two
  int matched = 0, held = 0;
  bool figure_seen = false; // within: some matching run has a figure of that name

  std::string what() const { return within.empty() ? class_name : within + " within tolerance"; }
  bool holds(const StudyRun& r, StabilityClass c) {
    if (within.empty()) return class_name == to_string(c);
    for (const Figure& f : r.figures)
      if (f.metric == within) {
        figure_seen = figure_seen || f.tolerance.has_value();
        return f.within();
      }
    return false;
  }
};

Expectation parse_expectation(const std::string& text) {
  const auto colon = text.rfind(':');
  const std::string what = colon == std::string::npos ? "" : text.substr(colon + 1);
  Expectation e;
  e.pairs = parse_pairs(text.substr(0, colon));
  if (what.starts_with("within=") && what.size() > 7)
    e.within = what.substr(7);
  else if (what == "stable" || what == "degraded" || what == "unstable")
    e.class_name = what;
  else
    throw seep::SceneError("--expect " + text +
                           ": expected VARIANT:stable|degraded|unstable or VARIANT:within=METRIC");
  return e;
}

bool holds_pairs(const Pairs& variant, const Pairs& wanted) {
  for (const auto& w : wanted)
    if (std::find(variant.begin(), variant.end(), w) == variant.end()) return false;
  return true;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Stability sweep: classify runs over swept solver settings"};
  std::string scene_path, results = "results", label, study_name;
  std::vector<std::string> overrides, sweep_texts, expect_texts;
  app.add_option("scene", scene_path, "Scene file")->required();
  app.add_option("--study", study_name, "What to measure")
      ->required()
      ->check(CLI::IsMember(studies));
  app.add_option("--sweep", sweep_texts, "key=v1,v2,... (scene key path, or a study parameter)")
      ->required();
  app.add_option("--expect", expect_texts,
                 "VARIANT:CLASS a run must come out as, or VARIANT:within=METRIC");
  app.add_option("--results", results, "Folder for metrics.jsonl");
  app.add_option("--case", label, "Case name in the records")->required();
  app.add_option("--set", overrides, "Scene overrides key.path=value (all runs)");
  CLI11_PARSE(app, argc, argv);

  CaseRecords records(results);
  std::vector<Expectation> expectations;
  int failed_runs = 0;
  try {
    std::vector<Sweep> sweeps;
    for (const auto& t : sweep_texts)
      sweeps.push_back(parse_sweep(t));
    for (const auto& t : expect_texts)
      expectations.push_back(parse_expectation(t));
    const Study& study = studies.at(study_name);
    std::vector<std::size_t> at(sweeps.size(), 0); // odometer over the product, last key fastest
    for (bool more = true; more;) {
      auto set = overrides;
      StudyParameters params;
      Pairs variant;
      for (std::size_t k = 0; k < sweeps.size(); ++k) {
        const auto& s = sweeps[k];
        const std::string& v = s.values[at[k]];
        variant.emplace_back(s.name, v);
        if (s.key.find('.') != std::string::npos)
          set.push_back(s.key + "=" + v);
        else
          params[s.key] = std::stod(v);
      }
      std::string variant_text;
      for (const auto& [k, v] : variant)
        variant_text += (variant_text.empty() ? "" : ",") + k + "=" + v;

      StudyRun r = study(scene_path, set, params);
      r.run.suite = "verification";
      r.run.case_name = label;
      r.run.variant = variant_text;
      for (const Figure& f : r.figures)
        records.add_metric(r.run, f.metric, f.value, f.tolerance);
      seep::MetricRecord cls = r.run;
      cls.metric = "stability_class";
      if (r.run.status == "failed") {
        ++failed_runs;
        records.add(cls); // no class: the report shows "no result"
      } else {
        // Status ok even for a run that diverged: the blow-up is the sweep's finding
        // (reports/README.md); the run's own status and message are in its figures' records.
        const Classification c = classify(r);
        cls.status = "ok";
        cls.value = static_cast<double>(c.value);
        cls.message = c.rule;
        records.add(cls);
        for (auto& e : expectations)
          if (holds_pairs(variant, e.pairs)) {
            ++e.matched;
            e.held += e.holds(r, c.value);
          }
        std::printf("%s: %s%s%s\n", variant_text.c_str(), c.rule.c_str(),
                    r.run.message.empty() ? "" : " - ", r.run.message.c_str());
      }
      std::fflush(stdout);
      more = false;
      for (std::size_t k = sweeps.size(); k-- > 0;) {
        if (++at[k] < sweeps[k].values.size()) {
          more = true;
          break;
        }
        at[k] = 0;
      }
    }
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "stability_case: %s\n", e.what());
    return 2;
  }
  // The sweep's verdict: one judged record per expectation (held in every matching run).
  bool ok = failed_runs == 0;
  for (const auto& e : expectations) {
    seep::MetricRecord r;
    r.suite = "verification";
    r.case_name = label;
    for (const auto& [k, v] : e.pairs)
      r.variant += (r.variant.empty() ? "" : ",") + k + "=" + v;
    r.metric = "stability_expectation";
    const bool held = e.matched > 0 && e.held == e.matched;
    r.value = held ? 1.0 : 0.0;
    r.comparison = ">=";
    r.tolerance = 1.0;
    r.message = "expected " + e.what() + ": so in " + std::to_string(e.held) + " of " +
                std::to_string(e.matched) + " matching runs";
    if (!e.within.empty() && e.matched > 0 && !e.figure_seen)
      r.message += " (the study has no judged figure '" + e.within + "')";
    records.add(r);
    ok = ok && held;
  }
  records.finish(); // its verdict counts diverged runs as failures; here they are results
  if (failed_runs) std::printf("%d runs failed (no class)\n", failed_runs);
  return ok ? 0 : 1;
}
