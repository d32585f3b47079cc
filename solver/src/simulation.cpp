#include "seep/simulation.hpp"

#include "seep/particle_snapshot.hpp"
#include "seep/probes.hpp"
#include "seep/scene_builder.hpp"
#include "seep/scene_schema.hpp"
#include "seep/version.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace seep {

const char* to_string(RunStatus s) {
  switch (s) {
  case RunStatus::ok:
    return "ok";
  case RunStatus::diverged:
    return "diverged";
  case RunStatus::failed:
    return "failed";
  case RunStatus::interrupted:
    return "interrupted";
  }
  return "failed";
}

namespace {

// The AMG levels into a checkpoint's flat arrays (Checkpoint::ppe_level_*), in the order
// A_0, P_0, A_1, ..., A_L.
void flatten_levels(const PpeCarriedState& s, Checkpoint& c) {
  for (std::size_t l = 0; l < s.amg_operators.size(); ++l)
    for (const CsrMatrix* M :
         {&s.amg_operators[l],
          l < s.amg_interpolations.size() ? &s.amg_interpolations[l] : nullptr}) {
      if (!M) continue;
      c.ppe_level_shapes.insert(c.ppe_level_shapes.end(),
                                {M->rows, M->cols, static_cast<std::int64_t>(M->col.size())});
      c.ppe_level_starts.insert(c.ppe_level_starts.end(), M->start.begin(), M->start.end());
      c.ppe_level_columns.insert(c.ppe_level_columns.end(), M->col.begin(), M->col.end());
      c.ppe_level_values.insert(c.ppe_level_values.end(), M->value.begin(), M->value.end());
    }
}

// The reverse; false if the arrays' sizes do not add up (the levels' own fit is the
// hierarchy's to check).
bool unflatten_levels(const Checkpoint& c, PpeCarriedState& s) {
  const auto& shapes = c.ppe_level_shapes;
  if (shapes.size() % 6 != 3) return false; // (A, P) pairs and the coarsest A
  const auto fits = [](std::int64_t v) { return v >= 0 && v < std::numeric_limits<int>::max(); };
  std::size_t starts = 0, entries = 0;
  for (std::size_t k = 0; k < shapes.size(); k += 3) {
    const std::int64_t rows = shapes[k], cols = shapes[k + 1], nnz = shapes[k + 2];
    if (!fits(rows) || !fits(cols) || !fits(nnz)) return false;
    const auto n = static_cast<std::size_t>(rows) + 1, m = static_cast<std::size_t>(nnz);
    if (c.ppe_level_starts.size() < starts + n || c.ppe_level_columns.size() < entries + m ||
        c.ppe_level_values.size() < entries + m)
      return false;
    CsrMatrix M;
    M.rows = static_cast<int>(rows);
    M.cols = static_cast<int>(cols);
    for (std::size_t q = starts; q < starts + n; ++q) {
      if (!fits(c.ppe_level_starts[q])) return false;
      M.start.push_back(static_cast<int>(c.ppe_level_starts[q]));
    }
    for (std::size_t q = entries; q < entries + m; ++q) {
      if (!fits(c.ppe_level_columns[q])) return false;
      M.col.push_back(static_cast<int>(c.ppe_level_columns[q]));
    }
    M.value.assign(c.ppe_level_values.begin() + static_cast<std::ptrdiff_t>(entries),
                   c.ppe_level_values.begin() + static_cast<std::ptrdiff_t>(entries + m));
    starts += n;
    entries += m;
    (k % 6 == 0 ? s.amg_operators : s.amg_interpolations).push_back(std::move(M));
  }
  return starts == c.ppe_level_starts.size() && entries == c.ppe_level_columns.size() &&
         entries == c.ppe_level_values.size();
}

template <int Dim> Vec<Dim> to_vec(const std::vector<double>& v) {
  Vec<Dim> x;
  for (int d = 0; d < Dim; ++d)
    x[d] = v[d];
  return x;
}

template <int Dim> std::string where(const Vec<Dim>& x) {
  std::ostringstream s;
  s << "(";
  for (int d = 0; d < Dim; ++d)
    s << (d ? ", " : "") << x[d];
  s << ")";
  return s.str();
}

/// Progress on stderr: one updating line on a terminal, plain lines every 10 s otherwise.
class Progress {
public:
  Progress(bool enabled, double t_end)
      : enabled_(enabled), tty_(isatty(fileno(stderr))), t_end_(t_end),
        start_(std::chrono::steady_clock::now()), last_(start_) {}

  void update(long step, double t, bool final = false) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!final && since < (tty_ ? 0.5 : 10.0)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? step / elapsed : 0.0;
    const double eta = t > 0 ? elapsed * (t_end_ - t) / t : 0.0;
    std::fprintf(stderr, "%sstep %ld  t = %.4g / %.4g s  %.1f steps/s  ETA %.0f s%s",
                 tty_ ? "\r" : "", step, t, t_end_, rate, std::max(0.0, eta),
                 tty_ && !final ? "   " : "\n");
    std::fflush(stderr);
  }

private:
  bool enabled_, tty_;
  double t_end_;
  std::chrono::steady_clock::time_point start_, last_;
};

} // namespace

template <int Dim> Simulation<Dim>::Simulation(const Scene& scene) : scene_(scene) {
  if (scene.dim != Dim) throw SceneError(scene.source_path + ": scene.dimension mismatch");
  const double h = scene.h_over_dx * scene.dx;
  const Kernel<Dim> kernel(scene.kernel, h);
  n0_ = seep::lattice_number_density(kernel, scene.dx);
  particles_ = build_particles<Dim>(scene, n0_);
  if (particles_.count(ParticleType::fluid) == 0)
    throw SceneError(scene.source_path + ": fluid: the regions contain no lattice point");

  IsphSettings<Dim> s;
  s.rho0 = scene.rho;
  s.nu = scene.nu;
  s.gravity = to_vec<Dim>(scene.gravity);
  s.alpha = scene.alpha;
  s.beta = scene.beta;
  s.surface_detection = scene.surface_detection;
  s.lattice_divergence = seep::lattice_position_divergence(kernel, scene.dx);
  s.surface_divergence = scene.surface_divergence_fraction * s.lattice_divergence;
  s.wall_faces = wall_faces<Dim>(scene);
  s.surface_min_neighbors =
      scene.surface_neighbor_fraction * seep::lattice_neighbor_count(kernel, scene.dx);
  s.dx = scene.dx;
  s.n0 = n0_;
  s.pressure_gradient = scene.pressure_gradient;
  s.smagorinsky = scene.eddy_viscosity == EddyViscosity::smagorinsky;
  s.smagorinsky_cs = scene.smagorinsky_cs;
  s.shifting = scene.shifting;
  s.shifting_coefficient = scene.shifting_coefficient;
  s.shifting_velocity = scene.shifting_velocity;
  s.implicit_drag = scene.drag_treatment == DragTreatment::implicit;
  s.alpha_at_jumps = scene.alpha_at_porosity_jumps == AlphaAtJumps::on;
  s.alpha_near_surface = scene.alpha_near_surface;
  s.wall_pressure = scene.wall_pressure;
  s.wall_contact = scene.wall_contact;
  s.negative_pressure = scene.negative_pressure;
  s.normal_wall_flux = scene.wall_flux == WallFlux::normal;
  s.project_at_predicted = scene.projection_positions == ProjectionPositions::predicted;
  s.corrected_divergence = scene.velocity_divergence == VelocityDivergence::corrected;
  s.surface_pressure = scene.surface_pressure;
  for (const Outlet& o : scene.outlets)
    s.outlets.push_back({to_vec<Dim>(o.lo), to_vec<Dim>(o.hi), o.pressure});
  outlets_ = s.outlets;
  s.midpoint_time = scene.time_scheme == TimeScheme::midpoint;
  s.pressure_theta = s.midpoint_time ? 0.5 : 0.0;
  s.pore_velocity_advection = scene.mound_advection == MoundAdvection::pore;
  if (scene.laplacian_normalisation == LaplacianNormalisation::lattice)
    s.laplacian_scale = 1.0 / lattice_laplacian_moment(kernel, scene.dx);

  if (scene.velocity_scale) {
    velocity_scale_ = *scene.velocity_scale;
  } else {
    double zlo = 1e300, zhi = -1e300;
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (particles_.type[i] == ParticleType::fluid) {
        zlo = std::min(zlo, particles_.position[i][Dim - 1]);
        zhi = std::max(zhi, particles_.position[i][Dim - 1]);
      }
    const double height = zhi - zlo + scene.dx;
    velocity_scale_ = std::sqrt(2.0 * s.gravity.norm() * height);
    if (!(velocity_scale_ > 0)) velocity_scale_ = 1.0; // no gravity: a unit scale
  }
  // The artificial part scales with h, so the scheme tends to physics.nu as dx shrinks. It acts
  // between water particles only; the viscous limit takes the larger water-water viscosity.
  s.artificial_nu = scene.artificial_viscosity * h * velocity_scale_;
  viscosity_ = s.nu + s.artificial_nu;
  if (scene.dt && scene.artificial_viscosity > 0 &&
      *scene.dt > scene.viscous_number * h * h / viscosity_)
    throw SceneError(scene.source_path + ": time.dt = " + std::to_string(*scene.dt) +
                     ": unstable dt: above the viscous limit viscous_number * h^2 / nu = " +
                     std::to_string(scene.viscous_number * h * h / viscosity_) +
                     " s with the artificial viscosity (nu = " + std::to_string(viscosity_) +
                     " m2/s)");

  nominal_dt_ = scene.cfl * h / velocity_scale_;
  if (viscosity_ > 0)
    nominal_dt_ = std::min(nominal_dt_, scene.viscous_number * h * h / viscosity_);
  if (s.gravity.norm() > 0)
    nominal_dt_ = std::min(nominal_dt_, scene.force_number * std::sqrt(h / s.gravity.norm()));
  if (scene.density_relaxation_step == DensityRelaxationStep::nominal)
    s.density_relaxation_dt = scene.dt ? *scene.dt : nominal_dt_;
  stepper_ = std::make_unique<StabilizedIsph<Dim>>(
      s, kernel, periodic_box<Dim>(scene),
      make_ppe_solver(scene.ppe_backend, scene.ppe_tolerance, scene.ppe_max_iterations,
                      AmgSettings{scene.ppe_amg_aggressive_levels}),
      PorosityField<Dim>(scene, kernel));
  stepper_->calibrate_density(particles_); // also sets the initial geometry
  if (scene.remeshing == Remeshing::lattice) {
    // The initial lattice must fill the box: a free surface has no lattice to return to.
    std::size_t sites = 1;
    for (int d = 0; d < Dim; ++d)
      sites *= static_cast<std::size_t>(
          std::lround((scene.domain_hi[d] - scene.domain_lo[d]) / scene.dx));
    const std::size_t fluid = particles_.count(ParticleType::fluid);
    if (fluid != sites)
      throw SceneError(scene.source_path + ": solver.remeshing = \"lattice\": the fluid (" +
                       std::to_string(fluid) + " particles) must fill the periodic box (" +
                       std::to_string(sites) + " lattice sites)");
    std::vector<Vec<Dim>> lattice;
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (particles_.type[i] == ParticleType::fluid) lattice.push_back(particles_.position[i]);
    stepper_->enable_remeshing(std::move(lattice), scene.remesh_interval);
  }
  levels_control_ = std::make_unique<LevelController<Dim>>(scene);
  markers_ = std::make_unique<MoundMarkers<Dim>>(scene, kernel, stepper_->box());
}

template <int Dim> Simulation<Dim>::~Simulation() = default;

template <int Dim> double Simulation<Dim>::stable_dt() const {
  if (scene_.dt) return *scene_.dt;
  const double h = stepper_->kernel().h();
  double umax = 0.0, drag_rate = 0.0;
  const auto& coef = stepper_->coefficients();
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (particles_.type[i] == ParticleType::fluid) {
      const double v = particles_.velocity[i].norm();
      umax = std::max(umax, v / particles_.porosity[i]); // particles move with the pore velocity
      if (i >= coef.size()) continue; // added by a level zone since the last step: open water
      const auto& c = coef[i];
      drag_rate = std::max(drag_rate, c.eps / c.cr * (c.a + 2.0 * c.b * v));
    }
  // The nominal step, shortened where the flow is faster than its velocity scale.
  double dt = umax > velocity_scale_ ? std::min(nominal_dt_, scene_.cfl * h / umax) : nominal_dt_;
  // Explicit drag is stable for dt (eps/Cr)(a + 2 b |v|) < 2: keep to half of that.
  if (scene_.drag_treatment == DragTreatment::explicit_ && drag_rate > 0)
    dt = std::min(dt, 1.0 / drag_rate);
  return dt;
}

// Non-finite values, a speed beyond 10x the flow's scale, or water beyond a wall's outer layer:
// say which particle, where, when.
template <int Dim> std::string Simulation<Dim>::check_state(long step, double t) const {
  const double limit = 10.0 * velocity_scale_;
  // Water past a wall's outer layer has left the tank: the wall no longer acts on it and it
  // falls freely, so without this check it is caught only once its speed passes the limit,
  // seconds and metres later (at dx = 5 mm in the Kasama scene: 29 m below the floor).
  const double wall_depth = wall_layer_count(scene_) * scene_.dx;
  const char* axes = "xyz";
  std::array<std::array<bool, 2>, Dim> walled{};
  for (int d = 0; d < Dim; ++d)
    walled[d] = {has_wall_face(scene_, d, false), has_wall_face(scene_, d, true)};
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (particles_.type[i] != ParticleType::fluid) continue;
    const auto& x = particles_.position[i];
    const auto& v = particles_.velocity[i];
    // The message's stream is made only for the particle that fails: made for every particle,
    // it was a fifth of a still tank's run at 20k particles.
    if (!x.allFinite() || !v.allFinite() || !std::isfinite(particles_.pressure[i])) {
      std::ostringstream s;
      s << "non-finite state at particle " << i << " near " << where<Dim>(x) << " at step " << step
        << ", t = " << t;
      return s.str();
    }
    for (int d = 0; d < Dim; ++d)
      for (const bool upper : {false, true}) {
        if (!walled[d][upper]) continue;
        const double face =
            upper ? scene_.domain_hi[d] + wall_depth : scene_.domain_lo[d] - wall_depth;
        if (upper ? x[d] <= face : x[d] >= face) continue;
        std::ostringstream s;
        s << "water left the domain: particle " << i << " at " << where<Dim>(x) << " is beyond the "
          << axes[d] << (upper ? '+' : '-') << " wall's outer layer (" << axes[d] << " = " << face
          << ") at step " << step << ", t = " << t;
        return s.str();
      }
    const double speed = v.norm() / particles_.porosity[i];
    if (speed > limit) {
      std::ostringstream s;
      s << "velocity blow-up: particle " << i << " at " << where<Dim>(x) << " has speed " << speed
        << " m/s > 10 x velocity scale " << velocity_scale_ << " m/s at step " << step
        << ", t = " << t;
      return s.str();
    }
  }
  return {};
}

template <int Dim> RunSummary Simulation<Dim>::run(const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RunSummary sum;
  sum.particles = particles_.size();
  sum.fluid_particles = particles_.count(ParticleType::fluid);
  sum.dt_min = 1e300;

  std::unique_ptr<RunFile> file;
  if (options.run_file) {
    // Created only now, after the scene has built: bad input leaves no output folder behind.
    if (const auto dir = options.run_file->parent_path(); !dir.empty())
      std::filesystem::create_directories(dir);
    file = std::make_unique<RunFile>(*options.run_file, Dim);
  }
  if (options.checkpoint_file)
    if (const auto dir = options.checkpoint_file->parent_path(); !dir.empty())
      std::filesystem::create_directories(dir);

  ProbeSeries& probes = probes_;
  probes = ProbeSeries{};
  probes.dim = Dim;
  for (const auto& pr : scene_.probes) {
    probes.names.push_back(pr.name);
    probes.positions.push_back(pr.position);
  }
  probes.pressure.resize(scene_.probes.size());
  probes.head.resize(scene_.probes.size());
  probes.velocity.resize(scene_.probes.size());
  const double rho_g = scene_.rho * to_vec<Dim>(scene_.gravity).norm();
  // Level gauges, then the zones, sampled with the probes.
  levels_ = LevelSeries{};
  std::vector<LevelMeter<Dim>> columns;
  for (const auto& g : scene_.level_gauges) {
    columns.emplace_back(scene_, gauge_column<Dim>(scene_, g), g.measure);
    levels_.names.push_back(g.name);
    levels_.x.push_back(g.x);
    levels_.width.push_back(columns.back().window.hi[0] - columns.back().window.lo[0]);
  }
  for (std::size_t k = 0; k < levels_control_->size(); ++k) {
    const LevelZone& z = levels_control_->zone(k);
    levels_.names.push_back("zone:" + z.name);
    levels_.x.push_back(0.5 * (z.lo[0] + z.hi[0]));
    levels_.width.push_back(z.hi[0] - z.lo[0]);
  }
  levels_.level.resize(levels_.names.size());
  levels_.target.resize(levels_.names.size());
  LoopState loop;
  auto sample = [&](double t) {
    probes.times.push_back(t);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = 0; k < columns.size(); ++k) {
      levels_.level[k].push_back(columns[k].level(particles_));
      levels_.target[k].push_back(nan);
    }
    for (std::size_t k = 0; k < levels_control_->size(); ++k) {
      levels_.level[columns.size() + k].push_back(levels_control_->level(particles_, k));
      levels_.target[columns.size() + k].push_back(levels_control_->target(k, t));
    }
    levels_.fluid_particles.push_back(static_cast<double>(particles_.count(ParticleType::fluid)));
    for (std::size_t k = 0; k < scene_.probes.size(); ++k) {
      const auto s =
          sample_probe<Dim>(particles_, to_vec<Dim>(scene_.probes[k].position), stepper_->kernel(),
                            stepper_->box(), rho_g > 0 ? rho_g : 1.0, scene_.head_datum);
      probes.pressure[k].push_back(s.pressure);
      probes.head[k].push_back(s.head);
      probes.velocity[k].insert(probes.velocity[k].end(), s.velocity.begin(), s.velocity.end());
    }
    loop.next_probe = t + scene_.probe_interval;
  };

  ParticleSnapshot<Dim> snapshots;
  auto snapshot = [&](long step, double t) {
    if (file) snapshots.write(*file, particles_, step, t);
  };

  auto sample_markers = [&](double t) {
    markers_->sample(particles_, t);
    loop.next_marker = t + scene_.markers.interval;
  };
  auto save_checkpoint = [&] {
    if (options.checkpoint_file) write_checkpoint(*options.checkpoint_file, capture(loop, sum));
  };

  Progress progress(options.progress, scene_.t_end);
  if (options.restart) {
    restore(*options.restart, loop, sum);
  } else {
    levels_control_->start(particles_);
    sample(0.0);
    // Markers from the first interval on: at t = 0 no pressure has been solved yet, and a head
    // of z - datum would read as a gradient of 1 everywhere.
    loop.next_marker = scene_.markers.interval;
    loop.next_output = scene_.output_interval;
  }
  // A restarted run file starts with the state it restarted from.
  snapshot(loop.step, loop.t);
  double& t = loop.t;
  long& step = loop.step;
  double& next_output = loop.next_output;
  // Stop within a tiny fraction of a step of t_end (no sliver step from round-off).
  const double t_stop = scene_.t_end * (1.0 - 1e-12);
  try {
    while (t < t_stop) {
      if (step >= scene_.max_steps) {
        sum.status = RunStatus::failed;
        sum.message = "reached time.max_steps = " + std::to_string(scene_.max_steps) +
                      " at t = " + std::to_string(t) + " before t_end";
        break;
      }
      // Land on the next output time or t_end by splitting what remains into equal steps: a
      // sliver of a last step would blow up the alpha (rho0 - rho)/dt^2 source.
      double dt = stable_dt();
      double target = scene_.t_end;
      if (scene_.output_interval > 0) target = std::min(target, next_output);
      const double remaining = target - t;
      dt = remaining / std::ceil(remaining / dt * (1.0 - 1e-12));
      if (body_force_) {
        const double mid = t + 0.5 * dt;
        stepper_->set_body_force([this, mid](const Vec<Dim>& x) { return body_force_(x, mid); });
      }
      const StepReport r = stepper_->step(particles_, dt);
      t += dt;
      ++step;
      sum.dt_min = std::min(sum.dt_min, dt);
      sum.dt_max = std::max(sum.dt_max, dt);
      sum.ppe_iterations += r.ppe_iterations;
      sum.ppe_residual_max = std::max(sum.ppe_residual_max, r.ppe_residual);
      if (const auto bad = check_state(step, t); !bad.empty()) {
        sum.status = RunStatus::diverged;
        sum.message = bad;
        break;
      }
      for (std::size_t i = 0; i < particles_.size(); ++i)
        if (particles_.type[i] == ParticleType::fluid)
          sum.max_speed = std::max(sum.max_speed, particles_.velocity[i].norm());
      if (!outlets_.empty()) sum.particles_removed += remove_outflow(particles_, outlets_);
      if (!levels_control_->empty()) {
        for (const LevelAction& a : levels_control_->apply(particles_, t, dt, scene_.rho / n0_)) {
          sum.particles_added += a.added;
          sum.particles_removed += a.removed;
        }
      }
      markers_->observe(particles_, t, dt);
      if (t >= loop.next_probe || t >= t_stop) sample(t);
      if (t >= loop.next_marker * (1.0 - 1e-12) || t >= t_stop) sample_markers(t);
      if (scene_.output_interval > 0 && t >= next_output * (1.0 - 1e-12)) {
        if (t < t_stop) snapshot(step, t);
        next_output += scene_.output_interval;
      }
      progress.update(step, t);
      if (options.stop && *options.stop && t < t_stop) {
        sum.status = RunStatus::interrupted;
        sum.message = "interrupted at step " + std::to_string(step) + ", t = " + std::to_string(t);
        save_checkpoint();
        break;
      }
      if (options.checkpoint_every > 0 && step % options.checkpoint_every == 0) save_checkpoint();
    }
  } catch (const PpeError& e) {
    sum.status = RunStatus::diverged;
    std::ostringstream s;
    s << e.what() << " at step " << step + 1 << ", t = " << t;
    sum.message = s.str();
  }
  progress.update(step, t, true);
  if (sum.status == RunStatus::ok || sum.status == RunStatus::interrupted) snapshot(step, t);
  sum.steps = step;
  sum.time = t;
  sum.timings = stepper_->timings();
  if (sum.steps == 0) sum.dt_min = 0.0;
  sum.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (file) {
    RunMetadata meta;
    meta.scene_text = scene_.text;
    meta.scene_path = scene_.source_path;
    meta.version = seep::version;
    meta.git_commit = seep::git_commit;
    meta.status = to_string(sum.status);
    if (options.restart)
      meta.restarted_from = "step " + std::to_string(options.restart->step) +
                            ", t = " + format_number(options.restart->time);
    meta.message = sum.message;
    meta.steps = static_cast<int>(sum.steps);
    meta.t_end = t;
    meta.wall_seconds = sum.wall_seconds;
    const auto& tm = sum.timings;
    meta.timings = {{"neighbors", tm.neighbors},
                    {"kernel_pairs", tm.kernel_pairs},
                    {"ppe_assembly", tm.ppe_assembly},
                    {"ppe_solve", tm.ppe_solve},
                    {"update", tm.update},
                    {"total", sum.wall_seconds}};
    file->finish(probes, meta, levels_, markers_->series());
  }
  return sum;
}

template <int Dim>
Checkpoint Simulation<Dim>::capture(const LoopState& loop, const RunSummary& sum) const {
  Checkpoint c;
  c.scene_text = scene_.text;
  c.scene_path = scene_.source_path;
  c.git_commit = seep::git_commit;
  c.dim = Dim;
  c.step = loop.step;
  c.time = loop.t;
  c.next_probe = loop.next_probe;
  c.next_marker = loop.next_marker;
  c.next_output = loop.next_output;
  c.max_speed = sum.max_speed;
  c.dt_min = sum.dt_min;
  c.dt_max = sum.dt_max;
  c.ppe_residual_max = sum.ppe_residual_max;
  c.ppe_iterations = sum.ppe_iterations;
  c.particles_added = sum.particles_added;
  c.particles_removed = sum.particles_removed;
  c.particles_at_start = static_cast<std::int64_t>(sum.particles);
  c.fluid_particles_at_start = static_cast<std::int64_t>(sum.fluid_particles);

  const ParticleStore<Dim>& p = particles_;
  auto flat = [](const std::vector<Vec<Dim>>& v) {
    std::vector<double> out(v.size() * Dim);
    for (std::size_t i = 0; i < v.size(); ++i)
      for (int d = 0; d < Dim; ++d)
        out[i * Dim + d] = v[i][d];
    return out;
  };
  c.position = flat(p.position);
  c.velocity = flat(p.velocity);
  c.pressure = p.pressure;
  c.density = p.density;
  c.mass = p.mass;
  c.porosity = p.porosity;
  for (const ParticleType type : p.type)
    c.type.push_back(static_cast<std::int8_t>(type));

  const auto carried = stepper_->carried_state(p.layout);
  c.viscous_previous = flat(carried.viscous_previous);
  c.dt_previous = carried.dt_previous;
  c.stepper_steps = carried.steps;
  for (const PorousCoefficients& k : carried.coefficients)
    c.coefficients.insert(c.coefficients.end(), {k.eps, k.cr, k.a, k.b});
  flatten_levels(carried.ppe, c);
  c.ppe_setup_particles.assign(carried.ppe.setup_particles.begin(),
                               carried.ppe.setup_particles.end());
  c.ppe_setup_same_layout = carried.ppe.same_layout;
  c.ppe_fresh_iterations = carried.ppe.fresh_iterations;
  c.ppe_excess_iterations = carried.ppe.excess_iterations;
  c.zone_start_levels = levels_control_->start_levels();
  c.zone_level_offsets = levels_control_->offsets();
  c.zone_level_trims = levels_control_->trims();

  c.probe_times = probes_.times;
  c.probe_pressure = probes_.pressure;
  c.probe_head = probes_.head;
  c.probe_velocity = probes_.velocity;
  c.level = levels_.level;
  c.level_target = levels_.target;
  c.level_fluid_particles = levels_.fluid_particles;
  const MarkerSeries& m = markers_->series();
  c.marker_times = m.times;
  c.markers_eq14 = m.eq14;
  c.markers_shepard = m.shepard;
  c.marker_averages = markers_->averages();
  c.marker_averages_formed_at = markers_->averages_formed_at();
  return c;
}

template <int Dim>
void Simulation<Dim>::restore(const Checkpoint& c, LoopState& loop, RunSummary& sum) {
  auto refuse = [&](const std::string& what) {
    throw SceneError("checkpoint of " + c.scene_path + " at step " + std::to_string(c.step) + ": " +
                     what);
  };
  if (c.dim != Dim)
    refuse("written by a " + std::to_string(c.dim) + "D run; the scene is " + std::to_string(Dim) +
           "D");
  const std::size_t n = c.pressure.size();
  if (c.position.size() != n * Dim || c.velocity.size() != n * Dim || c.density.size() != n ||
      c.mass.size() != n || c.porosity.size() != n || c.type.size() != n)
    refuse("particle arrays of different lengths");
  if (c.viscous_previous.size() % Dim != 0 || c.coefficients.size() % 4 != 0)
    refuse("stepper state of a wrong length");
  const std::size_t probes = scene_.probes.size(), columns = levels_.names.size();
  if (c.probe_pressure.size() != probes || c.probe_head.size() != probes ||
      c.probe_velocity.size() != probes || c.level.size() != columns ||
      c.level_target.size() != columns)
    refuse("series for " + std::to_string(c.probe_pressure.size()) + " probes and " +
           std::to_string(c.level.size()) + " level columns; the scene has " +
           std::to_string(probes) + " and " + std::to_string(columns));

  auto vectors = [](const std::vector<double>& flat) {
    std::vector<Vec<Dim>> out(flat.size() / Dim);
    for (std::size_t i = 0; i < out.size(); ++i)
      for (int d = 0; d < Dim; ++d)
        out[i][d] = flat[i * Dim + d];
    return out;
  };
  ParticleStore<Dim>& p = particles_;
  p.position = vectors(c.position);
  p.velocity = vectors(c.velocity);
  p.pressure = c.pressure;
  p.density = c.density;
  p.mass = c.mass;
  p.porosity = c.porosity;
  p.type.clear();
  for (const std::int8_t type : c.type) {
    if (type < 0 || type > 2) refuse("particle type " + std::to_string(type));
    p.type.push_back(static_cast<ParticleType>(type));
  }

  typename StabilizedIsph<Dim>::CarriedState carried;
  carried.viscous_previous = vectors(c.viscous_previous);
  carried.dt_previous = c.dt_previous;
  carried.steps = static_cast<long>(c.stepper_steps);
  for (std::size_t i = 0; i + 3 < c.coefficients.size(); i += 4)
    carried.coefficients.push_back(
        {c.coefficients[i], c.coefficients[i + 1], c.coefficients[i + 2], c.coefficients[i + 3]});
  if (!c.ppe_setup_particles.empty()) {
    const bool whole = unflatten_levels(c, carried.ppe) &&
                       std::all_of(c.ppe_setup_particles.begin(), c.ppe_setup_particles.end(),
                                   [&](std::int64_t i) {
                                     return i >= 0 && i < static_cast<std::int64_t>(p.size());
                                   });
    if (!whole) refuse("PPE hierarchy (its sizes or particles)");
    carried.ppe.setup_particles.assign(c.ppe_setup_particles.begin(), c.ppe_setup_particles.end());
    carried.ppe.same_layout = c.ppe_setup_same_layout != 0;
    carried.ppe.fresh_iterations = static_cast<int>(c.ppe_fresh_iterations);
    carried.ppe.excess_iterations = static_cast<int>(c.ppe_excess_iterations);
  }
  try {
    stepper_->restore(std::move(carried), p.layout);
  } catch (const std::invalid_argument& e) { // levels that do not fit together
    refuse(e.what());
  } catch (const std::runtime_error& e) { // a level with a zero diagonal, or not factorisable
    refuse(e.what());
  }
  levels_control_->restore_start_levels(c.zone_start_levels);
  levels_control_->restore_offsets(c.zone_level_offsets);
  levels_control_->restore_trims(c.zone_level_trims);

  probes_.times = c.probe_times;
  probes_.pressure = c.probe_pressure;
  probes_.head = c.probe_head;
  probes_.velocity = c.probe_velocity;
  levels_.level = c.level;
  levels_.target = c.level_target;
  levels_.fluid_particles = c.level_fluid_particles;
  markers_->restore_samples(c.marker_times, c.markers_eq14, c.markers_shepard);
  markers_->restore_averages(c.marker_averages, c.marker_averages_formed_at);

  loop.t = c.time;
  loop.step = static_cast<long>(c.step);
  loop.next_probe = c.next_probe;
  loop.next_marker = c.next_marker;
  loop.next_output = c.next_output;
  sum.max_speed = c.max_speed;
  sum.dt_min = c.dt_min;
  sum.dt_max = c.dt_max;
  sum.ppe_residual_max = c.ppe_residual_max;
  sum.ppe_iterations = static_cast<long>(c.ppe_iterations);
  sum.particles_added = static_cast<long>(c.particles_added);
  sum.particles_removed = static_cast<long>(c.particles_removed);
  sum.particles = static_cast<std::size_t>(c.particles_at_start);
  sum.fluid_particles = static_cast<std::size_t>(c.fluid_particles_at_start);
}

RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  if (scene.dim == 2) return Simulation<2>(scene).run(options);
  if (scene.dim == 3) return Simulation<3>(scene).run(options);
  throw SceneError(scene.source_path + ": scene.dimension = " + std::to_string(scene.dim) +
                   ": must be 2 or 3");
}

template class Simulation<2>;
template class Simulation<3>;

} // namespace seep
