// seep_seepage_reference: steady Forchheimer seepage in a polygon on nested grids, with the
// three-grid GCI of every reported value. Exit codes: 0 ok, 1 internal or I/O error, 2 bad
// input, 3 the nonlinear iteration did not converge, 4 a metric record failed its tolerance.
#include "seep/reference/problem_file.hpp"
#include "seep/reference/study_records.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

namespace {

constexpr int exit_ok = 0, exit_error = 1, exit_bad_input = 2, exit_not_converged = 3,
              exit_failed_tolerance = 4;

std::pair<std::string, double> head_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw seep::reference::InputError("--head " + text + ": expected NAME=VALUE");
  try {
    std::size_t used = 0;
    const double value = std::stod(text.substr(eq + 1), &used);
    if (used != text.size() - eq - 1) throw std::invalid_argument("trailing text");
    return {text.substr(0, eq), value};
  } catch (const std::exception&) {
    throw seep::reference::InputError("--head " + text + ": the value is not a number");
  }
}

void print_summary(const seep::reference::ConvergenceStudy& s) {
  std::printf("%s: %s law, a = %.4g 1/s, b = %.4g 1/m, K_darcy = %.4g m/s", s.problem_name.c_str(),
              s.material.drag_law.c_str(), s.a, s.b, s.darcy_conductivity);
  if (s.critical_gradient) std::printf(", i_c = %.4f", *s.critical_gradient);
  std::printf("\n%10s %9s %9s %6s %8s %12s %12s\n", "spacing", "nodes", "triangles", "iters",
              "min_ang", "max|i|", "max|i|_out");
  for (const auto& g : s.grids)
    std::printf("%10.5g %9d %9d %6d %8.2f %12.5g %12.5g\n", g.spacing, g.nodes, g.triangles,
                g.iterations, g.quality.min_angle_deg, g.gradient.max, g.gradient.max_outside);
  if (s.grids.size() < 3) return;
  std::printf("%-28s %14s %14s %8s %12s %10s\n", "quantity", "finest", "extrapolated", "p",
              "GCI_abs", "status");
  for (const auto& q : s.quantities) {
    const auto& g = q.triplets.back();
    std::printf("%-28s %14.8g %14.8g %8.3f %12.4g %10s\n", (q.kind + " " + q.name).c_str(),
                g.finest, g.extrapolated.value_or(0.0), g.order.value_or(0.0),
                g.gci_fine_abs.value_or(0.0), g.status.c_str());
  }
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"seep_seepage_reference: steady Forchheimer seepage on nested grids with the GCI "
               "(Celik et al. 2008) of every reported value"};
  app.footer("Exit status: 0 ok, 1 internal or I/O error, 2 bad input, 3 not converged,\n"
             "4 a metric record failed its tolerance.");
  std::string problem_path, output_path, results_dir, case_name, variant;
  std::vector<std::string> heads;
  std::vector<double> spacings;
  bool quiet = false;
  app.add_option("problem", problem_path, "Problem file (TOML)")->required();
  app.add_option("-o,--output", output_path, "Write the results as JSON here");
  app.add_option("--head", heads,
                 "Set the head of the head segments NAME: NAME=VALUE (repeatable)");
  app.add_option("--spacings", spacings, "Replace grids.spacings (coarsest first)");
  app.add_option("--results", results_dir, "Append metric records to DIR/metrics.jsonl");
  app.add_option("--case", case_name, "Case name of the records (default: problem.name)");
  app.add_option("--variant", variant,
                 "Variant prefix of the records, e.g. dh=0.145 (default: the --head values)");
  app.add_flag("-q,--quiet", quiet, "Print nothing but errors");
  CLI11_PARSE(app, argc, argv);

  using namespace seep::reference;
  std::string name = case_name;
  try {
    ProblemOverrides overrides;
    for (const auto& h : heads)
      overrides.heads.push_back(head_override(h));
    overrides.spacings = spacings;
    const ProblemFile file = load_problem_file(problem_path, overrides);
    if (name.empty()) name = file.problem.name;
    if (variant.empty()) { // the overrides say what differs between runs
      for (const auto& [segment, value] : overrides.heads) {
        char text[64];
        std::snprintf(text, sizeof text, "%s%s=%g", variant.empty() ? "" : ",", segment.c_str(),
                      value);
        variant += text;
      }
      if (variant.empty()) variant = "default";
    }
    ConvergenceStudy study;
    try {
      study = run_convergence_study(file.problem, file.study);
    } catch (const ConvergenceError& e) {
      std::fprintf(stderr, "seep_seepage_reference: not converged: %s\n", e.what());
      if (!results_dir.empty())
        append_records(results_dir, failure_records(name, variant, e.what()));
      return exit_not_converged;
    }
    if (!output_path.empty()) {
      std::ofstream out(output_path, std::ios::binary);
      out << to_json(study).dump(1) << "\n";
      if (!out) throw std::runtime_error("cannot write " + output_path);
    }
    if (!quiet) print_summary(study);
    if (results_dir.empty()) return exit_ok;
    const RecordSet records = study_records(study, file.acceptance, name, variant);
    append_records(results_dir, records);
    if (!quiet) std::fputs(records_table(records).c_str(), stdout);
    const int failed = records.failures();
    if (!quiet)
      std::printf("%zu records, %d failed -> %s/metrics.jsonl\n", records.records.size(), failed,
                  results_dir.c_str());
    return failed == 0 ? exit_ok : exit_failed_tolerance;
  } catch (const InputError& e) {
    std::fprintf(stderr, "seep_seepage_reference: %s\n", e.what());
    if (!results_dir.empty()) {
      try {
        append_records(results_dir, failure_records(name.empty() ? "seepage" : name, variant,
                                                    std::string("bad input: ") + e.what()));
      } catch (const std::exception&) {
      }
    }
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seep_seepage_reference: error: %s\n", e.what());
    return exit_error;
  }
}
