// The stabilized ISPH step of Asai et al. (2012): predictor, pressure Poisson equation with the
// relaxed density-invariance source (alpha), corrector, move. docs/method.md states every term.
#pragma once

#include "seep/free_surface_detection.hpp"
#include "seep/kernels.hpp"
#include "seep/lattice_remeshing.hpp"
#include "seep/near_surface_density.hpp"
#include "seep/neighbor_search.hpp"
#include "seep/outlet_buffer.hpp"
#include "seep/particle_shifting.hpp"
#include "seep/particles.hpp"
#include "seep/porous_media.hpp"
#include "seep/ppe_solvers.hpp"
#include "seep/pressure_gradient.hpp"
#include "seep/scene_choices.hpp"
#include "seep/sph_operators.hpp"
#include "seep/surface_pressure.hpp"
#include "seep/tension_rule.hpp"
#include "seep/wall_contact.hpp"
#include "seep/wall_pressure.hpp"

#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace seep {

template <int Dim> struct IsphSettings {
  double rho0 = 1000.0;
  double nu = 1e-6;           // physics.nu: between water particles and against walls
  double artificial_nu = 0.0; // nu_a = C h U: between water particles only
  Vec<Dim> gravity = Vec<Dim>::Zero();
  double alpha = 0.01; // density-invariance relaxation
  // > 0: the alpha term's 1/dt^2 becomes 1/(dt dt_n), dt_n this nominal step: the density error
  // relaxes at one rate in time, and the term's pressure grows as 1/dt, not 1/dt^2, when a fast
  // particle shortens the step. 0: the step's own (Asai et al.'s 1/dt^2).
  double density_relaxation_dt = 0.0;
  double beta = 0.95; // free surface: n_i / n_0 < beta
  // Free-surface test (free_surface_detection.hpp): the number density (n_i / n_0 < beta, the
  // paper's), the divergence of position below surface_divergence (Lee et al. 2008; Lind et al.
  // 2012: 1.5 of 2 in 2D), or Marrone et al.'s (2010) eigenvalue and scan-region test.
  // lattice_divergence is a full lattice's div r (1.98 for the cubic spline at h = 1.2 dx, 2D).
  using SurfaceDetection = seep::SurfaceDetection;
  SurfaceDetection surface_detection = SurfaceDetection::number_density;
  double surface_divergence = 1.5;
  double lattice_divergence = Dim;
  WallFaces<Dim> wall_faces;          // the domain's walled faces (the position-divergence test)
  double surface_min_neighbors = 0.0; // ... or fewer neighbors in the support than this
  double dx = 0.01;
  double n0 = 1.0; // lattice number density
  // grad P in the corrector (pressure_gradient.hpp): the difference form with the kernel-
  // gradient correction (exact for linear fields), the paper's symmetric form (eq. 12:
  // conserves momentum, and a positive pressure repels particles from each other), or the
  // plain difference form.
  using PressureGradientForm = seep::PressureGradientForm;
  PressureGradientForm pressure_gradient = PressureGradientForm::corrected;
  bool smagorinsky = false;
  double smagorinsky_cs = 0.12;
  // Particle shifting after the move (particle_shifting.hpp): none, or Fickian (Lind et al.
  // 2012; the surface band along the surface only).
  using ShiftingRule = seep::ShiftingRule;
  ShiftingRule shifting = ShiftingRule::none;
  double shifting_coefficient = 0.5; // D = coefficient * h^2
  // The shifted particle's velocity: kept, or Taylor-expanded to its new position.
  using ShiftedVelocity = seep::ShiftedVelocity;
  ShiftedVelocity shifting_velocity = ShiftedVelocity::kept;
  bool implicit_drag = true;   // drag at the new velocity (stable for any a dt)
  bool alpha_at_jumps = false; // density term also where the support crosses an eps jump
  // Density term on water with a free-surface particle in its support (near_surface_density.hpp):
  // none, only where the water is denser than its target (a cut-off support reads low, so an
  // excess is real), or both ways (the paper's literal form).
  using NearSurface = seep::NearSurface;
  NearSurface alpha_near_surface = NearSurface::off;
  // Wall and dummy particles' pressure (wall_pressure.hpp): PPE unknowns whose rows carry the
  // projection's flux condition (flux_rows), or the water's own pressure mirrored onto them,
  // P_w = P_i + rho g.(x_w - x_i) as seen from each water particle i (mirrored: dP/dn = rho
  // g.n; the no-penetration enters the water rows' divergence with the wall at rest;
  // docs/method.md, section 4).
  using WallPressureModel = seep::WallPressureModel;
  WallPressureModel wall_pressure = WallPressureModel::flux_rows;
  // Water closer to a wall than the first lattice row loses its velocity into the wall
  // (WallContact), or nothing is done (none: the projection alone holds it off).
  using WallContactRule = seep::WallContactRule;
  WallContactRule wall_contact = WallContactRule::none;
  // Negative pressures kept (allowed), or set to 0 after each solve (clamped: no tension;
  // tension_rule.hpp).
  using NegativePressure = seep::NegativePressure;
  NegativePressure negative_pressure = NegativePressure::allowed;
  // Wall rows' flux along the domain face's normal only (FluxRowWallPressure; solid bodies,
  // corners: r_ij).
  bool normal_wall_flux = false;
  bool project_at_predicted = false; // PPE and corrector at x* = x + dt v*/eps, not at x
  bool corrected_divergence = false; // PPE source div v* with the kernel-gradient correction
  double laplacian_scale = 1.0;      // on the Morris weights: 1 / m2 removes the lattice floor
  // Share theta of the last pressure carried into the predictor, v* -= theta dt k grad P^n / rho,
  // the PPE then solving for the increment: 0 is the paper's (first order in time: the force
  // acts at the step's end), 1/2 puts it at the middle of the step (docs/method.md, section 5).
  double pressure_theta = 0.0;
  // Second order in time (docs/method.md, section 5): body force and viscous term at the
  // step's middle, the move with (v^n + v^(n+1))/2; with pressure_theta = 1/2. Else the paper's
  // forward steps (forces at n, move with v^(n+1)): first order.
  bool midpoint_time = false;
  // Porous regions: particles move with v_D at n_0, each a fixed total volume (false, the
  // scene default), or with the pore velocity v_D/eps at number density eps_W n_0 (true;
  // docs/method.md, section 10).
  bool pore_velocity_advection = false;
  // Free-surface Dirichlet value (surface_pressure.hpp): 0 (the paper's), or rho (-g.n) s/2,
  // the hydrostatic pressure over the half spacing s/2 between a surface particle and the
  // water's edge (docs/method.md, section 3).
  using SurfacePressureCondition = seep::SurfacePressureCondition;
  SurfacePressureCondition surface_pressure = SurfacePressureCondition::zero;
  // Outlets (outlet_buffer.hpp): buffers under drained faces, Dirichlet water that moves with
  // the water above the face.
  std::vector<OutletBox<Dim>> outlets; // Simulation removes the water leaving their bottoms
};

/// Seconds spent in each part of the step, accumulated over the run.
struct StepTimings {
  double neighbors = 0, kernel_pairs = 0, ppe_assembly = 0, ppe_solve = 0, update = 0;
  double total() const { return neighbors + kernel_pairs + ppe_assembly + ppe_solve + update; }
};

struct StepReport {
  int ppe_unknowns = 0;
  int ppe_iterations = 0;
  double ppe_residual = 0.0;
  bool ppe_setup = false; // the PPE's preconditioner was set up in this step
  int surface_particles = 0;
};

template <int Dim> class StabilizedIsph {
public:
  StabilizedIsph(IsphSettings<Dim> settings, Kernel<Dim> kernel, PeriodicBox<Dim> box,
                 std::unique_ptr<PpeSolver> solver, PorosityField<Dim> porosity)
      : s_(settings), kernel_(kernel),
        search_(kernel.support() * (settings.pore_velocity_advection
                                        ? std::pow(porosity.min_porosity(), -1.0 / Dim)
                                        : 1.0),
                box),
        solver_(std::move(solver)), porosity_(std::move(porosity)),
        eta2_(0.01 * kernel.h() * kernel.h()), mirror_(settings.wall_faces, kernel.support(), box),
        outlets_(settings.outlets, kernel.support()) {
    if (settings.wall_contact == IsphSettings<Dim>::WallContactRule::no_penetration)
      contact_.emplace(settings.dx);
    using Test = typename IsphSettings<Dim>::SurfaceDetection;
    switch (settings.surface_detection) {
    case Test::number_density:
      surface_test_ = std::make_unique<NumberDensityTest<Dim>>(settings.beta);
      break;
    case Test::position_divergence:
      surface_test_ =
          std::make_unique<PositionDivergenceTest<Dim>>(settings.surface_divergence, mirror_);
      break;
    case Test::scan_region:
      surface_test_ = std::make_unique<ScanRegionTest<Dim>>(settings.lattice_divergence);
      break;
    }
    if (settings.surface_pressure == IsphSettings<Dim>::SurfacePressureCondition::half_spacing)
      surface_condition_ = std::make_unique<HalfSpacingSurfacePressure<Dim>>();
    else
      surface_condition_ = std::make_unique<ZeroSurfacePressure<Dim>>();
    using NearSurface = typename IsphSettings<Dim>::NearSurface;
    if (settings.alpha_near_surface == NearSurface::on)
      near_surface_ = std::make_unique<FullDensityTermNearSurface>();
    else if (settings.alpha_near_surface == NearSurface::compression)
      near_surface_ = std::make_unique<CompressionNearSurface>();
    else
      near_surface_ = std::make_unique<NoDensityTermNearSurface>();
    if (settings.negative_pressure == IsphSettings<Dim>::NegativePressure::clamped)
      tension_ = std::make_unique<ClampTension<Dim>>();
    else
      tension_ = std::make_unique<AllowTension<Dim>>();
    Vec<Dim> g_static = settings.gravity; // along the non-periodic directions: hydrostatic
    for (int d = 0; d < Dim; ++d)
      if (search_.box().periodic[d]) g_static[d] = 0.0;
    if (settings.wall_pressure == IsphSettings<Dim>::WallPressureModel::mirrored)
      walls_ = std::make_unique<MirroredWallPressure<Dim>>(settings.rho0, g_static);
    else
      walls_ = std::make_unique<FluxRowWallPressure<Dim>>(search_.box(), settings.normal_wall_flux);
    using Form = typename IsphSettings<Dim>::PressureGradientForm;
    if (settings.pressure_gradient == Form::symmetric)
      gradient_ = std::make_unique<SymmetricGradient<Dim>>();
    else if (settings.pressure_gradient == Form::difference)
      gradient_ = std::make_unique<DifferenceGradient<Dim>>();
    else
      gradient_ = std::make_unique<CorrectedGradient<Dim>>();
    if (settings.shifting == IsphSettings<Dim>::ShiftingRule::fickian)
      shifting_ = std::make_unique<FickianShifting<Dim>>(settings.shifting_coefficient,
                                                         settings.shifting_velocity);
    else
      shifting_ = std::make_unique<NoShifting<Dim>>();
  }

  /// Neighbors, pair kernel data, densities and free-surface flags at the current positions.
  /// step() calls it first; callers may call it to inspect the state before the first step.
  void update_geometry(ParticleStore<Dim>& p) {
    auto t0 = clock::now();
    const std::size_t n = p.size();
    coef_.assign(n, PorousCoefficients{});
    eps_w_.assign(n, 1.0);
    target_.assign(n, 1.0);
    lattice_.assign(n, 1.0);
    const bool pore = s_.pore_velocity_advection;
    if (!porosity_.empty()) {
#pragma omp parallel for schedule(static, kParticleChunk)
      for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i)
        if (p.type[i] == ParticleType::fluid) {
          coef_[i] = porosity_.coefficients(p.position[i]);
          eps_w_[i] = porosity_.averaged(p.position[i]);
          if (pore) {
            target_[i] = porosity_.density_target(p.position[i]);
            lattice_[i] = eps_w_[i];
          }
        }
    }
    list_ = {}; // the old lists freed before the new are built (they were the run's peak)
    list_ = search_.build(p.position);
    if (!porosity_.empty() && pore) {
      // Pore water is eps times sparser (spacing dx eps^(-1/dim)); h_i = h eps_W^(-1/dim) keeps
      // h/spacing, and so the neighbor count and the operators' accuracy, as in open water.
      h_.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        h_[i] = kernel_.h() * std::pow(lattice_[i], -1.0 / Dim);
      list_ = filter_neighbors(list_, [&](std::int64_t i, std::int64_t j) {
        const double reach = h_[i] + h_[j]; // 2 h_ij
        return search_.box().separation(p.position[i], p.position[j]).squaredNorm() < reach * reach;
      });
    }
    auto t1 = clock::now();
    // n_i = W(0) + sum over water of W_ij + eps_W,i * sum over boundary of W(r_ij, h_i): the
    // wall lattice (density n_0) stands in for missing water at the pore-water density eps_W n_0.
    // Summed in the pairs' own pass, from their distances.
    n_.resize(n);
    neighbors_.resize(n);
    auto density = [&](std::int64_t i, std::span<const double> d) {
      const double hi = h_.empty() ? kernel_.h() : h_[i];
      double water = kernel_.value(0.0, hi), wall = 0.0;
      int count = 0;
      const std::int64_t begin = list_.begin(i);
      for (std::int64_t k = begin; k < list_.end(i); ++k) {
        const double distance = d[static_cast<std::size_t>(k - begin)];
        if (p.type[list_.index[k]] == ParticleType::fluid) {
          const double w = pairs_.w_at(i, k, distance);
          water += w;
          count += w > 0;
        } else {
          // The wall stands in for water at i's own resolution: kernel at h_i, not h_ij.
          const double w = kernel_.value(distance, hi);
          wall += w;
          count += w > 0;
        }
      }
      n_[i] = water + target_[i] * wall;
      neighbors_[i] = count;
    };
    pairs_.compute(list_, p.position, search_.box(), kernel_, h_, density);
    // A particle is at a porosity jump when the kernel-averaged porosities of its water
    // neighbors differ: there two particle lattices meet and n_i is no measure of compression.
    // (With Darcy-velocity advection one lattice spans the jump: no such band.)
    at_jump_.assign(n, 0);
    if (!porosity_.empty() && pore) {
#pragma omp parallel for schedule(static, kParticleChunk)
      for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
        if (p.type[i] != ParticleType::fluid) continue;
        double lo = eps_w_[i], hi = eps_w_[i];
        for (std::int64_t k = list_.begin(i); k < list_.end(i); ++k) {
          const auto j = list_.index[k];
          if (p.type[j] != ParticleType::fluid) continue;
          lo = std::min(lo, eps_w_[j]);
          hi = std::max(hi, eps_w_[j]);
        }
        at_jump_[i] = hi - lo > 1e-9;
      }
    }
    volume_.resize(n);
    surface_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      p.density[i] = p.mass[i] * n_[i]; // <rho_bar_i>, pore water per total volume
      p.porosity[i] = coef_[i].eps;
      const bool fluid = p.type[i] == ParticleType::fluid;
      // Boundary particles keep their lattice volume: their own support is cut off outside.
      volume_[i] = fluid ? p.mass[i] / p.density[i] : 1.0 / s_.n0;
    }
    surface_test_->detect({p, list_, pairs_, n_, target_, lattice_, s_.n0, kernel_}, surface_);
    // A clump of two or three particles has n_i / n_0 ~ 1 from their own W(0): the neighbor
    // count tells it from water (docs/method.md, section 3).
    for (std::size_t i = 0; i < n; ++i)
      if (p.type[i] == ParticleType::fluid && neighbors_[i] < s_.surface_min_neighbors)
        surface_[i] = 1;
    outlets_.update(p, surface_);
    // grad C_i = sum_j V0_j grad W_ij on water, the walls' faces mirrored as in the surface
    // test (a wall counts as filled only where it stands in for water: at a water line on a
    // wall the normal points up, not off the wall): the surface normal of the half-spacing
    // surface pressure and the shifting's direction, both at this geometry. V0_j is the lattice
    // volume 1 / (eps_W n_0), not m_j / rho_j: the summation density of the two rows under a
    // free surface reads low (their support is cut off), and with their larger volumes grad C
    // pointed into the water at the rows beneath, so the shifting moved a still lattice
    // (0.64 m/s at H/20 in 6 s; verification/free_surface).
    grad_c_.clear();
    if (surface_condition_->needs_normal() || shifting_->needs_grad_c()) {
      grad_c_.assign(n, Vec<Dim>::Zero());
#pragma omp parallel for schedule(static, kParticleChunk)
      for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i)
        if (p.type[i] == ParticleType::fluid)
          mirror_.visit(
              p, list_, i,
              [&](std::int64_t k) {
                grad_c_[i] += pairs_.grad_w(i, k) / (lattice_[list_.index[k]] * s_.n0);
              },
              [&](std::int64_t j, const Vec<Dim>& r, double d) {
                grad_c_[i] += r * (kernel_.derivative(d) / (d * lattice_[j] * s_.n0));
              });
    }
    timings_.neighbors += seconds(t0, t1);
    timings_.kernel_pairs += seconds(t1, clock::now());
  }

  /// One step: the geometry at x^n, then the named stages below (docs/method.md, section 5).
  StepReport step(ParticleStore<Dim>& p, double dt) {
    update_geometry(p);
    auto t0 = clock::now();
    predict(p, dt);
    timings_.update += seconds(t0, clock::now());
    if (s_.project_at_predicted) move_to_predicted(p, dt);
    StepReport report;
    solve_pressure(p, dt, report);
    auto t3 = clock::now();
    apply_tension_rule(p, report);
    outlets_.restore(p, increment_, surface_pressure_);
    correct(p, dt);
    outlets_.carry_velocity(p);
    move(p, dt);
    timings_.update += seconds(t3, clock::now());
    return report;
  }

  /// Puts the fluid particles back on `lattice` (one site per fluid particle) every `interval`
  /// steps (LatticeRemesher): for flows that fill a periodic box.
  void enable_remeshing(std::vector<Vec<Dim>> lattice, int interval) {
    remesher_.emplace(std::move(lattice), kernel_, search_.box());
    remesh_interval_ = interval;
  }

  /// A body force per unit mass, f(x), added to gravity in the predictor of the next steps
  /// (a manufactured solution's forcing); empty: gravity only.
  void set_body_force(std::function<Vec<Dim>(const Vec<Dim>&)> f) {
    body_force_ = std::move(f);
  }

  const NeighborList& neighbors() const {
    return list_;
  }
  const std::vector<std::uint8_t>& free_surface() const {
    return surface_;
  }
  const std::vector<double>& number_densities() const {
    return n_;
  }
  const StepTimings& timings() const {
    return timings_;
  }
  const Kernel<Dim>& kernel() const {
    return kernel_;
  }
  const PeriodicBox<Dim>& box() const {
    return search_.box();
  }
  const IsphSettings<Dim>& settings() const {
    return s_;
  }
  /// Unified-equation coefficients of each particle at the last geometry update.
  const std::vector<PorousCoefficients>& coefficients() const {
    return coef_;
  }
  /// Kernel-averaged porosity of each particle (the density target), last geometry update.
  const std::vector<double>& averaged_porosity() const {
    return eps_w_;
  }
  /// Density target n_i / n_0 of each particle (eps_W, calibrated near porosity jumps).
  const std::vector<double>& density_target() const {
    return target_;
  }

  /// Calibrates the density target near porosity jumps to the current (initial) arrangement,
  /// so that still water starts in equilibrium (PorosityField::calibrate); leaves the geometry
  /// updated.
  void calibrate_density(ParticleStore<Dim>& p) {
    update_geometry(p);
    if (porosity_.empty() || !s_.pore_velocity_advection) return;
    const std::size_t n = p.size();
    std::vector<double> ratio(n, 1.0);
    std::vector<std::uint8_t> use(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (p.type[i] != ParticleType::fluid || surface_[i]) continue;
      bool near_surface = false;
      for (std::int64_t k = list_.begin(i); k < list_.end(i); ++k)
        near_surface = near_surface || surface_[list_.index[k]];
      use[i] = !near_surface;
      ratio[i] = n_[i] / (eps_w_[i] * s_.n0);
    }
    porosity_.calibrate(p.position, ratio, use, kernel_);
    update_geometry(p);
  }
  const SparseMatrix& ppe_matrix() const {
    return A_;
  }

  /// What one step hands to the next beside the particles, for checkpoints: the midpoint
  /// scheme's last viscous term and dt, the remeshing count, the porous coefficients of the
  /// last geometry update (read by the explicit-drag dt limit before the next step), and the
  /// PPE backend's carried state. `layout`: the particles' numbering (ParticleStore::layout).
  struct CarriedState {
    std::vector<Vec<Dim>> viscous_previous;
    double dt_previous = 0.0;
    long steps = 0;
    std::vector<PorousCoefficients> coefficients;
    PpeCarriedState ppe;
  };
  CarriedState carried_state(std::uint64_t layout) const {
    return {visc_prev_, dt_prev_, steps_, coef_, solver_->carried_state(layout)};
  }
  void restore(CarriedState state, std::uint64_t layout) {
    visc_prev_ = std::move(state.viscous_previous);
    dt_prev_ = state.dt_previous;
    steps_ = state.steps;
    coef_ = std::move(state.coefficients);
    solver_->restore(state.ppe, layout);
  }

private:
  using clock = std::chrono::steady_clock;
  static double seconds(clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  }

  // 1. Predictor for the Darcy velocity v* and the corrector's factor k (docs/method.md,
  // section 5), and the move's pore-velocity divisor.
  void predict(ParticleStore<Dim>& p, double dt) {
    const std::size_t n = p.size();
    // v* (docs/method.md, section 5):
    //    v* = v + dt (eps/Cr) [g/eps + nu_E lap v - a v* - b |v| v*],  nu_E = nu / eps,
    //    drag implicit (divide by 1 + D, D = dt (eps/Cr)(a + b|v|)) or explicit (at v).
    //    Boundary particles are fixed (v = 0).
    std::vector<double> nu(n, s_.nu);
    if (s_.smagorinsky) {
      const auto L = gradient_correction(list_, pairs_, volume_);
      const auto nu_t =
          smagorinsky_viscosity(list_, pairs_, volume_, std::span<const Vec<Dim>>(p.velocity), L,
                                s_.smagorinsky_cs * s_.dx);
      for (std::size_t i = 0; i < n; ++i)
        if (p.type[i] == ParticleType::fluid) nu[i] += nu_t[i];
    }
    vstar_.assign(n, Vec<Dim>::Zero());
    k_.assign(n, 1.0);
    const bool midpoint = s_.midpoint_time;
    const double theta = s_.pressure_theta;
    if (midpoint) velocity_old_ = p.velocity;
    if (theta > 0.0) correction_ = gradient_correction(list_, pairs_, volume_);
    const std::span<const double> P_old(p.pressure);
    auto viscous = [&](std::int64_t i) {
      const std::vector<Vec<Dim>>& v = p.velocity;
      Vec<Dim> visc = Vec<Dim>::Zero();
      for (std::int64_t k = list_.begin(i); k < list_.end(i); ++k) {
        const auto j = list_.index[k];
        // The artificial part damps the water's own particle-scale modes; against a wall it
        // would be a friction nu_a / nu times the water's (310 in the porous dam break at
        // 5 mm; docs/method.md, section 14).
        const double nu_ij =
            0.5 * (nu[i] + nu[j]) + (p.type[j] == ParticleType::fluid ? s_.artificial_nu : 0.0);
        visc -= volume_[j] * nu_ij * s_.laplacian_scale * laplacian_weight(pairs_, i, k, eta2_) *
                (v[i] - v[j]);
      }
      return visc;
    };
    // Midpoint scheme: the viscous force at t^(n+1/2), extrapolated along each particle's path
    // from this step's and the last step's (Adams-Bashforth 2 for variable steps); Lagrangian,
    // so no new geometry. Forward (this step's) where there is no last one.
    const bool extrapolate = midpoint && visc_prev_.size() == n && dt_prev_ > 0.0;
    if (midpoint) visc_now_.assign(n, Vec<Dim>::Zero()); // the next step's last one
    const GradientState<Dim> state = gradient_state(p);
    // One pass: the body force, theta grad P^n and the viscous term of particle i, formed
    // together, need no per-particle arrays between two passes (48 bytes a particle in 3D).
#pragma omp parallel for schedule(static, kParticleChunk)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
      if (p.type[i] != ParticleType::fluid) continue;
      // Body force: at x^n, or (midpoint scheme) at the step's middle, x^n + dt v^n / 2.
      Vec<Dim> force = s_.gravity;
      if (body_force_) {
        Vec<Dim> x = p.position[i];
        if (midpoint) {
          x += 0.5 * dt * p.velocity[i] / (s_.pore_velocity_advection ? coef_[i].eps : 1.0);
          search_.box().wrap(x);
        }
        force += body_force_(x);
      }
      const Vec<Dim> grad_p_old =
          theta > 0.0 ? predictor_gradient_.at(state, i, P_old, 1.0) : Vec<Dim>::Zero();
      const Vec<Dim> visc_n = viscous(i);
      if (midpoint) visc_now_[i] = visc_n;
      const Vec<Dim> visc =
          extrapolate ? Vec<Dim>(visc_n + 0.5 * dt / dt_prev_ * (visc_n - visc_prev_[i])) : visc_n;
      const auto& c = coef_[i];
      const Vec<Dim>& v = p.velocity[i];
      const double drag = (c.eps / c.cr) * (c.a + c.b * v.norm());
      const Vec<Dim> accel = (force + visc) / c.cr; // (eps/Cr)(g/eps + (nu/eps) lap v)
      double d = 0.0;
      if (s_.implicit_drag) {
        d = dt * drag;
        vstar_[i] = (v + dt * accel) / (1.0 + d);
      } else {
        vstar_[i] = v + dt * (accel - drag * v);
      }
      // The corrector's pressure term carries the same factor: v = v* - dt k grad P / rho.
      k_[i] = 1.0 / (c.cr * (1.0 + d));
      vstar_[i] -= theta * dt * k_[i] / s_.rho0 * grad_p_old;
    }
    if (midpoint) {
      visc_prev_.swap(visc_now_);
      dt_prev_ = dt;
    }
    // Pore-velocity divisor of the move, from the porosity at x^n (1: Darcy-velocity advection).
    move_eps_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      move_eps_[i] = s_.pore_velocity_advection ? coef_[i].eps : 1.0;
  }

  // Projection at the predicted positions: the corrected velocity is made divergence-free
  // where the particles will be, not where they were, so the pressure acts in the step whose
  // motion calls for it (one step late otherwise: an O(dt) error in a vortex).
  void move_to_predicted(ParticleStore<Dim>& p, double dt) {
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (p.type[i] != ParticleType::fluid) continue;
      p.position[i] += dt * vstar_[i] / move_eps_[i];
      search_.box().wrap(p.position[i]);
    }
    update_geometry(p);
  }

  // 2. The pressure Poisson equation, assembled and solved; P^(n+1) and the increment dP.
  void solve_pressure(ParticleStore<Dim>& p, double dt, StepReport& report) {
    const std::size_t n = p.size();
    const double theta = s_.pressure_theta;
    auto t1 = clock::now();
    if (gradient_->needs_correction() || s_.corrected_divergence)
      correction_ = gradient_correction(list_, pairs_, volume_);
    assemble_ppe(p, dt, report);
    auto t2 = clock::now();
    timings_.ppe_assembly += seconds(t1, t2);
    // Warm start: the increment is about (1 - theta) P^n.
    Eigen::VectorXd x(unknown_particle_.size());
    for (std::size_t u = 0; u < unknown_particle_.size(); ++u)
      x[u] = (1.0 - theta) * p.pressure[unknown_particle_[u]] - hydro_[unknown_particle_[u]];
    if (x.size() > 0) {
      const auto r = solver_->solve(A_, b_, x, PpeRows{unknown_particle_, p.layout});
      report.ppe_iterations = r.iterations;
      report.ppe_residual = r.residual;
      report.ppe_setup = r.setup;
    }
    auto t3 = clock::now();
    timings_.ppe_solve += seconds(t2, t3);
    // The increment dP: solved on the unknowns, Dirichlet P_s - theta P^n on the surface (so
    // that P^(n+1) = theta P^n + dP = P_s there). With theta = 0, dP is P^(n+1).
    increment_.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      if (surface_[i]) increment_[i] = surface_pressure_[i] - theta * p.pressure[i];
    for (std::size_t u = 0; u < unknown_particle_.size(); ++u)
      increment_[unknown_particle_[u]] = x[u] + hydro_[unknown_particle_[u]];
    for (std::size_t i = 0; i < n; ++i)
      p.pressure[i] = unknown_of_[i] >= 0 ? theta * p.pressure[i] + increment_[i]
                                          : (surface_[i] ? surface_pressure_[i] : 0.0);
  }

  // The tension rule (tension_rule.hpp) on P^(n+1) and dP.
  void apply_tension_rule(ParticleStore<Dim>& p, const StepReport& report) {
    tension_->apply(p, increment_, report.surface_particles > 0);
  }

  // 3. Corrector: v = v* - dt k grad(dP) / rho (pressure_gradient.hpp), then the wall contact.
  // The wall model (wall_pressure.hpp) first sets the boundary particles' P and dP.
  void correct(ParticleStore<Dim>& p, double dt) {
    const std::size_t n = p.size();
    const double theta = s_.pressure_theta;
    const std::span<const double> P(increment_);
    walls_->set_boundary_pressures(p, increment_, list_, pairs_, theta);
    const GradientState<Dim> state = gradient_state(p);
#pragma omp parallel for schedule(static, kParticleChunk)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
      if (p.type[i] != ParticleType::fluid) continue;
      const Vec<Dim> grad_p = gradient_->at(state, i, P, 1.0 - theta);
      p.velocity[i] = vstar_[i] - dt * k_[i] / s_.rho0 * grad_p;
    }
    if (contact_) {
      contact_->find_contacts(p, list_, pairs_);
      contact_->remove_inward(p.velocity);
    }
  }

  // 4. Shifting (particle_shifting.hpp) and the move (x^(n+1) = x^n + dt v / eps), then the
  // remeshing.
  void move(ParticleStore<Dim>& p, double dt) {
    const std::size_t n = p.size();
    shifting_->shift(p, {list_, pairs_, volume_, surface_, grad_c_, n_, lattice_, s_.n0, s_.dx,
                         kernel_.h(), contact_ ? &*contact_ : nullptr});
    for (std::size_t i = 0; i < n; ++i) {
      if (p.type[i] != ParticleType::fluid) continue;
      // Pore velocity v_D / eps; at x* already moved by v*.
      const Vec<Dim> v_move =
          s_.midpoint_time ? Vec<Dim>(0.5 * (velocity_old_[i] + p.velocity[i])) : p.velocity[i];
      const Vec<Dim> v = s_.project_at_predicted ? Vec<Dim>(v_move - vstar_[i]) : v_move;
      p.position[i] += dt * v / move_eps_[i];
      search_.box().wrap(p.position[i]);
    }
    if (remesher_ && ++steps_ % remesh_interval_ == 0) remesher_->remesh(p, &visc_prev_);
  }

  // Unknowns: non-surface fluid particles, and (FluxRowWallPressure) boundary particles with a
  // fluid neighbor. Rows discretise div(k grad P) with k = 1/(Cr (1 + D)) the corrector's
  // factor; pair weights c_ij = V_ij k_ij w_ij (w_ij the Morris weight) are symmetric: V_ij the
  // mean target volume 1/(eps_W n_0) of the pair (1/n_0 for wall pairs), k_ij the harmonic mean
  // (k of the water particle for wall pairs). In open water c_ij = w_ij / n_0.
  //   fluid i:    sum_j c_ij (P'_i - P'_j)
  //                 = -[rho/dt div v*'_i + alpha (eps_W,i rho - <rho_bar_i>)/dt^2]
  //               over fluid and boundary unknowns j (surface neighbors: P'_j known);
  //   boundary i: sum_j c_ij (P'_i - P'_j) = the wall model's source (WallPressure::row_source)
  //               over fluid neighbors j.
  // No boundary-boundary couplings, so A is a weighted graph Laplacian plus Dirichlet terms:
  // symmetric positive definite whenever each connected part touches the free surface.
  void assemble_ppe(const ParticleStore<Dim>& p, double dt, StepReport& report) {
    const std::size_t n = p.size();
    unknown_of_.assign(n, -1);
    unknown_particle_.clear();
    auto is_fluid = [&](std::size_t i) { return p.type[i] == ParticleType::fluid; };
    const bool wall_unknowns = walls_->boundary_unknowns();
    for (std::size_t i = 0; i < n; ++i) {
      bool unknown = false;
      if (is_fluid(i))
        unknown = !surface_[i];
      else if (wall_unknowns)
        for (std::int64_t k = list_.begin(i); k < list_.end(i) && !unknown; ++k)
          unknown = is_fluid(list_.index[k]);
      if (unknown) {
        unknown_of_[i] = static_cast<int>(unknown_particle_.size());
        unknown_particle_.push_back(static_cast<std::int32_t>(i));
      }
      report.surface_particles += surface_[i];
    }
    const auto nu = static_cast<int>(unknown_particle_.size());
    report.ppe_unknowns = nu;

    // The PPE is solved for P' = P - rho g_s . x, g_s the gravity along non-periodic
    // directions, with the source from v*' = v* - dt k g_s: the same corrector, but gravity
    // enters as the Dirichlet value P' = -rho g_s . x at the surface instead of as div(k g)
    // in the source, whose discretisation differs from that of div(k grad P) where k jumps
    // (porosity), which drove spurious flow at a mound's face in still water.
    // With theta > 0 the predictor's theta grad P^n carries theta of the hydrostatic part, the
    // increment the rest: g_s scaled by 1 - theta.
    Vec<Dim> g_s = (1.0 - s_.pressure_theta) * s_.gravity;
    for (int d = 0; d < Dim; ++d)
      if (search_.box().periodic[d]) g_s[d] = 0.0;
    hydro_.resize(n);
    vdyn_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      hydro_[i] = s_.rho0 * g_s.dot(p.position[i]);
      vdyn_[i] = is_fluid(i) ? Vec<Dim>(vstar_[i] - dt * k_[i] * g_s) : vstar_[i];
    }
    surface_condition_->compute(
        {surface_, n_, target_, lattice_, grad_c_, s_.n0, s_.dx, s_.rho0, s_.gravity},
        surface_pressure_);
    outlets_.set_pressure(p, surface_pressure_);
    const double v0 = 1.0 / s_.n0;
    const std::span<const Vec<Dim>> vstar(vdyn_);
    auto pair_weight = [&](std::int64_t i, std::int64_t j, double w) {
      if (!is_fluid(i) || !is_fluid(j)) return v0 * w * (is_fluid(i) ? k_[i] : k_[j]);
      const double volume = 0.5 * v0 * (1.0 / lattice_[i] + 1.0 / lattice_[j]);
      return volume * w * 2.0 * k_[i] * k_[j] / (k_[i] + k_[j]);
    };
    const bool wall_divergence = walls_->divergence_counts_walls();
    const bool reads_surface = near_surface_->reads_surface();
    const WallRow<Dim> wall_row{p,       list_, pairs_, vstar, eta2_, s_.laplacian_scale,
                                s_.rho0, dt,    v0};
    // Which neighbors of particle i enter its row: water rows couple to the wall unknowns;
    // where there are none (mirrored walls, P'_w = P'_i) the pair adds nothing to the
    // Laplacian of P'.
    auto couples = [&](std::int64_t i, std::int32_t j) {
      return is_fluid(j) || (is_fluid(i) && wall_unknowns);
    };
    // Row u's entries go straight into A's arrays, to a slice as long as its unknown
    // neighbors and itself (row_start_, counted first), so the rows fill in parallel with no
    // allocation per row (a vector per row, grown entry by entry, was 40% of the assembly at
    // 40k unknowns), no second copy of the matrix (a buffer was 0.3 KiB per particle of peak
    // memory) and, unless repeated columns are summed, no compaction after (a serial move of
    // the whole matrix, 1 ms a step in the 40k dam break).
    row_start_.resize(static_cast<std::size_t>(nu) + 1);
    row_start_[0] = 0;
#pragma omp parallel for schedule(static, kParticleChunk)
    for (int u = 0; u < nu; ++u) {
      const std::int64_t i = unknown_particle_[u];
      std::int64_t length = 1;
      for (std::int64_t k = list_.begin(i); k < list_.end(i); ++k) {
        const auto j = list_.index[k];
        length += couples(i, j) && unknown_of_[j] >= 0;
      }
      row_start_[u + 1] = length;
    }
    for (int u = 0; u < nu; ++u)
      row_start_[u + 1] += row_start_[u];
    A_.resize(nu, nu); // keeps the arrays: the rows are all written again
    // A grown by a few entries was reallocated to the exact size, its old arrays freed after
    // the new were taken, which the heap could not hand out again for the next (3D at 390k:
    // 154 MB more of the run's peak). The old go first, and 5% is kept in hand (reserved, not
    // touched).
    const auto nnz = static_cast<Eigen::Index>(row_start_[nu]);
    if (nnz > A_.data().allocatedSize()) {
      A_.data().squeeze(); // size 0 after resize: frees the arrays
      A_.reserve(nnz + nnz / 20);
    }
    A_.resizeNonZeros(nnz);
    int* cols = A_.innerIndexPtr();
    double* values = A_.valuePtr();
    row_size_.resize(static_cast<std::size_t>(nu));
    b_.resize(nu);
#pragma omp parallel for schedule(static, kParticleChunk)
    for (int u = 0; u < nu; ++u) {
      const std::int64_t i = unknown_particle_[u];
      const bool fluid_row = is_fluid(i);
      double diag = 0.0, rhs = 0.0, known = 0.0;
      int* row_col = cols + row_start_[u];
      double* row_value = values + row_start_[u];
      int m = 0;
      // A water row's div v*', in the same pass as its entries (a pass of its own, over every
      // water particle, formed each r_ij again). Wall neighbors as the wall model says
      // (wall_pressure.hpp): left out where the boundary rows carry the wall's flux, counted
      // at rest where the walls are mirrored. Corrected: trace(L_i sum_j V_j grad W_ij
      // (v*_j - v*_i)^T), exact for linear fields on any arrangement; the plain sum reads a
      // strained lattice's anisotropy as divergence.
      double div = 0.0;
      Mat<Dim> grad = Mat<Dim>::Zero();
      bool near_surface = false; // a surface particle in the support (read where asked)
      for (std::int64_t k = list_.begin(i); k < list_.end(i); ++k) {
        const auto j = list_.index[k];
        if (fluid_row && reads_surface) near_surface = near_surface || surface_[j] != 0;
        const bool divergent = fluid_row && (is_fluid(j) || wall_divergence);
        const bool coupled = couples(i, j);
        if (!divergent && !coupled) continue; // r_ij not formed for a pair that enters neither
        const Vec<Dim> r = pairs_.r(i, k);
        if (divergent) {
          const Vec<Dim> grad_w = r * pairs_.slope[k];
          if (s_.corrected_divergence)
            grad += volume_[j] * grad_w * (vstar[j] - vstar[i]).transpose();
          else
            div += volume_[j] * (vstar[j] - vstar[i]).dot(grad_w);
        }
        if (!coupled) continue;
        const double morris =
            s_.laplacian_scale * morris_weight(pairs_.slope[k], r.squaredNorm(), eta2_);
        const double w = pair_weight(i, j, morris);
        diag += w;
        if (unknown_of_[j] >= 0) {
          row_col[m] = unknown_of_[j];
          row_value[m++] = -w;
        } else if (is_fluid(j)) // surface: P = P_s, so dP' = P_s - rho g_s.x - theta P^n
          known += w * (surface_pressure_[j] - hydro_[j] - s_.pressure_theta * p.pressure[j]);
      }
      if (fluid_row) {
        if (s_.corrected_divergence) div = (correction_[i] * grad).trace();
        // At a porosity jump the alpha term fed a growing flow in still water (docs/method.md,
        // section 10): there only the divergence condition holds the water. Next to the free
        // surface the near-surface rule (near_surface_density.hpp) decides.
        std::optional<double> deficit = target_[i] * s_.rho0 - p.density[i];
        if (near_surface) deficit = near_surface_->deficit(*deficit);
        const bool masked = (at_jump_[i] && !s_.alpha_at_jumps) || !deficit;
        const double alpha = masked ? 0.0 : s_.alpha;
        const double tau = s_.density_relaxation_dt > 0 ? s_.density_relaxation_dt : dt;
        rhs = -(s_.rho0 / dt * div + alpha * deficit.value_or(0.0) / (dt * tau));
      } else {
        rhs = walls_->row_source(wall_row, i);
      }
      row_col[m] = u;
      row_value[m++] = diag;
      b_[u] = rhs + known;
      row_size_[u] = m;
    }
    // Closed or periodic water with no free surface: the operator has the constants as null
    // space. Make the source compatible (zero sum, the discrete Gauss theorem), then pin the
    // first pressure to 0 by an identity row and column, which keeps A symmetric.
    const bool pin = report.surface_particles == 0 && nu > 0;
    if (pin) {
      b_.array() -= b_.mean();
      b_[0] = 0.0;
    }
    // A is symmetric, so row u's entries are column u's: the compressed columns are filled
    // directly and in parallel, each row sorted and its repeated columns (a neighbor met twice
    // across a small periodic box) summed, as setFromTriplets would. (setFromTriplets scatters
    // through a transposed copy: 201 ms at 160k unknowns, 14x its cost at 40k.)
#pragma omp parallel for schedule(static, kParticleChunk)
    for (int u = 0; u < nu; ++u) {
      int* c = cols + row_start_[u];
      double* v = values + row_start_[u];
      if (pin && u == 0) {
        c[0] = 0;
        v[0] = 1.0;
        row_size_[0] = 1;
        continue;
      }
      // Insertion sort by column: a row is a few tens of entries.
      for (int q = 1; q < row_size_[u]; ++q) {
        const int cq = c[q];
        const double vq = v[q];
        int at = q;
        for (; at > 0 && c[at - 1] > cq; --at) {
          c[at] = c[at - 1];
          v[at] = v[at - 1];
        }
        c[at] = cq;
        v[at] = vq;
      }
      int m = 0;
      for (int q = 0; q < row_size_[u]; ++q) {
        if (pin && c[q] == 0) continue;
        if (m > 0 && c[m - 1] == c[q]) {
          v[m - 1] += v[q];
        } else {
          c[m] = c[q];
          v[m++] = v[q];
        }
      }
      row_size_[u] = m;
    }
    // Compact the slices in place where rows were shortened (each row moves down, never past
    // a row not yet moved).
    int* outer = A_.outerIndexPtr();
    outer[0] = 0;
    bool shortened = false;
#pragma omp parallel for schedule(static, kParticleChunk) reduction(|| : shortened)
    for (int u = 0; u < nu; ++u)
      shortened = shortened || row_size_[u] != row_start_[u + 1] - row_start_[u];
    if (!shortened) {
      std::copy(row_start_.begin(), row_start_.end(), outer);
      return;
    }
    for (int u = 0; u < nu; ++u) {
      const auto from = static_cast<std::ptrdiff_t>(row_start_[u]);
      if (from != outer[u]) {
        std::copy(cols + from, cols + from + row_size_[u], cols + outer[u]);
        std::copy(values + from, values + from + row_size_[u], values + outer[u]);
      }
      outer[u + 1] = outer[u] + row_size_[u];
    }
    A_.resizeNonZeros(outer[nu]);
  }

  // What the gradient forms read at the current geometry.
  GradientState<Dim> gradient_state(const ParticleStore<Dim>& p) const {
    return {p, list_, pairs_, volume_, correction_, surface_, *walls_};
  }

  IsphSettings<Dim> s_;
  Kernel<Dim> kernel_;
  CellListSearch<Dim> search_;
  std::unique_ptr<PpeSolver> solver_;
  PorosityField<Dim> porosity_;
  double eta2_;
  WallMirror<Dim> mirror_; // the water mirrored across walled faces (surface test, grad C)
  Outlets<Dim> outlets_;   // [[outlets]]: the buffers under drained faces
  std::optional<WallContact<Dim>> contact_;
  std::unique_ptr<FreeSurfaceTest<Dim>> surface_test_;
  std::unique_ptr<SurfacePressure<Dim>> surface_condition_;
  std::unique_ptr<TensionRule<Dim>> tension_;
  std::unique_ptr<NearSurfaceDensity> near_surface_;
  std::unique_ptr<WallPressure<Dim>> walls_;
  std::unique_ptr<PressureGradient<Dim>> gradient_;
  std::unique_ptr<ParticleShifting<Dim>> shifting_;
  // The predictor's share theta of grad P^n takes the corrected form whatever the corrector's.
  CorrectedGradient<Dim> predictor_gradient_;
  std::function<Vec<Dim>(const Vec<Dim>&)> body_force_;

  NeighborList list_;
  PairData<Dim> pairs_;
  std::vector<double> n_, volume_, k_, eps_w_, target_, lattice_, h_, move_eps_;
  std::vector<PorousCoefficients> coef_;
  std::vector<std::uint8_t> surface_, at_jump_;
  std::vector<int> neighbors_;
  std::vector<Vec<Dim>> vstar_, vdyn_, grad_c_;
  std::vector<double> hydro_, increment_, surface_pressure_;
  std::vector<Vec<Dim>> velocity_old_, visc_now_, visc_prev_;
  double dt_prev_ = 0.0;
  std::optional<LatticeRemesher<Dim>> remesher_;
  int remesh_interval_ = 0;
  long steps_ = 0;
  std::vector<Mat<Dim>> correction_;
  std::vector<int> unknown_of_;
  std::vector<std::int32_t> unknown_particle_;
  std::vector<std::int64_t> row_start_; // the PPE rows' slices of A_ while it is assembled
  std::vector<int> row_size_;
  SparseMatrix A_;
  Eigen::VectorXd b_;
  StepTimings timings_;
};

} // namespace seep
