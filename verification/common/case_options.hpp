// The command-line options every verification case shares: where its records go, the case's
// name in them, and scene overrides.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace seep::verification {

struct CaseOptions {
  std::string results = "results";
  std::string label;
  std::vector<std::string> overrides;
};

inline void add_case_options(CLI::App& app, CaseOptions& o) {
  app.add_option("--results", o.results, "Folder for metrics.jsonl");
  app.add_option("--case", o.label, "Case name in the records");
  app.add_option("--set", o.overrides, "Scene overrides key.path=value");
}

} // namespace seep::verification
