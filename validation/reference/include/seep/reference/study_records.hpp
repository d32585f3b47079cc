// A convergence study as metric records (docs/metric-records.md of seepsph): JSON Lines
// appended to <results>/metrics.jsonl. Written here, not through the SPH library, so that the
// reference stays independent of the solver it checks.
#pragma once

#include "seep/reference/convergence_study.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace seep::reference {

/// Tolerances the records are judged by; an absent one leaves its records unjudged.
struct Acceptance {
  /// Every query point's GCI_fine (absolute) over the head scale (the range of the
  /// prescribed heads, dh for the mound): a tolerance that scales with the problem.
  std::optional<double> head_gci_max_over_head_scale;
  std::optional<double> head_order_min;       // the smallest observed order over the query points
  std::optional<double> outflow_gci_rel_max;  // every head boundary's flux GCI_fine (relative)
  std::optional<double> flux_balance_rel_max; // |sum of outflows - source| / sum |node flux|
};

struct RecordSet {
  std::string case_name;
  std::string variant; // prefix of every record's variant, e.g. "dh=0.145"
  std::vector<nlohmann::ordered_json> records;

  /// How many records have passed == false or a status other than ok.
  int failures() const;
};

/// The records of a finished study: per grid ("<variant>,grid=h/<n>", n the subdivision of
/// the coarsest grid) and its error estimate ("<variant>,gci").
RecordSet study_records(const ConvergenceStudy& study, const Acceptance& acceptance,
                        const std::string& case_name, const std::string& variant);

/// One record with status failed, for a study that could not run.
RecordSet failure_records(const std::string& case_name, const std::string& variant,
                          const std::string& message);

/// Appends to <dir>/metrics.jsonl (creating dir) in one write; adds git and time.
void append_records(const std::filesystem::path& dir, const RecordSet& set);

/// A plain-text table of the records, one per line.
std::string records_table(const RecordSet& set);

} // namespace seep::reference
