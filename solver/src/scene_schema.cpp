// The scene schema table and the docs/scenes.md renderer. Keep each description to one line: it
// becomes a table cell.
#include "seep/scene_schema.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace seep {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double int_max = std::numeric_limits<int>::max(); // for keys stored in an int

constexpr SchemaRange above(double lo) {
  return {lo, inf, true, false};
}
constexpr SchemaRange at_least(double lo) {
  return {lo, inf, false, false};
}
constexpr SchemaRange closed(double lo, double hi) {
  return {lo, hi, false, false};
}
constexpr SchemaRange open(double lo, double hi) {
  return {lo, hi, true, true};
}
constexpr SchemaRange left_open(double lo, double hi) {
  return {lo, hi, true, false};
}

constexpr std::string_view name_pattern = "[A-Za-z0-9_-]+";
// Level zones and level gauges read a level the same ways (LevelMeter).
constexpr std::string_view level_measure =
    "How the level is read: \"volume\", the water volume seen through the window over its "
    "area (N dx^dim / area: what the level would be at rho_0); \"surface\", the "
    "window-weighted mean over the lattice columns of the highest water particle within dx/2 of "
    "the column's axis, plus dx/2 (the water's edge, where the pressure beneath it puts the "
    "hydraulic surface). They differ by how much the solver has compressed the column (open "
    "water only: the half spacing is dx). \"fraction\": the window-weighted mean over the "
    "columns of the highest height on the axis where the kernel's water fraction sum_j W / S "
    "is 1/2 (S: the sum half a spacing above a lattice row, so the lattice's edge reads exact); "
    "unlike \"surface\" it does not depend on which column a surface particle's centre falls "
    "in, which reads a disordered surface low by a share of dx. \"hydraulic\": the mean "
    "piezometric level P/(rho g) + z of the window's open water deeper than 3 dx below its "
    "volume level; a zone steers by its volume level plus that level's offset from it, filtered "
    "over 1 s (the pressure of moving water is noisy from step to step).";

std::vector<SchemaSection> make_sections() {
  return {
      {"scene", false, 0, "What the scene is called and how many dimensions it has."},
      {"domain", false, 0,
       "The tank: an axis-aligned box. Fluid and probes lie inside it; walls are built outside "
       "it, on the faces listed in [walls]."},
      {"discretisation", false, 0, "Particle spacing, smoothing length and kernel."},
      {"fluid", true, 1,
       "Regions filled with water at t = 0, on the lattice domain.lo + (i + 1/2) dx. At least one "
       "region; each must lie inside the domain and contain at least one lattice point."},
      {"porous", true, 0,
       "Porous regions (rubble mound, porous layer) where water obeys the extended "
       "Darcy-Forchheimer equation; water particles inside sit on a lattice of spacing "
       "dx * porosity^(-1/dim). Shapes follow [[fluid]]; regions must not overlap each other but "
       "need not lie inside a fluid region (a dry part of a mound is allowed)."},
      {"solids", true, 0,
       "Impermeable bodies inside the domain (a caisson on a mound), built of boundary particles "
       "like the walls: lattice points inside the shape within the wall depth of its surface. "
       "Water lattice points inside a solid are left empty. Shapes follow [[fluid]]."},
      {"walls", false, 0, "Solid walls on faces of the domain."},
      {"physics", false, 0, "Body force and fluid properties."},
      {"solver", false, 0, "Options of the incompressible SPH scheme."},
      {"ppe", false, 0, "Linear solver for the pressure Poisson equation."},
      {"time", false, 0,
       "Run length and time-step control. Without a fixed dt, each step takes the smallest of the "
       "CFL, viscous and force limits."},
      {"output", false, 0, "Snapshots, probe sampling and size limits."},
      {"probes", true, 0, "Points that record pressure, velocity and piezometric head over time."},
      {"level_zones", true, 0,
       "Water-level control (inflow and outflow zones): after each step, the zone's level (its "
       "water volume, N dx^dim, over its horizontal area, or its surface: `measure`; the window "
       "falls off linearly over dx across edges inside the domain) is compared with the target; "
       "water particles are added at rest on top of its lowest columns, or its highest ones "
       "removed, until they differ by less than one particle. The particle count changes during "
       "the run."},
      {"outlets", true, 0,
       "Outlets: water leaves the model downward through the top face of a box, a drained face at "
       "atmospheric pressure (the base of a soil column draining into air). The water in the box "
       "is a buffer, not a free surface: its particles carry the face's pressure condition and "
       "move with the water just above the face, so the rows above it keep a full support; the "
       "box's water must be in the scene at t = 0 (a [[fluid]] region filling it), and a level "
       "zone below it takes the water away (docs/method.md, section 10)."},
      {"level_gauges", true, 0,
       "Water-level gauges: the level of the water column at x from its water volume or its "
       "surface (`measure`), seen "
       "through a triangular window of base [x - width/2, x + width/2] along x (the whole domain "
       "across the other horizontal directions) so that particles crossing its edges do not "
       "step the level; sampled with the probes. For open water: a column through a porous "
       "region reads its particles as open water."},
      {"markers", false, 0,
       "Mound markers (Goda & Asai, section 4): fixed points filling a porous region, not SPH "
       "particles, carrying the piezometric head P/(rho g) + z - output.head_datum, the hydraulic "
       "gradient i = grad head, the permeability k = |v_D|/|i| and the fixed/movable state "
       "|i| > i_c = (Gs - 1)/(1 + e), e = eps/(1 - eps). Quantities are computed on the water "
       "particles and interpolated to the markers with the kernel; both interpolations are "
       "written, `interpolation` picks the one that decides the state."},
      {"gauges", true, 0,
       "Named markers (pressure gauges in a mound): sampled as [markers], reported by name."},
  };
}

// Fluent construction keeps each table entry short and names every field it sets.
class KeyBuilder {
public:
  KeyBuilder(std::string_view path, SchemaType type, std::string_view unit) {
    key_.path = path;
    key_.type = type;
    key_.unit = unit;
  }
  KeyBuilder& required() {
    key_.presence = Presence::required;
    return *this;
  }
  KeyBuilder& optional() {
    key_.presence = Presence::optional;
    return *this;
  }
  KeyBuilder& required_when(std::string_view condition) {
    key_.presence = Presence::conditional;
    key_.required_when = condition;
    return *this;
  }
  KeyBuilder& defaults(std::string_view value, std::string_view value_3d = {}) {
    key_.presence = Presence::defaulted;
    key_.default_value = value;
    key_.default_value_3d = value_3d;
    return *this;
  }
  KeyBuilder& range(SchemaRange range) {
    key_.range = range;
    return *this;
  }
  KeyBuilder& choices(std::vector<std::string_view> choices) {
    key_.choices = std::move(choices);
    return *this;
  }
  KeyBuilder& pattern(std::string_view pattern) {
    key_.pattern = pattern;
    return *this;
  }
  SchemaKey describe(std::string_view description) {
    key_.description = description;
    return key_;
  }

private:
  SchemaKey key_;
};

KeyBuilder key(std::string_view path, SchemaType type, std::string_view unit) {
  return {path, type, unit};
}

std::vector<SchemaKey> make_keys() {
  using enum SchemaType;
  return {
      key("scene.name", string, "-")
          .required()
          .pattern(name_pattern)
          .describe("Short identifier of the scene."),
      key("scene.title", string, "-")
          .defaults("\"\"")
          .describe("Free-text title for reports and plots."),
      key("scene.dimension", integer, "-")
          .required()
          .choices({"2", "3"})
          .describe("Number of space dimensions; sets the length of every float[dim] array."),

      key("domain.lo", real_vector, "m").required().describe("Lower corner of the domain."),
      key("domain.hi", real_vector, "m")
          .required()
          .describe("Upper corner of the domain; greater than lo in every direction."),
      key("domain.periodic", bool_vector, "-")
          .defaults("[false, false]", "[false, false, false]")
          .describe("Periodic directions (x, y[, z]); a periodic direction cannot have walls."),

      key("discretisation.dx", real, "m")
          .required()
          .range(above(0))
          .describe("Initial particle spacing."),
      key("discretisation.h_over_dx", real, "-")
          .defaults("1.2")
          .range(closed(1.0, 2.0))
          .describe("Smoothing length h divided by dx."),
      key("discretisation.kernel", string, "-")
          .defaults("\"cubic_spline\"")
          .choices(choice_names<KernelType>())
          .describe("Smoothing kernel."),

      key("fluid[].shape", string, "-")
          .defaults("\"box\"")
          .choices(choice_names<RegionShape>())
          .describe("Region shape. A polygon's vertices are (x, vertical) pairs; in 3D it is the "
                    "prism of that section across the domain in y."),
      key("fluid[].lo", real_vector, "m")
          .required_when("shape = \"box\"")
          .describe("Lower corner of a box region; inside the domain."),
      key("fluid[].hi", real_vector, "m")
          .required_when("shape = \"box\"")
          .describe("Upper corner of a box region; greater than lo, inside the domain."),
      key("fluid[].vertices", point_list, "m")
          .required_when("shape = \"polygon\"")
          .describe("Polygon corners [[x, y], ...] in either orientation; non-zero area, inside "
                    "the domain."),

      key("porous[].shape", string, "-")
          .defaults("\"box\"")
          .choices(choice_names<RegionShape>())
          .describe("Region shape. A polygon's vertices are (x, vertical) pairs; in 3D it is the "
                    "prism of that section across the domain in y."),
      key("porous[].lo", real_vector, "m")
          .required_when("shape = \"box\"")
          .describe("Lower corner of a box region; inside the domain."),
      key("porous[].hi", real_vector, "m")
          .required_when("shape = \"box\"")
          .describe("Upper corner of a box region; greater than lo, inside the domain."),
      key("porous[].vertices", point_list, "m")
          .required_when("shape = \"polygon\"")
          .describe("Polygon corners [[x, y], ...] in either orientation; non-zero area, inside "
                    "the domain."),
      key("porous[].porosity", real, "-")
          .required()
          .range(left_open(0, 1))
          .describe("Porosity eps: pore volume / total volume; 1 is open water."),
      key("porous[].d50", real, "m")
          .required()
          .range(above(0))
          .describe("Median grain diameter D50."),
      key("porous[].drag_law", string, "-")
          .defaults("\"irmay\"")
          .choices(choice_names<DragConstants>())
          .describe("Drag constants (alpha_c, beta_c) of a = alpha_c nu (1-eps)^2/(eps^3 D50^2), "
                    "b = beta_c (1-eps)/(eps^3 D50): irmay 100/1.1 (the paper's, after Akbari), "
                    "ergun 150/1.75, van_gent 1000/1.1, custom: given."),
      key("porous[].alpha_c", real, "-")
          .required_when("drag_law = \"custom\"")
          .range(at_least(0))
          .describe("Linear (Darcy) drag constant alpha_c of a custom drag law."),
      key("porous[].beta_c", real, "-")
          .required_when("drag_law = \"custom\"")
          .range(at_least(0))
          .describe("Nonlinear (Forchheimer) drag constant beta_c of a custom drag law."),
      key("porous[].drag_form", string, "-")
          .defaults("\"paper\"")
          .choices(choice_names<DragForm>())
          .describe("How a and b enter the momentum equation. \"paper\": as in the paper's eq. 3, "
                    "so the steady head loss is -grad h = (eps/g)(a v + b |v| v), a factor eps "
                    "below the laws' own form. \"head_loss\": the constants as Ergun, Irmay and "
                    "Van Gent publish them, -grad h = (a v + b |v| v)/g (as in Liu et al. 1999 and "
                    "olaFlow): a/eps and b/eps in eq. 3. Same transient inertia Cr."),

      key("walls.faces", string_list, "-")
          .defaults("[]")
          .choices({"x-", "x+", "y-", "y+", "z-", "z+"})
          .describe("Domain faces that are solid walls, each at most once; z faces only in 3D, "
                    "none on a periodic direction."),
      key("walls.layers", integer, "-")
          .defaults("0")
          .range(closed(0, int_max))
          .describe("Layers of wall particles; 0: enough to cover the kernel support."),

      key("physics.gravity", real_vector, "m/s^2")
          .defaults("[0.0, -9.81]", "[0.0, 0.0, -9.81]")
          .describe("Gravitational acceleration."),
      key("physics.rho", real, "kg/m^3")
          .defaults("1000.0")
          .range(above(0))
          .describe("Density of water."),
      key("physics.nu", real, "m^2/s")
          .defaults("1e-6")
          .range(at_least(0))
          .describe("Kinematic viscosity of water."),
      key("physics.added_mass_coefficient", real, "-")
          .defaults("0.34")
          .range(closed(0, 10))
          .describe("Added-mass coefficient c of porous regions: Cr = 1 + c (1 - eps)/eps "
                    "(Van Gent 1995)."),

      key("solver.scheme", string, "-")
          .defaults("\"robust\"")
          .choices(choice_names<SchemePresetName>())
          .describe("Named set of defaults for the other [solver] keys; a key the scene gives "
                    "keeps its value. \"robust\": the defaults listed here, for free-surface flow "
                    "from still water to the dam break's wall impact. \"steady\": the former "
                    "defaults (shifting = \"none\", alpha_near_surface = \"off\", "
                    "surface_neighbor_fraction = 0, wall_flux = \"radial\", wall_contact = "
                    "\"none\", negative_pressure = \"allowed\", surface_detection = "
                    "\"number_density\", artificial_viscosity = 0, density_relaxation_step = "
                    "\"step\"): they hold steady seepage but "
                    "a standing wave diverges under them. \"paper\": Goda & Asai's literal "
                    "settings, steady's with pressure_gradient = \"symmetric\" and "
                    "alpha_near_surface = \"on\" (docs/method.md, section 4)."),
      key("solver.alpha", real, "-")
          .defaults("0.01")
          .range(closed(0, 1))
          .describe("Density-invariance relaxation (Asai et al. 2012); 0: divergence-free only."),
      key("solver.beta", real, "-")
          .defaults("0.95")
          .range(open(0, 1))
          .describe("Free-surface threshold on the number density ratio n_i / n_0 (with "
                    "surface_detection = \"number_density\")."),
      key("solver.surface_detection", string, "-")
          .defaults("\"position_divergence\"")
          .choices(choice_names<SurfaceDetection>())
          .describe("Free-surface test: n_i / n_0 < beta (\"number_density\", the paper's), "
                    "the divergence of position div r_i = -sum_j V_j r_ij . grad W_ij (walls "
                    "counted as filled) below surface_divergence_fraction of the lattice's "
                    "(\"position_divergence\"; Lee et al. 2008, Lind et al. 2012): it reads the "
                    "support's lopsidedness, not its density, so a first row lifted off the floor "
                    "under a deep column is not flagged; or Marrone et al.'s (2010) least "
                    "eigenvalue of the position-gradient matrix with their scan region along the "
                    "normal (\"scan_region\"), which also flags the water's corner at a wall's "
                    "water line (docs/method.md, section 3)."),
      key("solver.surface_divergence_fraction", real, "-")
          .defaults("0.75")
          .range(open(0, 1))
          .describe("Threshold of the position-divergence surface test, as a share of a full "
                    "lattice's div r (0.75: Lee et al.'s 1.5 of 2 in 2D)."),
      key("solver.surface_neighbor_fraction", real, "-")
          .defaults("0.5")
          .range(closed(0, 1))
          .describe("A water particle is also a free-surface particle when it has fewer "
                    "neighbors in its support than this share of a full lattice's (20 in 2D at "
                    "h = 1.2 dx). 0: the paper's test on n_i / n_0 alone. A clump of two or "
                    "three particles reads n_i / n_0 ~ 1 from their own W(0) and passes that "
                    "test; 0.5 flags it (docs/method.md, section 3)."),
      key("solver.pressure_gradient", string, "-")
          .defaults("\"corrected\"")
          .choices(choice_names<PressureGradientForm>())
          .describe("Pressure gradient operator of the corrector: the difference form with the "
                    "kernel-gradient correction (exact for linear fields), the paper's symmetric "
                    "form (eq. 12), or the plain difference form sum_j V_j (P_j - P_i) grad W_ij."),
      key("solver.eddy_viscosity", string, "-")
          .defaults("\"none\"")
          .choices(choice_names<EddyViscosity>())
          .describe("Sub-particle turbulence model."),
      key("solver.smagorinsky_cs", real, "-")
          .defaults("0.12")
          .range(left_open(0, 1))
          .describe("Smagorinsky constant; used with eddy_viscosity = \"smagorinsky\"."),
      key("solver.artificial_viscosity", real, "-")
          .defaults("0.02")
          .range(closed(0, 1))
          .describe("C of an artificial viscosity nu_a = C h U added to physics.nu between "
                    "water particles, not against walls (h the smoothing length, U the time "
                    "step's velocity scale), which shrinks with h. "
                    "0: the paper's. With water's nu the step amplifies a short surface wave "
                    "and a particle-pairing mode of still water; C = 0.02 holds them at dx = 2 "
                    "and 1 cm (docs/method.md, section 14)."),
      key("solver.shifting", string, "-")
          .defaults("\"fickian\"")
          .choices(choice_names<ShiftingRule>())
          .describe("Particle shifting (Lind et al. 2012). In 3D use h_over_dx = 1.3: at 1.2 the "
                    "shift itself disorders a cubic lattice (docs/method.md, section 5)."),
      key("solver.shifting_coefficient", real, "-")
          .defaults("0.5")
          .range(closed(0, 10))
          .describe("Shifting diffusion coefficient D = shifting_coefficient * h^2."),
      key("solver.shifting_velocity", string, "-")
          .defaults("\"kept\"")
          .choices(choice_names<ShiftedVelocity>())
          .describe("Velocity of a shifted particle: kept, or brought to its new position by "
                    "v + dr . grad v (\"taylor\", Lind et al. 2012), grad v the corrected "
                    "gradient over its water neighbors (docs/method.md, section 5)."),
      key("solver.porosity_profile", string, "-")
          .defaults("\"smoothed_resistance\"")
          .choices(choice_names<PorosityProfile>())
          .describe("\"sharp\": eps jumps at the region boundary; \"smoothed\": eps averaged over "
                    "the kernel support (and a, b, Cr computed from it); \"smoothed_resistance\": "
                    "eps a, eps b and 1/Cr averaged over the kernel, which keeps the layer's total "
                    "resistance."),
      key("solver.drag_treatment", string, "-")
          .defaults("\"implicit\"")
          .choices(choice_names<DragTreatment>())
          .describe("Porous drag at the new velocity (implicit: stable for any a * dt) or at the "
                    "old one (explicit: for the stability study)."),
      key("solver.alpha_at_porosity_jumps", string, "-")
          .defaults("\"off\"")
          .choices(choice_names<AlphaAtJumps>())
          .describe("Whether the alpha density term acts on water whose kernel support crosses a "
                    "porosity jump (\"on\": the paper's literal form, unstable in still water; "
                    "docs/method.md, section 10)."),
      key("solver.alpha_near_surface", string, "-")
          .defaults("\"compression\"")
          .choices(choice_names<NearSurface>())
          .describe("Whether the alpha density term acts on water with a free-surface particle in "
                    "its kernel support, whose summation density is low from the cut-off support "
                    "(\"on\": the paper's literal form; a still tank grows a surface wave and "
                    "blows up near t = 23 s at H/25; \"compression\": only where the density "
                    "exceeds its target, which the cut-off cannot cause; docs/method.md, section "
                    "3)."),
      key("solver.wall_pressure", string, "-")
          .defaults("\"flux_rows\"")
          .choices(choice_names<WallPressureModel>())
          .describe("Pressure of the wall and dummy particles: PPE unknowns whose rows carry the "
                    "projection's flux condition (\"flux_rows\"; solver.wall_flux sets its arm), "
                    "or the water's own pressure mirrored onto them, P_w = P_i + rho g.(x_w - "
                    "x_i) from each water particle i, with the no-penetration condition in the "
                    "water rows' divergence (\"mirrored\": no wall unknowns, so no wall row can "
                    "answer a front's tip with an impulsive pressure; docs/method.md, section "
                    "4)."),
      key("solver.wall_contact", string, "-")
          .defaults("\"no_penetration\"")
          .choices(choice_names<WallContactRule>())
          .describe("Kinematic wall condition: water closer to a wall than the first lattice row "
                    "(dx/2 from the face) loses the part of its velocity and of its shift that "
                    "points into the wall (\"no_penetration\"), or the projection alone holds it "
                    "off (\"none\"), which it does on average only: a free-surface particle has "
                    "no pressure row (docs/method.md, section 4)."),
      key("solver.negative_pressure", string, "-")
          .defaults("\"clamped\"")
          .choices(choice_names<NegativePressure>())
          .describe("Negative water pressures kept (\"allowed\"), or set to 0 after each solve "
                    "(\"clamped\": water holds no tension, as MPS codes assume; the clumps that "
                    "a tension pulls together at a front diverge; docs/method.md, section 4). "
                    "Water without a free surface (a closed or periodic box, whose pressure level "
                    "is pinned arbitrarily) keeps its pressures either way."),
      key("solver.wall_flux", string, "-")
          .defaults("\"normal\"")
          .choices(choice_names<WallFlux>())
          .describe("Flux term of a wall particle's pressure row: rho/dt sum_j V_j w_ij "
                    "(v*_j - v_w).r_ij over its water neighbors (\"radial\"), or with r_ij "
                    "projected on the wall's normal (\"normal\": the flux condition dP/dn of a "
                    "slip wall; where the water is on one side only, as at a front's tip or at the "
                    "water line, \"radial\" reads the velocity along the wall as flux into it). "
                    "The normal is the domain face's; corner and solid-body particles keep "
                    "r_ij (docs/method.md, section 4)."),
      key("solver.projection_positions", string, "-")
          .defaults("\"current\"")
          .choices(choice_names<ProjectionPositions>())
          .describe("Where the pressure is solved and applied: at the particles' positions "
                    "x^n, or at the predicted x* = x^n + dt v* (the pressure then acts in the step "
                    "whose motion calls for it; docs/method.md, section 5)."),
      key("solver.velocity_divergence", string, "-")
          .defaults("\"plain\"")
          .choices(choice_names<VelocityDivergence>())
          .describe("Divergence of v* in the PPE source: the plain SPH sum or the kernel-gradient-"
                    "corrected one (exact for linear fields on strained particle arrangements)."),
      key("solver.surface_pressure", string, "-")
          .defaults("\"zero\"")
          .choices(choice_names<SurfacePressureCondition>())
          .describe("Pressure at free-surface particles: 0 (the paper's), or rho (-g.n) s/2, the "
                    "hydrostatic pressure of the half particle spacing s/2 between a surface "
                    "particle and the water's edge (n the outward normal): removes the O(dx) "
                    "offset of every pressure below the surface (docs/method.md, section 3)."),
      key("solver.density_relaxation_step", string, "-")
          .defaults("\"nominal\"")
          .choices(choice_names<DensityRelaxationStep>())
          .describe("The alpha density term's 1/dt^2: the step's own (\"step\": Asai et al.'s "
                    "form; its pressure grows as 1/dt^2 when a fast particle shortens the step) "
                    "or 1/(dt dt_n), dt_n the stable dt at the velocity scale (\"nominal\": the "
                    "density error relaxes at one rate in time, the pressure grows as 1/dt "
                    "only; docs/method.md, section 4)."),
      key("solver.laplacian_normalisation", string, "-")
          .defaults("\"none\"")
          .choices(choice_names<LaplacianNormalisation>())
          .describe("\"lattice\": the Morris Laplacian weights (viscous term and PPE) divided by "
                    "their second moment m2 on the regular lattice, which removes the constant "
                    "error |1 - m2| (1.9% at h = 1.2 dx, 2D) that does not shrink with dx."),
      key("solver.mound_advection", string, "-")
          .defaults("\"darcy\"")
          .choices(choice_names<MoundAdvection>())
          .describe("Velocity that moves water particles in porous regions: the Darcy velocity "
                    "v_D (one lattice of spacing dx throughout, each particle a fixed total "
                    "volume; for saturated mounds) or the pore velocity v_D/eps (pore water at "
                    "spacing dx eps^(-1/dim), the paper's reading; unstable where water flows "
                    "through a face). docs/method.md, section 10."),
      key("solver.time_scheme", string, "-")
          .defaults("\"euler\"")
          .choices(choice_names<TimeScheme>())
          .describe("\"euler\": the paper's step (forces at t^n, pressure at the step's end, "
                    "move with v^(n+1)), first order in time; \"midpoint\": body force and "
                    "viscous term at the step's middle, half the last pressure gradient in the "
                    "predictor and the PPE for the increment, move with (v^n + v^(n+1))/2: "
                    "second order (docs/method.md, section 5)."),
      key("solver.remeshing", string, "-")
          .defaults("\"none\"")
          .choices(choice_names<Remeshing>())
          .describe("\"lattice\": every remesh_interval steps the particles return to their "
                    "initial lattice, velocity and pressure fitted there (quadratic least "
                    "squares); only for fluid filling a box periodic in every direction."),
      key("solver.remesh_interval", integer, "-")
          .defaults("5")
          .range(at_least(1))
          .describe("Steps between remeshes (remeshing = \"lattice\")."),

      key("ppe.backend", string, "-")
          .defaults("\"amg_cg\"")
          .choices(choice_names<PpeBackend>())
          .describe("Direct Cholesky (CHOLMOD), or conjugate gradients with a Jacobi, "
                    "incomplete-Cholesky or algebraic-multigrid (hypre BoomerAMG, one V-cycle) "
                    "preconditioner. amg_cg: the AMG hierarchy kept across steps, its rows "
                    "matched by particle, and set up again once the extra iterations it costs "
                    "exceed a setup's time; amg_cg_fresh: set up on every matrix. The "
                    "default, amg_cg, is the fastest measured (docs/performance.md) for the 2D "
                    "step at 10k-160k particles and in 3D with one aggressive level (the 40k "
                    "tank's solve 49 against 73 ms a step under cg_jacobi, the porous Kasama "
                    "slab's 6.4 against 12.1 s over 0.6 s)."),
      key("ppe.tolerance", real, "-")
          .defaults("1e-8")
          .range(left_open(0, 1e-2))
          .describe("Relative residual at which the iterative backends stop."),
      key("ppe.max_iterations", integer, "-")
          .defaults("5000")
          .range(closed(1, int_max))
          .describe("Iteration limit of the iterative backends."),
      key("ppe.amg_aggressive_levels", integer, "-")
          .defaults("0", "1")
          .range(closed(0, 10))
          .describe("amg_cg and amg_cg_fresh: the number of BoomerAMG's finest levels coarsened "
                    "aggressively (HMIS twice, multipass interpolation). In 3D one such level "
                    "lowers the operator complexity from 1.5 to 1.04 and halves the cycle's "
                    "cost at a similar iteration count; in 2D it doubles the iterations "
                    "(docs/performance.md)."),

      key("time.t_end", real, "s")
          .required()
          .range(above(0))
          .describe("Simulated time at which the run ends."),
      key("time.dt", real, "s")
          .optional()
          .range(above(0))
          .describe("Fixed time step; must not exceed the force and viscous limits. Unset: "
                    "adaptive."),
      key("time.cfl", real, "-")
          .defaults("0.2")
          .range(left_open(0, 1))
          .describe("CFL number: dt <= cfl * h / velocity_scale."),
      key("time.viscous_number", real, "-")
          .defaults("0.125")
          .range(left_open(0, 1))
          .describe("Viscous limit: dt <= viscous_number * h^2 / nu."),
      key("time.force_number", real, "-")
          .defaults("0.25")
          .range(left_open(0, 1))
          .describe("Force limit: dt <= force_number * sqrt(h / |g|)."),
      key("time.velocity_scale", real, "m/s")
          .optional()
          .range(above(0))
          .describe("Velocity in the CFL limit. Unset: sqrt(2 |g| H), H the height of the fluid."),
      key("time.max_steps", integer, "-")
          .defaults("10000000")
          .range(at_least(1))
          .describe("Upper limit on the number of time steps."),

      key("output.interval", real, "s")
          .defaults("0.1")
          .range(at_least(0))
          .describe("Time between particle snapshots; 0: first and last step only."),
      key("output.probe_interval", real, "s")
          .defaults("0.0")
          .range(at_least(0))
          .describe("Time between probe samples; 0: every step."),
      key("output.head_datum", real, "m")
          .defaults("0.0")
          .describe("Height of the datum for piezometric head (along the last axis)."),
      key("output.max_particles", integer, "-")
          .defaults("5000000")
          .range(at_least(1))
          .describe("Scenes whose estimated particle count (fluid + walls) is larger are "
                    "refused before allocating."),

      key("solids[].shape", string, "-")
          .defaults("\"box\"")
          .choices(choice_names<RegionShape>())
          .describe("Region shape. A polygon's vertices are (x, vertical) pairs; in 3D it is the "
                    "prism of that section across the domain in y."),
      key("solids[].lo", real_vector, "m")
          .required_when("shape = \"box\"")
          .describe("Lower corner of a box solid; inside the domain."),
      key("solids[].hi", real_vector, "m")
          .required_when("shape = \"box\"")
          .describe("Upper corner of a box solid; greater than lo, inside the domain."),
      key("solids[].vertices", point_list, "m")
          .required_when("shape = \"polygon\"")
          .describe("Polygon corners [[x, y], ...] in either orientation; non-zero area, inside "
                    "the domain."),

      key("probes[].name", string, "-")
          .required()
          .pattern(name_pattern)
          .describe("Probe name, unique within the scene."),
      key("probes[].position", real_vector, "m")
          .required()
          .describe("Probe location; inside the domain."),

      key("level_zones[].name", string, "-")
          .required()
          .pattern(name_pattern)
          .describe("Zone name, unique among the zones."),
      key("level_zones[].lo", real_vector, "m")
          .required()
          .describe("Lower corner of the zone (a box from the floor up past the level); inside "
                    "the domain."),
      key("level_zones[].hi", real_vector, "m")
          .required()
          .describe("Upper corner of the zone; greater than lo, inside the domain."),
      key("level_zones[].level", real, "m")
          .required()
          .describe("Target water level along the last axis; inside the zone's height."),
      key("level_zones[].ramp_time", real, "s")
          .defaults("0.0")
          .range(at_least(0))
          .describe("The target goes linearly from the zone's level at t = 0 to `level` over "
                    "this time (0: at once); a slow ramp raises a level without a surge."),
      key("level_zones[].damping_time", real, "s")
          .defaults("0.0")
          .range(at_least(0))
          .describe("Velocities in the zone relax to zero on this time scale, v *= exp(-dt / "
                    "damping_time), which absorbs waves that reach the zone (a sponge layer; "
                    "0: none)."),
      key("level_zones[].measure", string, "-")
          .defaults("\"volume\"")
          .choices(choice_names<LevelMeasure>())
          .describe(level_measure),
      key("level_zones[].filter_time", real, "s")
          .defaults("1.0")
          .range(at_least(0))
          .describe("\"surface\", \"fraction\" and \"hydraulic\": the zone steers by its volume "
                    "level plus the offset of its reading from it, filtered over this time, "
                    "offset += (1 - exp(-dt / filter_time)) (sample - offset). The volume level "
                    "answers an added or removed particle at once; the offset (the column's "
                    "compression) drifts slowly, while the reading itself jitters from step to "
                    "step by more than one particle's share, which an unfiltered zone chases (0: "
                    "the raw reading)."),
      key("level_zones[].role", string, "-")
          .defaults("\"both\"")
          .choices(choice_names<LevelRole>())
          .describe("Which way the zone may move water: \"inflow\" only adds (below its "
                    "target), \"outflow\" only removes (above it), \"both\" either. A zone "
                    "that feeds a steady through-flow needs one way only; one that may do both "
                    "chases its reading's step-to-step noise, adding a row at rest on one step "
                    "and taking the highest particles on the next (docs/method.md, section 13)."),
      key("level_zones[].sensor", string, "-")
          .defaults("\"\"")
          .describe("A [[level_gauges]] name: the level the zone holds is the one that gauge "
                    "reads, not its own reading. From ramp_time on, the zone steers its own "
                    "reading to level + trim (`sensor_trim`: by default trim += (dt / "
                    "sensor_time) (level - gauge)); the "
                    "trim takes out a steady difference between the zone's reading and the "
                    "water beyond it, which the zone's added and damped water can make (a 3D "
                    "zone: validation/README.md). (\"\": the zone's own reading.)"),
      key("level_zones[].sensor_time", real, "s")
          .defaults("1.0")
          .range(above(0))
          .describe("With `sensor`: the trim's integral time (\"integral\") or averaging time "
                    "(\"offset\"). Longer than the time a change in the zone takes to reach the "
                    "gauge (a long wave's transit), or the loop overshoots; shorter than the time "
                    "to steady state."),
      key("level_zones[].sensor_trim", string, "-")
          .defaults("\"integral\"")
          .choices(choice_names<LevelSensorTrim>())
          .describe("With `sensor`: how the trim follows the gauge from ramp_time on. "
                    "\"integral\": trim += (dt / sensor_time) (level - gauge), a loop through "
                    "the basin: a surge at the gauge after the ramp winds the trim up, and it "
                    "overshoots. \"offset\": the trim is the difference of the zone's own "
                    "reading and the gauge's, averaged over sensor_time, trim += (1 - exp(-dt / "
                    "sensor_time)) ((reading - gauge) - trim): the steady difference between "
                    "the two readings of the same water level, which does not depend on the "
                    "level the zone holds, so a transient is forgotten, not wound up "
                    "(docs/method.md, section 13)."),

      key("outlets[].name", string, "-")
          .required()
          .pattern(name_pattern)
          .describe("Outlet name, unique among the outlets."),
      key("outlets[].lo", real_vector, "m")
          .required()
          .describe("Lower corner of the buffer; inside the domain."),
      key("outlets[].hi", real_vector, "m")
          .required()
          .describe("Upper corner of the buffer, greater than lo; its last coordinate is the "
                    "face the water leaves through, at least a kernel support (2 h) above lo."),
      key("outlets[].pressure", string, "-")
          .defaults("\"extrapolated\"")
          .choices(choice_names<OutletPressure>())
          .describe("Pressure of the buffer's water: \"extrapolated\", the pressure above the "
                    "face continued linearly through it (its slope fitted over a kernel support "
                    "above the face, the last step's), so that P = 0 sits on the face; "
                    "\"zero\", P = 0 in the whole buffer, which puts the zero about half a "
                    "spacing below the face."),

      key("level_gauges[].name", string, "-")
          .required()
          .pattern(name_pattern)
          .describe("Gauge name, unique among the level gauges."),
      key("level_gauges[].x", real, "m")
          .required()
          .describe("Position of the gauge along x; the column must lie inside the domain."),
      key("level_gauges[].width", real, "m")
          .defaults("0.0")
          .range(at_least(0))
          .describe("Base of the gauge's triangular window along x; 0: 4 dx."),
      key("level_gauges[].measure", string, "-")
          .defaults("\"volume\"")
          .choices(choice_names<LevelMeasure>())
          .describe(level_measure),

      key("markers.spacing", real, "m")
          .optional()
          .range(above(0))
          .describe("Spacing of the marker lattice filling the porous region; unset: no lattice "
                    "(gauges only)."),
      key("markers.min_prism_depth", real, "m")
          .optional()
          .range(above(0))
          .describe("The heave prism's least depth: a marker whose prism (from it up to its "
                    "region's top) is shallower has no prism reading and stays fixed. A layer "
                    "thinner than a grain is loose grains at the face, not a body of soil whose "
                    "buoyant weight the seepage force must lift (Terzaghi's prism is D deep, D/2 "
                    "wide); there the pointwise criteria judge. Unset: the D50 of the marker's "
                    "porous region (one grain). Less than the markers' region's height."),
      key("markers.porous", integer, "-")
          .defaults("0")
          .range(closed(0, int_max))
          .describe("Index of the [[porous]] region the markers fill (from 0)."),
      key("markers.interpolation", string, "-")
          .defaults("\"shepard\"")
          .choices(choice_names<MarkerInterpolation>())
          .describe(
              "Interpolation that decides the state: \"eq14\", the paper's sum_j phi_j "
              "W_ij m_j/rho_j (low where the support is not full: at the mound's floor and "
              "under the caisson), or \"shepard\", the same divided by sum_j W_ij m_j/rho_j."),
      key("markers.gradient", string, "-")
          .defaults("\"symmetric\"")
          .choices(choice_names<MarkerGradient>())
          .describe("Hydraulic gradient on the water particles: \"symmetric\", the paper's eq. 12, "
                    "or \"corrected\", the kernel-gradient-corrected difference (exact for a "
                    "linear head)."),
      key("markers.criterion", string, "-")
          .defaults("\"magnitude\"")
          .choices(choice_names<PipingCriterion>())
          .describe("Which gradient decides piping (a marker is movable when it exceeds i_c = "
                    "(Gs - 1)(1 - eps)): \"magnitude\", the paper's |i| in any direction; "
                    "\"upward\", Terzaghi's reading, the upward component -dh/dz of the seepage "
                    "gradient (the vertical seepage force against the grains' buoyant weight); "
                    "\"heave_prism\", Terzaghi's heave of a prism: the mean upward gradient "
                    "(h - h_exit)/d over the vertical of depth d from the marker to its region's "
                    "top, h_exit the head of the open water beyond it (a factor of safety below "
                    "1); no reading under a solid (docs/method.md, section 13)."),
      key("markers.specific_gravity", real, "-")
          .optional()
          .range(above(1))
          .describe("Specific gravity Gs of the grains, for i_c; required with markers or gauges."),
      key("markers.interval", real, "s")
          .defaults("0.05")
          .range(above(0))
          .describe("Time between marker samples."),
      key("markers.averaging_time", real, "s")
          .defaults("0.0")
          .range(at_least(0))
          .describe("0: each sample is the instant's fields (the paper's reading). > 0: the "
                    "fields are averaged over every step with an exponential window of this "
                    "time constant, and the state is decided on the average: the ISPH pressure "
                    "of moving water carries step-to-step noise (about 1 kPa in the 2D Kasama "
                    "flume at dx = 2 cm) that the grains do not feel (docs/method.md, section "
                    "13)."),

      key("gauges[].name", string, "-")
          .required()
          .pattern(name_pattern)
          .describe("Gauge name, unique among the gauges."),
      key("gauges[].position", real_vector, "m")
          .required()
          .describe("Gauge location; inside a porous region."),
  };
}

// The drag_law choices other than "custom"; the drag_law description quotes the same numbers.
const std::vector<NamedDragLaw> drag_laws = {
    {DragConstants::irmay, 100.0, 1.1},
    {DragConstants::ergun, 150.0, 1.75},
    {DragConstants::van_gent, 1000.0, 1.1},
};

// The schemes of solver.scheme. "robust" is the schema's defaults; the others name what differs.
using PresetKeys = std::vector<std::pair<std::string_view, std::string_view>>;

// The former defaults, under which the steady seepage cases and the stability sweeps were
// measured before the robust set; `changes` replaced or added.
PresetKeys steady_keys(const PresetKeys& changes = {}) {
  PresetKeys keys = {{"solver.shifting", "\"none\""},
                     {"solver.alpha_near_surface", "\"off\""},
                     {"solver.surface_neighbor_fraction", "0"},
                     {"solver.wall_flux", "\"radial\""},
                     {"solver.wall_contact", "\"none\""},
                     {"solver.negative_pressure", "\"allowed\""},
                     {"solver.surface_detection", "\"number_density\""},
                     {"solver.artificial_viscosity", "0"},
                     {"solver.density_relaxation_step", "\"step\""}};
  for (const auto& change : changes) {
    auto at = std::find_if(keys.begin(), keys.end(),
                           [&](const auto& k) { return k.first == change.first; });
    if (at != keys.end())
      at->second = change.second;
    else
      keys.push_back(change);
  }
  return keys;
}

const std::vector<SchemePreset> presets = {
    {SchemePresetName::robust,
     "the defaults: for free-surface flow from still water to the dam break and its wall impact "
     "(docs/method.md, section 4): fickian shifting, normal wall flux, wall contact, no tension, "
     "the position-divergence surface test with the neighbor count, the density term where "
     "surface water is compressed and at the nominal step, artificial viscosity C = 0.02",
     {}},
    {SchemePresetName::steady,
     "the former defaults, under which the steady seepage cases were first validated: no "
     "shifting, radial wall flux, tension allowed, the number-density surface test, no "
     "artificial viscosity, the density term at the step's own dt",
     steady_keys()},
    {SchemePresetName::paper,
     "Goda & Asai's literal settings: symmetric gradient, the density term everywhere, the rest "
     "as steady",
     steady_keys(
         {{"solver.pressure_gradient", "\"symmetric\""}, {"solver.alpha_near_surface", "\"on\""}})},
};

std::string md_cell(std::string_view text) {
  // A '|' would end the table cell.
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string code(std::string_view text) {
  return "`" + std::string(text) + "`";
}

std::string default_cell(const SchemaKey& key) {
  switch (key.presence) {
  case Presence::required:
    return "required";
  case Presence::optional:
    return "unset";
  case Presence::conditional:
    return "required if " + code(key.required_when);
  case Presence::defaulted:
    break;
  }
  if (key.default_value_3d.empty()) return code(key.default_value);
  return code(key.default_value) + " (2D), " + code(key.default_value_3d) + " (3D)";
}

std::string unit_cell(const SchemaKey& key) {
  return key.unit == "-" ? std::string("-") : code(key.unit);
}

} // namespace

std::string_view SchemaKey::section() const {
  const auto end = path.find_first_of(".[");
  return path.substr(0, end);
}

std::string_view SchemaKey::name() const {
  return path.substr(path.rfind('.') + 1);
}

const std::vector<SchemaSection>& scene_sections() {
  static const std::vector<SchemaSection> sections = make_sections();
  return sections;
}

const NamedDragLaw* find_drag_law(DragConstants constants) {
  for (const auto& law : drag_laws)
    if (law.constants == constants) return &law;
  return nullptr;
}

const std::vector<NamedDragLaw>& named_drag_laws() {
  return drag_laws;
}

const SchemePreset& scheme_preset(SchemePresetName scheme) {
  for (const auto& p : presets)
    if (p.scheme == scheme) return p;
  throw std::logic_error("scene schema: no preset for solver.scheme = " + name_of(scheme));
}

const std::vector<SchemePreset>& scheme_presets() {
  return presets;
}

const std::vector<SchemaKey>& scene_schema() {
  static const std::vector<SchemaKey> keys = make_keys();
  return keys;
}

std::vector<const SchemaKey*> schema_keys(std::string_view section) {
  std::vector<const SchemaKey*> keys;
  for (const auto& key : scene_schema())
    if (key.section() == section) keys.push_back(&key);
  return keys;
}

const SchemaSection* find_schema_section(std::string_view section) {
  for (const auto& s : scene_sections())
    if (s.name == section) return &s;
  return nullptr;
}

const SchemaKey* find_schema_key(std::string_view section, std::string_view name) {
  for (const auto& key : scene_schema())
    if (key.section() == section && key.name() == name) return &key;
  return nullptr;
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string schema_type_text(const SchemaKey& key) {
  switch (key.type) {
  case SchemaType::real:
    return "float";
  case SchemaType::integer:
    return "integer";
  case SchemaType::string:
    return "string";
  case SchemaType::boolean:
    return "bool";
  case SchemaType::real_vector:
    return "float[dim]";
  case SchemaType::bool_vector:
    return "bool[dim]";
  case SchemaType::string_list:
    return "string[]";
  case SchemaType::point_list:
    return "float[2][]";
  }
  return "?";
}

std::string schema_allowed_text(const SchemaKey& key) {
  if (!key.choices.empty()) {
    const bool quoted = key.type == SchemaType::string || key.type == SchemaType::string_list;
    std::string list;
    for (std::size_t i = 0; i < key.choices.size(); ++i) {
      if (i > 0) list += (key.choices.size() == 2 ? " or " : ", ");
      list += quoted ? "\"" + std::string(key.choices[i]) + "\"" : std::string(key.choices[i]);
    }
    const std::string prefix = key.type == SchemaType::string_list ? "each " : "";
    return prefix + (key.choices.size() == 2 ? list : "one of " + list);
  }
  if (!key.pattern.empty()) return "matching " + std::string(key.pattern);
  if (key.type == SchemaType::point_list) return "at least 3 points";
  const SchemaRange& r = key.range;
  const bool has_lo = std::isfinite(r.lo);
  const bool has_hi = std::isfinite(r.hi);
  if (has_lo && has_hi)
    return "in " + std::string(r.lo_open ? "(" : "[") + format_number(r.lo) + ", " +
           format_number(r.hi) + (r.hi_open ? ")" : "]");
  if (has_lo) return (r.lo_open ? "> " : ">= ") + format_number(r.lo);
  if (has_hi) return (r.hi_open ? "< " : "<= ") + format_number(r.hi);
  return "";
}

std::string_view scene_example_toml() {
  return R"(# A 2D dam break: a water column collapses into still water over a rubble mound.
[scene]
name = "dam_break"
title = "2D dam break over a porous mound, column 0.25 m x 0.5 m"
dimension = 2

[domain]
lo = [0.0, 0.0]
hi = [1.0, 0.6]

[discretisation]
dx = 0.01
h_over_dx = 1.2
kernel = "cubic_spline"

[[fluid]]
shape = "box"
lo = [0.0, 0.0]
hi = [0.25, 0.5]

[[fluid]]
shape = "box"
lo = [0.4, 0.0]
hi = [1.0, 0.15]

[[porous]]
shape = "polygon"
vertices = [[0.6, 0.0], [0.9, 0.0], [0.8, 0.1], [0.7, 0.1]]
porosity = 0.45
d50 = 0.01
drag_law = "irmay"

[walls]
faces = ["x-", "x+", "y-"]

[physics]
gravity = [0.0, -9.81]
nu = 1e-6
added_mass_coefficient = 0.34

[solver]
alpha = 0.01
shifting = "fickian"
drag_treatment = "implicit"

[ppe]
backend = "cholmod"

[time]
t_end = 1.0
cfl = 0.2

[output]
interval = 0.05
probe_interval = 0.001

[[probes]]
name = "left_wall"
position = [0.005, 0.1]
)";
}

std::string scene_schema_markdown() {
  std::ostringstream md;
  md << "# Scene files\n\n"
     << "<!-- Generated from solver/src/scene_schema.cpp; do not edit. Regenerate with:\n"
     << "     seepsph schema > docs/scenes.md -->\n\n"
     << "A scene file is a [TOML](https://toml.io) file that describes one run completely. "
        "The solver validates every key before it allocates anything and stores the scene text "
        "in the run file, so a run can always be traced back to its input.\n\n"
     << "## Structure\n\n"
     << "Each section below is a TOML table (`[section]`); `[[fluid]]`, `[[porous]]` and "
        "`[[probes]]` are arrays of tables and may appear several times. All quantities are in SI "
        "units. "
        "Arrays typed `float[dim]` have one number per dimension (x, y in 2D; x, y, z in 3D). "
        "Integers are accepted where floats are expected, but strings and booleans are not. "
        "Keys not listed here are errors, so a typo cannot silently fall back to a default.\n\n"
     << "An example:\n\n"
     << "```toml\n"
     << scene_example_toml() << "```\n\n";

  for (const auto& section : scene_sections()) {
    md << "## " << (section.array_of_tables ? "[[" : "[") << section.name
       << (section.array_of_tables ? "]]" : "]") << "\n\n"
       << section.description << "\n\n"
       << "| key | type | unit | default | allowed | description |\n"
       << "|---|---|---|---|---|---|\n";
    for (const SchemaKey* key : schema_keys(section.name)) {
      // Patterns are shown as code so markdown leaves their brackets and underscores alone.
      const std::string allowed =
          key->pattern.empty() ? schema_allowed_text(*key) : "matching " + code(key->pattern);
      md << "| " << code(key->name()) << " | " << code(schema_type_text(*key)) << " | "
         << unit_cell(*key) << " | " << md_cell(default_cell(*key)) << " | "
         << (allowed.empty() ? std::string("any") : md_cell(allowed)) << " | "
         << md_cell(key->description) << " |\n";
    }
    md << "\n";
  }

  md << "## Checks across keys\n\n"
     << "Besides the type and range of each key, a scene is refused when:\n\n"
     << "- `domain.hi` is not greater than `domain.lo` in every direction;\n"
     << "- a fluid or porous region or a probe lies outside the domain, or a fluid or porous "
        "region contains no point of the lattice domain.lo + (i + 1/2) dx (`empty region`);\n"
     << "- a polygon region has fewer than 3 vertices or zero area;\n"
     << "- two porous regions overlap (boxes are compared exactly; where a polygon is involved, "
        "the lattice points of the later region are tested against the earlier one);\n"
     << "- `alpha_c` or `beta_c` of a porous region is missing with `drag_law = \"custom\"`, or "
        "given with a named law;\n"
     << "- two probes have the same name;\n"
     << "- a wall face is a z face in 2D, is listed twice, or lies on a periodic direction;\n"
     << "- the estimated particle count (fluid volume / dx^dim, counting water inside a porous "
        "region at porosity times that density, plus wall layers) exceeds "
        "`output.max_particles`;\n"
     << "- a fixed `time.dt` exceeds the force limit `force_number * sqrt(h / |g|)` (when "
        "|g| > 0) or the viscous limit `viscous_number * h^2 / nu` (when nu > 0), with "
        "h = h_over_dx * dx (`unstable dt`).\n\n"
     << "Errors are one line: `<file>: <key.path> = <value as written>: <what is allowed>`, "
        "for example `scenes/tank.toml: discretisation.dx = -0.01: must be > 0`. Entries of "
        "arrays of tables are numbered from 0: `fluid[1].lo`. TOML syntax errors read "
        "`<file>:<line>:<column>: syntax error: <description>`.\n\n"
     << "## Overrides\n\n"
     << "`--set key.path=value` changes one key of the scene file for one run, for example "
        "`--set solver.alpha=0.1` or `--set ppe.backend=\"cg_jacobi\"`. The value is TOML; "
        "string keys also take a bare word (`--set ppe.backend=cg_jacobi`). A missing section "
        "is created. Entries of `[[fluid]]`, `[[porous]]` and `[[probes]]` cannot be overridden. "
        "The stored "
        "scene text is then the re-serialised scene, headed by a comment listing the "
        "overrides.\n\n"
     << "## Exit codes\n\n"
     << "| code | meaning |\n"
     << "|---|---|\n"
     << "| 0 | the run completed |\n"
     << "| 2 | bad input: scene file, override or command line (the message says which key) |\n"
     << "| 3 | the simulation diverged |\n";
  return md.str();
}

} // namespace seep
