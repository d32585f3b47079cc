// A run file (seep::RunFile: HDF5 + XDMF) for a case that steps its simulation itself
// (advance_to): the particle snapshots it takes at the times it chooses, in the layout
// Simulation::run() writes, so that reports/snapshot.py, the report's flow pictures and
// ParaView read both alike. Taking a snapshot only reads the particles.
#pragma once

#include "seep/particle_snapshot.hpp"
#include "seep/run_file.hpp"
#include "seep/simulation.hpp"
#include "seep/version.hpp"

#include <filesystem>

namespace seep::verification {

template <int Dim> class SnapshotFile {
public:
  SnapshotFile(const std::filesystem::path& path, const Simulation<Dim>& sim)
      : sim_(sim), file_(with_folder(path), Dim) {}

  void write(long step, double t) { snapshot_.write(file_, sim_.particles(), step, t); }

  /// Writes the metadata of the run and closes the file (no probes: the case keeps its own).
  void finish(const RunSummary& run) {
    RunMetadata meta;
    meta.scene_text = sim_.scene().text;
    meta.scene_path = sim_.scene().source_path;
    meta.version = seep::version;
    meta.git_commit = seep::git_commit;
    meta.status = to_string(run.status);
    meta.message = run.message;
    meta.steps = static_cast<int>(run.steps);
    meta.t_end = run.time;
    meta.wall_seconds = run.wall_seconds;
    ProbeSeries probes;
    probes.dim = Dim;
    file_.finish(probes, meta);
  }

private:
  // The path, its folder created.
  static const std::filesystem::path& with_folder(const std::filesystem::path& path) {
    if (const auto dir = path.parent_path(); !dir.empty()) std::filesystem::create_directories(dir);
    return path;
  }

  const Simulation<Dim>& sim_;
  RunFile file_;
  ParticleSnapshot<Dim> snapshot_;
};

} // namespace seep::verification
