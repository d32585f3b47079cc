// RunFile: one HDF5 file per run (particle snapshots, probe time series, metadata) plus an XDMF
// file beside it for ParaView. Written under a temporary name and renamed when complete, so a
// crash never leaves a file that looks whole.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace seep {

/// One particle snapshot, as flat arrays (n particles; vectors stored n x dim, row-major).
struct SnapshotView {
  int step = 0;
  double time = 0.0;
  int dim = 2;
  std::span<const double> position;  // n * dim
  std::span<const double> velocity;  // n * dim
  std::span<const double> pressure;  // n
  std::span<const double> density;   // n
  std::span<const std::int8_t> type; // n (0 fluid, 1 wall, 2 dummy)
};

/// Time series of all probes: times[k], and per probe the sampled fields at times[k].
struct ProbeSeries {
  int dim = 2;
  std::vector<std::string> names;
  std::vector<std::vector<double>> positions; // per probe, size dim
  std::vector<double> times;
  std::vector<std::vector<double>> pressure; // [probe][k]
  std::vector<std::vector<double>> head;     // [probe][k] piezometric head
  std::vector<std::vector<double>> velocity; // [probe][k*dim + d]
};

/// Water levels over time (level gauges and level zones), sampled with the probes.
struct LevelSeries {
  std::vector<std::string> names;          // gauges, then zones as "zone:<name>"
  std::vector<double> x;                   // column centre along x
  std::vector<double> width;               // column width along x
  std::vector<std::vector<double>> level;  // [column][k] at ProbeSeries::times
  std::vector<std::vector<double>> target; // [column][k]: a zone's target, NaN for gauges
  std::vector<double> fluid_particles;     // [k]: water particles at each time
};

/// Mound markers over time (Scene::markers): per interpolation (eq14, shepard) the fields.
struct MarkerFields {
  std::vector<double> head;         // [k * m + j]
  std::vector<double> gradient;     // [(k * m + j) * dim + d]
  std::vector<double> permeability; // [k * m + j], |v_D| / |i|
  std::vector<std::int8_t> movable; // [k * m + j], the criterion's gradient > i_c
  std::vector<double> onset;        // [j], first time movable; NaN: never
  std::vector<double> exit_head;    // [k * m + j], the head beyond the marker's exit (the open
                                    // water above its region's top); NaN: none (a solid above)
};

struct MarkerSeries {
  int dim = 2;
  std::vector<std::string> names;        // gauges by name, then lattice markers M1, M2, ...
  std::vector<std::int8_t> is_gauge;     // [j]
  std::vector<double> positions;         // [j * dim + d]
  std::vector<double> critical_gradient; // [j], i_c = (Gs - 1)/(1 + e)
  std::vector<double> area;              // [j]: the share of the region a lattice marker
                                         // stands for (spacing^dim), 0 for gauges
  std::vector<double> prism_depth;       // [j]: from the marker up to its region's top (m);
                                         // NaN: a solid caps it, no exit (piping_criteria.hpp)
  std::string interpolation = "shepard"; // the one that decides the state
  std::string gradient = "symmetric";    // how i is computed on the water particles
  std::string criterion = "magnitude";   // which gradient decides the state (piping_criteria.hpp)
  double datum = 0.0;                    // head datum
  double averaging_time = 0.0;           // s; > 0: samples are running averages over steps
  double judged_from = 0.0;              // s: samples before it decide no state (averaging)
  std::vector<double> times;
  MarkerFields eq14, shepard;

  std::size_t size() const { return names.size(); }
  bool empty() const { return names.empty(); }
};

/// Run metadata stored as attributes and datasets under /metadata.
struct RunMetadata {
  std::string scene_text;
  std::string scene_path;
  std::string version;
  std::string git_commit;
  std::string status;         // ok | diverged | failed
  std::string message;        // empty when ok
  std::string restarted_from; // "step N, t = T" of the checkpoint it continued from; empty: none
  int steps = 0;
  double t_end = 0.0;
  double wall_seconds = 0.0;
  // Named timings in seconds (e.g. "neighbors", "ppe_assembly", "ppe_solve").
  std::vector<std::pair<std::string, double>> timings;
};

class RunFile {
public:
  /// Opens `<path>.partial` for writing; `path` must end in ".h5".
  RunFile(std::filesystem::path path, int dim);
  ~RunFile(); // removes the partial file if finish() was not called
  RunFile(const RunFile&) = delete;
  RunFile& operator=(const RunFile&) = delete;

  void write_snapshot(const SnapshotView& snapshot);
  /// Writes probes and metadata, closes the file, writes the XDMF beside it, then renames
  /// `<path>.partial` to `path` (atomic on one file system).
  void finish(const ProbeSeries& probes, const RunMetadata& metadata,
              const LevelSeries& levels = {}, const MarkerSeries& markers = {});

  const std::filesystem::path& path() const { return path_; }

private:
  struct Impl;
  std::filesystem::path path_;
  std::unique_ptr<Impl> impl_;
};

} // namespace seep
