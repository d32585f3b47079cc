// The problem description file (TOML) of seep_seepage_reference; the format is described in
// validation/reference/README.md and scenes/reference/kasama_reference.toml is an example.
#pragma once

#include "seep/reference/convergence_study.hpp"
#include "seep/reference/study_records.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace seep::reference {

struct ProblemFile {
  SeepageProblem problem;
  StudySettings study;
  Acceptance acceptance;
};

/// Command-line replacements of file values.
struct ProblemOverrides {
  std::vector<std::pair<std::string, double>> heads; // every head piece of that name
  std::vector<double> spacings;                      // replaces grids.spacings when not empty
};

/// Throws InputError naming the file and key for anything missing, unknown or out of range.
ProblemFile parse_problem(std::string_view text, const std::string& source_name,
                          const ProblemOverrides& overrides = {});
ProblemFile load_problem_file(const std::string& path, const ProblemOverrides& overrides = {});

} // namespace seep::reference
