// Scene: the complete, validated description of one run, as read from a TOML scene file.
// Every field here has a key in the schema (scene_schema.hpp); docs/scenes.md is generated from it.
#pragma once

#include "seep/scene_choices.hpp"

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace seep {

/// Bad input: the message names the file, the key path, the value and what is allowed.
class SceneError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A region of space: an axis-aligned box (any dimension) or a polygon. A polygon's vertices
/// are (x, vertical) pairs: in 2D the region itself, in 3D the prism of that section across the
/// whole domain in y (a flume's section, extruded across the flume).
struct Region {
  using Shape = RegionShape;
  Shape shape = Shape::box;
  std::vector<double> lo, hi; // box corners; a polygon's bounding box (set by the scene reader)
  std::vector<std::array<double, 2>> vertices; // polygon, counter-clockwise or not
};

/// A porous region (rubble mound, porous layer): porosity, grain size and drag law.
struct PorousRegion {
  Region region;
  double porosity = 0.45;                        // eps in (0, 1]
  double d50 = 0.01;                             // m, > 0
  DragConstants drag_law = DragConstants::irmay; // (100, 1.1); ergun (150, 1.75), van_gent
                                                 // (1000, 1.1), custom: alpha_c, beta_c given
  double alpha_c = 100.0; // linear drag constant (from the named law, or given for custom)
  double beta_c = 1.1;    // nonlinear drag constant (same)
  DragForm drag_form = DragForm::paper; // eq. 3 as written; head_loss: the laws' own form
};

/// A point that records pressure, velocity and piezometric head over time.
struct Probe {
  std::string name;
  std::vector<double> position; // size dim
};

/// Water-level control (inflow or outflow zone): water particles are added at the top of the
/// zone's columns, or its highest ones removed, so that the zone's level holds `level`.
struct LevelZone {
  std::string name;
  std::vector<double> lo, hi; // the zone: a box spanning the water column, size dim
  double level = 0.0;         // target level along the last axis (m)
  double ramp_time = 0.0;     // s: the target goes from the level at t = 0 to `level` over it
  double damping_time = 0.0;  // s: velocities in the zone relax to 0 on this time (0: none)
  LevelMeasure measure = LevelMeasure::volume; // LevelMeter
  double filter_time = 1.0;         // s: surface | hydraulic: the reading's offset from the
                                    // volume level is filtered over it (0: raw reading)
  LevelRole role = LevelRole::both; // inflow only adds, outflow only removes
  std::string sensor;               // a [[level_gauges]] name: the zone's target is trimmed until
                                    // that gauge reads `level` ("": the zone's own reading)
  double sensor_time = 1.0;         // s: the trim's integral or averaging time
  LevelSensorTrim sensor_trim = LevelSensorTrim::integral; // how the trim follows the gauge
};

/// An outlet: water leaves the model downward through the top face of the box (a drained face
/// at atmospheric pressure); the water in the box is a buffer carrying the face's pressure
/// condition (outlet_buffer.hpp).
struct Outlet {
  std::string name;
  std::vector<double> lo, hi; // the buffer, size dim; hi's last coordinate is the face
  OutletPressure pressure = OutletPressure::extrapolated;
};

/// A water-level gauge: the level of the water column over x in [x - width/2, x + width/2]
/// (the whole domain across the other horizontal directions), from its water volume or its
/// surface particles.
struct LevelGauge {
  std::string name;
  double x = 0.0;
  double width = 0.0; // 0: 4 dx
  LevelMeasure measure = LevelMeasure::volume;
};

/// Mound markers (paper section 4): fixed points in a porous region carrying piezometric head,
/// hydraulic gradient, permeability and the fixed/movable state (the criterion's gradient > i_c).
/// Not SPH particles.
struct MarkerSettings {
  std::optional<double> spacing; // lattice of markers in the region; unset: gauges only
  int porous = 0;                // index of the [[porous]] region they fill
  MarkerInterpolation interpolation = MarkerInterpolation::shepard; // eq14: the paper's
  MarkerGradient gradient = MarkerGradient::symmetric;              // paper eq. 12
  PipingCriterion criterion = PipingCriterion::magnitude;           // the paper's |i| > i_c
  // heave_prism: a prism shallower than this has no reading (m; unset: its region's D50)
  std::optional<double> min_prism_depth;
  std::optional<double> specific_gravity; // Gs of the grains: i_c = (Gs - 1)/(1 + e)
  double interval = 0.05;                 // s between samples
  double averaging_time = 0.0;            // s; > 0: fields averaged over every step (EMA)
};

/// A named marker (a pressure gauge in the mound).
struct Gauge {
  std::string name;
  std::vector<double> position; // size dim
};

struct Scene {
  std::string source_path; // file it came from ("<string>" when parsed from text)
  std::string text;        // the scene text verbatim, stored in the run file

  std::string name;  // [scene] name
  std::string title; // [scene] title, free text
  int dim = 2;       // [scene] dimension: 2 or 3

  // [domain]: the tank; walls sit outside it, fluid inside.
  std::vector<double> domain_lo, domain_hi; // size dim
  std::vector<bool> periodic;               // size dim: periodic directions have no walls

  // [discretisation]
  double dx = 0.01;       // particle spacing (m)
  double h_over_dx = 1.2; // smoothing length / dx
  KernelType kernel = KernelType::cubic_spline;

  // [[fluid]]: regions initially filled with water particles on a lattice.
  std::vector<Region> fluid;

  // [[porous]]: porous regions; water particles inside them sit on a lattice of spacing
  // dx * eps^(-1/dim) (pore water, moving with the pore velocity; docs/method.md).
  std::vector<PorousRegion> porous;

  // [[solids]]: impermeable bodies inside the domain (a caisson), built of boundary particles.
  std::vector<Region> solids;

  // [walls]: which domain faces are solid walls ("x-", "x+", "y-", "y+", "z-", "z+").
  std::vector<std::string> wall_faces;
  int wall_layers = 0; // 0: enough layers to complete the kernel support

  // [physics]
  std::vector<double> gravity;          // size dim (m/s^2)
  double rho = 1000.0;                  // water density (kg/m^3)
  double nu = 1.0e-6;                   // kinematic viscosity (m^2/s)
  double added_mass_coefficient = 0.34; // Cr = 1 + c (1 - eps)/eps (Van Gent 1995)

  // [solver]: the robust scheme's values, as the schema's defaults (scene_schema.cpp). The
  // choices' values are listed in scene_choices.hpp; the comments say what the default does.
  SchemePresetName scheme = SchemePresetName::robust; // the defaults of the rest
  double alpha = 0.01; // density-invariance relaxation (Asai 2012), in [0, 1]
  double beta = 0.95;  // free-surface threshold on n_i/n_0, in (0, 1)
  SurfaceDetection surface_detection = SurfaceDetection::position_divergence;
  double surface_divergence_fraction = 0.75; // of the lattice's div r (1.5 of 2 in 2D)
  double surface_neighbor_fraction = 0.5; // also surface below this share of a lattice's neighbors
  PressureGradientForm pressure_gradient = PressureGradientForm::corrected;
  EddyViscosity eddy_viscosity = EddyViscosity::none;
  double smagorinsky_cs = 0.12;
  double artificial_viscosity = 0.02; // C of nu_a = C h U (U: the velocity scale); 0 the paper's
  ShiftingRule shifting = ShiftingRule::fickian; // Lind et al. 2012
  double shifting_coefficient = 0.5;             // D = coefficient * h^2 (dimensionless prefactor)
  ShiftedVelocity shifting_velocity = ShiftedVelocity::kept; // taylor: v + dr . grad v
  PorosityProfile porosity_profile = PorosityProfile::smoothed_resistance;
  DragTreatment drag_treatment = DragTreatment::implicit;
  AlphaAtJumps alpha_at_porosity_jumps = AlphaAtJumps::off;  // on: the paper's literal form
  NearSurface alpha_near_surface = NearSurface::compression; // on: the paper's
  WallPressureModel wall_pressure = WallPressureModel::flux_rows;
  WallContactRule wall_contact = WallContactRule::no_penetration;
  NegativePressure negative_pressure = NegativePressure::clamped;
  WallFlux wall_flux = WallFlux::normal;                                   // wall rows' flux
  ProjectionPositions projection_positions = ProjectionPositions::current; // predicted: x + dt v*
  VelocityDivergence velocity_divergence = VelocityDivergence::plain;      // the PPE source
  SurfacePressureCondition surface_pressure = SurfacePressureCondition::zero;    // or rho g.n dx/2
  LaplacianNormalisation laplacian_normalisation = LaplacianNormalisation::none; // lattice: / m2
  DensityRelaxationStep density_relaxation_step = DensityRelaxationStep::nominal;
  MoundAdvection mound_advection = MoundAdvection::darcy; // darcy: v_D; pore: v_D / eps
  TimeScheme time_scheme = TimeScheme::euler;             // the paper's; midpoint: 2nd order
  Remeshing remeshing = Remeshing::none;                  // lattice: flows filling a periodic box
  int remesh_interval = 5;                                // steps between remeshes

  // [ppe]
  PpeBackend ppe_backend = PpeBackend::amg_cg;
  double ppe_tolerance = 1e-8; // relative residual for iterative backends
  int ppe_max_iterations = 5000;
  int ppe_amg_aggressive_levels = 0; // BoomerAMG's finest levels coarsened aggressively

  // [time]
  double t_end = 1.0;
  std::optional<double> dt; // fixed dt; when unset, dt from CFL/viscous/force limits
  double cfl = 0.2;
  double viscous_number = 0.125;
  double force_number = 0.25;
  std::optional<double> velocity_scale; // m/s; unset: sqrt(2|g|H), H the fluid height
  long max_steps = 10'000'000;

  // [output]
  double output_interval = 0.1;   // s between particle snapshots (0: first and last only)
  double probe_interval = 0.0;    // s between probe samples (0: every step)
  double head_datum = 0.0;        // z of the datum for piezometric head
  long max_particles = 5'000'000; // refuse larger scenes before allocating

  std::vector<Probe> probes; // [[probes]]

  std::vector<LevelZone> level_zones;   // [[level_zones]]
  std::vector<Outlet> outlets;          // [[outlets]]
  std::vector<LevelGauge> level_gauges; // [[level_gauges]]
  MarkerSettings markers;               // [markers]
  std::vector<Gauge> gauges;            // [[gauges]]

  /// Whether the scene asks for markers or gauges.
  bool has_markers() const { return markers.spacing.has_value() || !gauges.empty(); }
};

/// Lattice estimate of the particles a scene builds, known before anything is allocated.
struct ParticleEstimate {
  double fluid = 0.0, walls = 0.0;
  double total() const { return fluid + walls; }
};
ParticleEstimate estimate_particles(const Scene& scene);

/// Refuses (SceneError) a scene whose estimate exceeds a limit given outside it (e.g. the CLI's
/// --max-particles, named by limit_name); output.max_particles is checked when parsing.
void check_particle_limit(const Scene& scene, long limit, const std::string& limit_name);

/// Parse and validate scene text. Throws SceneError naming file, key path, value and allowed range.
Scene parse_scene(const std::string& text, const std::string& source_path = "<string>");

/// Read, parse and validate a scene file. Throws SceneError (also for a missing file).
Scene load_scene(const std::string& path);

/// Apply command-line overrides "key.path=value" (value in TOML syntax) to scene text, then
/// parse. The returned scene's text holds the overrides, so it stays a complete record of the run.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides);

/// The same for scene text already read (a checkpoint's scene), source_path naming it.
Scene parse_scene(const std::string& text, const std::string& source_path,
                  const std::vector<std::string>& overrides);

} // namespace seep
