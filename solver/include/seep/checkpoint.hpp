// Checkpoint: the state of a run between two steps, complete enough that a run continued from it
// takes the same steps as the run that wrote it (bitwise, on the same build and thread count).
// One HDF5 file, written as `<path>.partial`, fsynced and renamed: a checkpoint under its name is
// always whole, and a crash while writing one leaves the previous one in place.
#pragma once

#include "seep/run_file.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace seep {

struct Checkpoint {
  // The scene as run (overrides included), so a restart needs only this file.
  std::string scene_text, scene_path, git_commit;
  std::int64_t dim = 2;

  // The run loop: where it stands and when it next samples, writes markers and snapshots.
  std::int64_t step = 0;
  double time = 0.0, next_probe = 0.0, next_marker = 0.0, next_output = 0.0;

  // The run summary so far.
  double max_speed = 0.0, dt_min = 0.0, dt_max = 0.0, ppe_residual_max = 0.0;
  std::int64_t ppe_iterations = 0, particles_added = 0, particles_removed = 0;
  std::int64_t particles_at_start = 0, fluid_particles_at_start = 0;

  // Particles, n of them; vectors as n x dim, row-major.
  std::vector<double> position, velocity, pressure, density, mass, porosity;
  std::vector<std::int8_t> type;

  // What the stepper carries from one step to the next.
  std::vector<double> viscous_previous; // midpoint scheme: the last step's viscous term, n x dim
  double dt_previous = 0.0;             // the last step's dt (0: none yet)
  std::int64_t stepper_steps = 0;       // steps taken, for the remeshing cadence
  std::vector<double> coefficients;     // porous (eps, Cr, a, b) per particle at the last
                                        // geometry update: the explicit-drag dt limit reads them
  // The PPE backend's (PpeCarriedState; amg_cg: its hierarchy's levels A_0, P_0, A_1, P_1,
  // ..., A_L in compressed rows, one after another, with the rows, columns and entries of each
  // in ppe_level_shapes, and the particles of its setup rows; all empty for the other backends).
  std::vector<std::int64_t> ppe_level_shapes, ppe_level_starts, ppe_level_columns;
  std::vector<double> ppe_level_values;
  std::vector<std::int64_t> ppe_setup_particles;
  std::int64_t ppe_setup_same_layout = 0, ppe_fresh_iterations = 0, ppe_excess_iterations = 0;

  // Level zones: the levels at t = 0, from which their targets ramp, the surface and hydraulic
  // zones' filtered offsets and the sensor zones' trims (0 for the others).
  std::vector<double> zone_start_levels, zone_level_offsets, zone_level_trims;

  // The recorded series (their time-dependent parts; names and positions come from the scene).
  std::vector<double> probe_times;
  std::vector<std::vector<double>> probe_pressure, probe_head, probe_velocity;
  std::vector<std::vector<double>> level, level_target;
  std::vector<double> level_fluid_particles;
  std::vector<double> marker_times;
  MarkerFields markers_eq14, markers_shepard;
  // The markers' running averages (markers.averaging_time > 0; empty before the first step):
  // MoundMarkers::averages(), and the time from which they decide the state.
  std::vector<double> marker_averages;
  double marker_averages_formed_at = 0.0;
};

/// Writes `path` atomically (via `<path>.partial`, fsync, rename). Throws std::runtime_error.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);

/// Reads a checkpoint; a missing, unreadable or foreign file throws SceneError (bad input).
Checkpoint read_checkpoint(const std::filesystem::path& path);

} // namespace seep
