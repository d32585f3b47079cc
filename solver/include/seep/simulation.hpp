// Simulation: a scene built into particles and advanced by the stabilized ISPH step to t_end,
// with time-step control, divergence detection, probes and the HDF5 run file.
#pragma once

#include "seep/checkpoint.hpp"
#include "seep/level_control.hpp"
#include "seep/mound_markers.hpp"
#include "seep/particles.hpp"
#include "seep/run_file.hpp"
#include "seep/scene.hpp"
#include "seep/stabilized_isph.hpp"

#include <csignal>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace seep {

enum class RunStatus { ok, diverged, failed, interrupted };
const char* to_string(RunStatus s);

struct RunOptions {
  std::optional<std::filesystem::path> run_file; // HDF5 run file to write (none: no output)
  bool progress = false;                         // print progress to stderr
  // Checkpoint file (none: no checkpoints), written every checkpoint_every steps (0: only when
  // stopped) and when *stop is raised.
  std::optional<std::filesystem::path> checkpoint_file;
  long checkpoint_every = 0;
  // Continue from this checkpoint instead of t = 0; the scene must be the one it was run with.
  const Checkpoint* restart = nullptr;
  // Raised (by a SIGINT handler) to stop after the step in progress: the run writes its
  // checkpoint and run file and ends with status interrupted.
  const volatile std::sig_atomic_t* stop = nullptr;
};

struct RunSummary {
  RunStatus status = RunStatus::ok;
  std::string message; // why it diverged or failed
  long steps = 0;
  double time = 0.0;
  double wall_seconds = 0.0;
  double max_speed = 0.0; // largest fluid speed over the whole run
  double dt_min = 0.0, dt_max = 0.0;
  long ppe_iterations = 0; // summed over steps
  double ppe_residual_max = 0.0;
  std::size_t particles = 0, fluid_particles = 0;  // at the start
  long particles_added = 0, particles_removed = 0; // by the level zones
  StepTimings timings;
};

template <int Dim> class Simulation {
public:
  explicit Simulation(const Scene& scene);
  ~Simulation();

  /// Runs to t_end (or until divergence). Never throws for a diverged run: the summary says so.
  RunSummary run(const RunOptions& options = {});

  /// A body force per unit mass f(x, t) beside gravity, for manufactured solutions and driven
  /// columns: run() applies it at the middle of each step, f(x, t + dt/2); the markers' head
  /// counts its potential (MoundMarkers::set_body_force).
  void set_body_force(std::function<Vec<Dim>(const Vec<Dim>&, double)> f) {
    body_force_ = std::move(f);
    markers_->set_body_force(body_force_);
  }

  /// One step of size dt outside run(): for tests and studies that drive the stepper.
  StepReport advance(double dt) { return stepper_->step(particles_, dt); }

  const Scene& scene() const { return scene_; }
  const ParticleStore<Dim>& particles() const { return particles_; }
  /// For cases that set initial fields the scene cannot express (e.g. a Taylor-Green velocity)
  /// before run() or advance().
  ParticleStore<Dim>& mutable_particles() { return particles_; }
  const StabilizedIsph<Dim>& stepper() const { return *stepper_; }
  double lattice_number_density() const { return n0_; }
  /// Time step the limits allow for the current state (fixed dt if the scene sets one).
  double stable_dt() const;
  /// Speed scale for the CFL limit and blow-up detection: the scene's or sqrt(2|g|H).
  double velocity_scale() const { return velocity_scale_; }
  /// Kinematic viscosity between water particles: physics.nu plus the artificial C h U.
  double viscosity() const { return viscosity_; }
  /// Empty while the state is sound; else why not (non-finite values, a speed beyond
  /// 10 x velocity_scale(), or water beyond the outer layer of a wall face), naming the
  /// particle, the step and the time. run() stops on it.
  std::string check_state(long step, double t) const;

  /// Series recorded by the last run(): probes, levels, markers.
  const ProbeSeries& probe_series() const { return probes_; }
  const LevelSeries& level_series() const { return levels_; }
  const MarkerSeries& marker_series() const { return markers_->series(); }

private:
  // Where the run loop stands between two steps.
  struct LoopState {
    double t = 0.0;
    long step = 0;
    double next_probe = 0.0, next_marker = 0.0, next_output = 0.0;
  };
  Checkpoint capture(const LoopState& loop, const RunSummary& sum) const;
  void restore(const Checkpoint& c, LoopState& loop, RunSummary& sum);

  Scene scene_;
  double n0_ = 0.0;
  double velocity_scale_ = 0.0;
  double viscosity_ = 0.0;
  double nominal_dt_ = 0.0; // the stable dt at the velocity scale: its CFL, viscous, force limits
  ParticleStore<Dim> particles_;
  std::unique_ptr<StabilizedIsph<Dim>> stepper_;
  std::function<Vec<Dim>(const Vec<Dim>&, double)> body_force_;
  std::unique_ptr<LevelController<Dim>> levels_control_;
  std::vector<OutletBox<Dim>> outlets_; // [[outlets]]: the water leaving them is removed
  std::unique_ptr<MoundMarkers<Dim>> markers_;
  ProbeSeries probes_;
  LevelSeries levels_;
};

/// Runs a scene of either dimension; used by the CLI.
RunSummary run_scene(const Scene& scene, const RunOptions& options);

} // namespace seep
