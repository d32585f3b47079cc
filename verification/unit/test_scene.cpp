// Scene parsing and validation: valid scenes, one test per class of bad input, overrides, and the
// generated docs/scenes.md.
#include "seep/scene.hpp"
#include "seep/scene_schema.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace {

const std::string kFile = "scenes/tank.toml";

// A valid 2D scene; error tests change one thing in it.
const std::string kScene2D = R"([scene]
name = "tank"
dimension = 2

[domain]
lo = [0.0, 0.0]
hi = [1.0, 0.5]

[discretisation]
dx = 0.01

[[fluid]]
lo = [0.0, 0.0]
hi = [0.5, 0.3]

[walls]
faces = ["x-", "x+", "y-"]

[time]
t_end = 0.5

[[probes]]
name = "p0"
position = [0.25, 0.1]
)";

const std::string kScene3D = R"([scene]
name = "box3d"
title = "3D box, periodic in y"
dimension = 3

[domain]
lo = [0.0, 0.0, 0.0]
hi = [1.0, 0.5, 0.8]
periodic = [false, true, false]

[discretisation]
dx = 0.05
h_over_dx = 1.5
kernel = "wendland_c2"

[[fluid]]
shape = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.5, 0.5, 0.4]

[[porous]]
lo = [0.2, 0.0, 0.0]
hi = [0.6, 0.5, 0.2]
porosity = 0.4
d50 = 0.02
drag_law = "ergun"

[walls]
faces = ["x-", "x+", "z-"]
layers = 2

[physics]
rho = 998.2
nu = 0
added_mass_coefficient = 0.5

[solver]
alpha = 0.1
beta = 0.9
pressure_gradient = "symmetric"
eddy_viscosity = "smagorinsky"
smagorinsky_cs = 0.15
shifting = "fickian"
shifting_coefficient = 1
porosity_profile = "smoothed"
drag_treatment = "explicit"

[ppe]
backend = "cg_ichol"
tolerance = 1e-6
max_iterations = 200

[time]
t_end = 2
dt = 0.001
cfl = 0.3
viscous_number = 0.1
force_number = 0.2
velocity_scale = 3.0
max_steps = 5000

[output]
interval = 0.5
probe_interval = 0.01
head_datum = 0.1
max_particles = 100000

[[probes]]
name = "left"
position = [0.2, 0.25, 0.1]

[[probes]]
name = "right"
position = [0.8, 0.25, 0.1]
)";

// Porous regions for kScene2D (domain [0, 1] x [0, 0.5], fluid [0, 0.5] x [0, 0.3]): a box with
// the default law, a trapezoid touching it only at (0.3, 0), a dry custom box and a van_gent box.
const std::string kPorous2D = R"(
[[porous]]
lo = [0.1, 0.0]
hi = [0.3, 0.1]
porosity = 0.4
d50 = 0.02

[[porous]]
shape = "polygon"
vertices = [[0.3, 0.0], [0.6, 0.0], [0.5, 0.1], [0.4, 0.1]]
porosity = 0.45
d50 = 0.01
drag_law = "ergun"
drag_form = "head_loss"

[[porous]]
shape = "box"
lo = [0.7, 0.0]
hi = [1.0, 0.05]
porosity = 1
d50 = 0.005
drag_law = "custom"
alpha_c = 200
beta_c = 0

[[porous]]
lo = [0.6, 0.4]
hi = [0.8, 0.5]
porosity = 0.3
d50 = 0.1
drag_law = "van_gent"
)";

// kScene2D with one porous box; error tests change one thing in it.
const std::string kPorousBox = R"(
[[porous]]
lo = [0.1, 0.0]
hi = [0.3, 0.1]
porosity = 0.4
d50 = 0.02
)";

// Replaces the first `from` in text; a missing `from` fails the test so no case passes vacuously.
std::string replaced(std::string text, std::string_view from, std::string_view to) {
  const std::size_t pos = text.find(from);
  if (pos == std::string::npos) {
    ADD_FAILURE() << "test scene has no \"" << from << "\"";
    return text;
  }
  return text.replace(pos, from.size(), to);
}

std::string error_of_text(const std::string& text) {
  try {
    seep::parse_scene(text, kFile);
  } catch (const seep::SceneError& error) {
    return error.what();
  }
  ADD_FAILURE() << "scene parsed; expected a SceneError";
  return {};
}

void expect_contains(const std::string& text, std::initializer_list<std::string_view> parts) {
  for (std::string_view part : parts)
    EXPECT_NE(text.find(part), std::string::npos) << "expected \"" << part << "\" in: " << text;
}

// Error messages are one line holding every part.
void expect_message(const std::string& message, std::initializer_list<std::string_view> parts) {
  EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
  expect_contains(message, parts);
}

// Parsing text fails with a one-line message that starts with the file and holds every part.
void expect_error(const std::string& text, std::initializer_list<std::string_view> parts) {
  const std::string message = error_of_text(text);
  EXPECT_EQ(message.rfind(kFile + ": ", 0), 0u) << "does not start with the file: " << message;
  expect_message(message, parts);
}

std::string write_temp_scene(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::path(testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of_overrides(const std::string& path, const std::vector<std::string>& overrides) {
  try {
    seep::load_scene(path, overrides);
  } catch (const seep::SceneError& error) {
    return error.what();
  }
  ADD_FAILURE() << "scene loaded; expected a SceneError";
  return {};
}

// Every field but text and source_path, which legitimately differ between equal scenes.
void expect_same_scene(const seep::Scene& a, const seep::Scene& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.title, b.title);
  EXPECT_EQ(a.dim, b.dim);
  EXPECT_EQ(a.domain_lo, b.domain_lo);
  EXPECT_EQ(a.domain_hi, b.domain_hi);
  EXPECT_EQ(a.periodic, b.periodic);
  EXPECT_EQ(a.dx, b.dx);
  EXPECT_EQ(a.h_over_dx, b.h_over_dx);
  EXPECT_EQ(a.kernel, b.kernel);
  ASSERT_EQ(a.fluid.size(), b.fluid.size());
  for (std::size_t i = 0; i < a.fluid.size(); ++i) {
    EXPECT_EQ(a.fluid[i].shape, b.fluid[i].shape);
    EXPECT_EQ(a.fluid[i].lo, b.fluid[i].lo);
    EXPECT_EQ(a.fluid[i].hi, b.fluid[i].hi);
    EXPECT_EQ(a.fluid[i].vertices, b.fluid[i].vertices);
  }
  ASSERT_EQ(a.porous.size(), b.porous.size());
  for (std::size_t i = 0; i < a.porous.size(); ++i) {
    EXPECT_EQ(a.porous[i].region.shape, b.porous[i].region.shape);
    EXPECT_EQ(a.porous[i].region.lo, b.porous[i].region.lo);
    EXPECT_EQ(a.porous[i].region.hi, b.porous[i].region.hi);
    EXPECT_EQ(a.porous[i].region.vertices, b.porous[i].region.vertices);
    EXPECT_EQ(a.porous[i].porosity, b.porous[i].porosity);
    EXPECT_EQ(a.porous[i].d50, b.porous[i].d50);
    EXPECT_EQ(a.porous[i].drag_law, b.porous[i].drag_law);
    EXPECT_EQ(a.porous[i].alpha_c, b.porous[i].alpha_c);
    EXPECT_EQ(a.porous[i].beta_c, b.porous[i].beta_c);
    EXPECT_EQ(a.porous[i].drag_form, b.porous[i].drag_form);
  }
  EXPECT_EQ(a.wall_faces, b.wall_faces);
  EXPECT_EQ(a.wall_layers, b.wall_layers);
  EXPECT_EQ(a.gravity, b.gravity);
  EXPECT_EQ(a.rho, b.rho);
  EXPECT_EQ(a.nu, b.nu);
  EXPECT_EQ(a.added_mass_coefficient, b.added_mass_coefficient);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.beta, b.beta);
  EXPECT_EQ(a.pressure_gradient, b.pressure_gradient);
  EXPECT_EQ(a.eddy_viscosity, b.eddy_viscosity);
  EXPECT_EQ(a.smagorinsky_cs, b.smagorinsky_cs);
  EXPECT_EQ(a.artificial_viscosity, b.artificial_viscosity);
  EXPECT_EQ(a.shifting, b.shifting);
  EXPECT_EQ(a.shifting_coefficient, b.shifting_coefficient);
  EXPECT_EQ(a.porosity_profile, b.porosity_profile);
  EXPECT_EQ(a.drag_treatment, b.drag_treatment);
  EXPECT_EQ(a.alpha_at_porosity_jumps, b.alpha_at_porosity_jumps);
  EXPECT_EQ(a.alpha_near_surface, b.alpha_near_surface);
  EXPECT_EQ(a.wall_flux, b.wall_flux);
  EXPECT_EQ(a.projection_positions, b.projection_positions);
  EXPECT_EQ(a.mound_advection, b.mound_advection);
  EXPECT_EQ(a.time_scheme, b.time_scheme);
  EXPECT_EQ(a.remeshing, b.remeshing);
  EXPECT_EQ(a.remesh_interval, b.remesh_interval);
  EXPECT_EQ(a.velocity_divergence, b.velocity_divergence);
  EXPECT_EQ(a.laplacian_normalisation, b.laplacian_normalisation);
  EXPECT_EQ(a.ppe_backend, b.ppe_backend);
  EXPECT_EQ(a.ppe_tolerance, b.ppe_tolerance);
  EXPECT_EQ(a.ppe_max_iterations, b.ppe_max_iterations);
  EXPECT_EQ(a.ppe_amg_aggressive_levels, b.ppe_amg_aggressive_levels);
  EXPECT_EQ(a.t_end, b.t_end);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.cfl, b.cfl);
  EXPECT_EQ(a.viscous_number, b.viscous_number);
  EXPECT_EQ(a.force_number, b.force_number);
  EXPECT_EQ(a.velocity_scale, b.velocity_scale);
  EXPECT_EQ(a.max_steps, b.max_steps);
  EXPECT_EQ(a.output_interval, b.output_interval);
  EXPECT_EQ(a.probe_interval, b.probe_interval);
  EXPECT_EQ(a.head_datum, b.head_datum);
  EXPECT_EQ(a.max_particles, b.max_particles);
  ASSERT_EQ(a.probes.size(), b.probes.size());
  for (std::size_t i = 0; i < a.probes.size(); ++i) {
    EXPECT_EQ(a.probes[i].name, b.probes[i].name);
    EXPECT_EQ(a.probes[i].position, b.probes[i].position);
  }
}

// ---------------------------------------------------------------------------------------------
// Valid scenes

TEST(SceneParse, Valid2DSceneGetsValuesAndDefaults) {
  const seep::Scene s = seep::parse_scene(kScene2D, kFile);
  EXPECT_EQ(s.source_path, kFile);
  EXPECT_EQ(s.text, kScene2D);
  EXPECT_EQ(s.name, "tank");
  EXPECT_EQ(s.dim, 2);
  EXPECT_EQ(s.domain_lo, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(s.domain_hi, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(s.dx, 0.01);
  ASSERT_EQ(s.fluid.size(), 1u);
  EXPECT_EQ(s.fluid[0].shape, seep::Region::Shape::box);
  EXPECT_EQ(s.fluid[0].lo, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(s.fluid[0].hi, (std::vector<double>{0.5, 0.3}));
  EXPECT_EQ(s.wall_faces, (std::vector<std::string>{"x-", "x+", "y-"}));
  EXPECT_EQ(s.t_end, 0.5);
  ASSERT_EQ(s.probes.size(), 1u);
  EXPECT_EQ(s.probes[0].name, "p0");
  EXPECT_EQ(s.probes[0].position, (std::vector<double>{0.25, 0.1}));
  EXPECT_TRUE(s.porous.empty());

  // Defaults: dimension-dependent ones explicitly, the rest must agree with Scene's initialisers.
  EXPECT_EQ(s.title, "");
  EXPECT_EQ(s.periodic, (std::vector<bool>{false, false}));
  EXPECT_EQ(s.gravity, (std::vector<double>{0.0, -9.81}));
  EXPECT_FALSE(s.dt.has_value());
  EXPECT_FALSE(s.velocity_scale.has_value());
  const seep::Scene d;
  EXPECT_EQ(s.h_over_dx, d.h_over_dx);
  EXPECT_EQ(s.kernel, d.kernel);
  EXPECT_EQ(s.wall_layers, d.wall_layers);
  EXPECT_EQ(s.rho, d.rho);
  EXPECT_EQ(s.nu, d.nu);
  EXPECT_EQ(s.added_mass_coefficient, d.added_mass_coefficient);
  EXPECT_EQ(s.alpha, d.alpha);
  EXPECT_EQ(s.beta, d.beta);
  EXPECT_EQ(s.pressure_gradient, d.pressure_gradient);
  EXPECT_EQ(s.eddy_viscosity, d.eddy_viscosity);
  EXPECT_EQ(s.smagorinsky_cs, d.smagorinsky_cs);
  EXPECT_EQ(s.artificial_viscosity, d.artificial_viscosity);
  EXPECT_EQ(s.shifting, d.shifting);
  EXPECT_EQ(s.shifting_coefficient, d.shifting_coefficient);
  EXPECT_EQ(s.porosity_profile, d.porosity_profile);
  EXPECT_EQ(s.drag_treatment, d.drag_treatment);
  EXPECT_EQ(s.alpha_at_porosity_jumps, d.alpha_at_porosity_jumps);
  EXPECT_EQ(s.alpha_near_surface, d.alpha_near_surface);
  EXPECT_EQ(s.wall_flux, d.wall_flux);
  EXPECT_EQ(s.projection_positions, d.projection_positions);
  EXPECT_EQ(s.mound_advection, d.mound_advection);
  EXPECT_EQ(s.time_scheme, d.time_scheme);
  EXPECT_EQ(s.remeshing, d.remeshing);
  EXPECT_EQ(s.remesh_interval, d.remesh_interval);
  EXPECT_EQ(s.velocity_divergence, d.velocity_divergence);
  EXPECT_EQ(s.laplacian_normalisation, d.laplacian_normalisation);
  EXPECT_EQ(s.ppe_backend, d.ppe_backend);
  EXPECT_EQ(s.ppe_tolerance, d.ppe_tolerance);
  EXPECT_EQ(s.ppe_max_iterations, d.ppe_max_iterations);
  EXPECT_EQ(s.ppe_amg_aggressive_levels, d.ppe_amg_aggressive_levels);
  EXPECT_EQ(s.cfl, d.cfl);
  EXPECT_EQ(s.viscous_number, d.viscous_number);
  EXPECT_EQ(s.force_number, d.force_number);
  EXPECT_EQ(s.max_steps, d.max_steps);
  EXPECT_EQ(s.output_interval, d.output_interval);
  EXPECT_EQ(s.probe_interval, d.probe_interval);
  EXPECT_EQ(s.head_datum, d.head_datum);
  EXPECT_EQ(s.max_particles, d.max_particles);
}

TEST(SceneParse, Valid3DSceneGetsEveryValue) {
  const seep::Scene s = seep::parse_scene(kScene3D, "box3d.toml");
  EXPECT_EQ(s.name, "box3d");
  EXPECT_EQ(s.title, "3D box, periodic in y");
  EXPECT_EQ(s.dim, 3);
  EXPECT_EQ(s.domain_hi, (std::vector<double>{1.0, 0.5, 0.8}));
  EXPECT_EQ(s.periodic, (std::vector<bool>{false, true, false}));
  EXPECT_EQ(s.dx, 0.05);
  EXPECT_EQ(s.h_over_dx, 1.5);
  EXPECT_EQ(s.kernel, seep::KernelType::wendland_c2);
  ASSERT_EQ(s.fluid.size(), 1u);
  EXPECT_EQ(s.fluid[0].hi, (std::vector<double>{0.5, 0.5, 0.4}));
  EXPECT_EQ(s.wall_faces, (std::vector<std::string>{"x-", "x+", "z-"}));
  EXPECT_EQ(s.wall_layers, 2);
  EXPECT_EQ(s.gravity, (std::vector<double>{0.0, 0.0, -9.81})); // the 3D default
  EXPECT_EQ(s.ppe_amg_aggressive_levels, 1);                    // the 3D default (0 in 2D)
  EXPECT_EQ(s.rho, 998.2);
  EXPECT_EQ(s.nu, 0.0);
  EXPECT_EQ(s.added_mass_coefficient, 0.5);
  ASSERT_EQ(s.porous.size(), 1u);
  EXPECT_EQ(s.porous[0].region.shape, seep::Region::Shape::box);
  EXPECT_EQ(s.porous[0].region.lo, (std::vector<double>{0.2, 0.0, 0.0}));
  EXPECT_EQ(s.porous[0].region.hi, (std::vector<double>{0.6, 0.5, 0.2}));
  EXPECT_EQ(s.porous[0].porosity, 0.4);
  EXPECT_EQ(s.porous[0].d50, 0.02);
  EXPECT_EQ(s.porous[0].drag_law, seep::DragConstants::ergun);
  EXPECT_EQ(s.porous[0].alpha_c, 150.0);
  EXPECT_EQ(s.porous[0].beta_c, 1.75);
  EXPECT_EQ(s.alpha, 0.1);
  EXPECT_EQ(s.beta, 0.9);
  EXPECT_EQ(s.pressure_gradient, seep::PressureGradientForm::symmetric);
  EXPECT_EQ(s.eddy_viscosity, seep::EddyViscosity::smagorinsky);
  EXPECT_EQ(s.smagorinsky_cs, 0.15);
  EXPECT_EQ(s.shifting, seep::ShiftingRule::fickian);
  EXPECT_EQ(s.shifting_coefficient, 1.0);
  EXPECT_EQ(s.porosity_profile, seep::PorosityProfile::smoothed);
  EXPECT_EQ(s.drag_treatment, seep::DragTreatment::explicit_);
  EXPECT_EQ(s.ppe_backend, seep::PpeBackend::cg_ichol);
  EXPECT_EQ(s.ppe_tolerance, 1e-6);
  EXPECT_EQ(s.ppe_max_iterations, 200);
  EXPECT_EQ(s.t_end, 2.0);
  EXPECT_EQ(s.dt, 0.001);
  EXPECT_EQ(s.cfl, 0.3);
  EXPECT_EQ(s.viscous_number, 0.1);
  EXPECT_EQ(s.force_number, 0.2);
  EXPECT_EQ(s.velocity_scale, 3.0);
  EXPECT_EQ(s.max_steps, 5000);
  EXPECT_EQ(s.output_interval, 0.5);
  EXPECT_EQ(s.probe_interval, 0.01);
  EXPECT_EQ(s.head_datum, 0.1);
  EXPECT_EQ(s.max_particles, 100000);
  ASSERT_EQ(s.probes.size(), 2u);
  EXPECT_EQ(s.probes[1].name, "right");
  EXPECT_EQ(s.probes[1].position, (std::vector<double>{0.8, 0.25, 0.1}));
}

TEST(SceneParse, IntegersAreAcceptedAsFloats) {
  std::string text = replaced(kScene2D, "hi = [1.0, 0.5]", "hi = [2, 1]");
  text = replaced(text, "t_end = 0.5", "t_end = 3");
  const seep::Scene s = seep::parse_scene(text, kFile);
  EXPECT_EQ(s.domain_hi, (std::vector<double>{2.0, 1.0}));
  EXPECT_EQ(s.t_end, 3.0);
}

TEST(SceneParse, PolygonRegion) {
  const std::string text =
      replaced(kScene2D, "lo = [0.0, 0.0]\nhi = [0.5, 0.3]",
               "shape = \"polygon\"\nvertices = [[0.0, 0.0], [0.5, 0.0], [0.0, 0.3]]");
  const seep::Scene s = seep::parse_scene(text, kFile);
  ASSERT_EQ(s.fluid.size(), 1u);
  EXPECT_EQ(s.fluid[0].shape, seep::Region::Shape::polygon);
  using Point = std::array<double, 2>;
  EXPECT_EQ(s.fluid[0].vertices, (std::vector<Point>{{0.0, 0.0}, {0.5, 0.0}, {0.0, 0.3}}));
}

TEST(SceneParse, PorousRegions) {
  const seep::Scene s = seep::parse_scene(kScene2D + kPorous2D, kFile);
  ASSERT_EQ(s.porous.size(), 4u);
  using Point = std::array<double, 2>;

  // Defaults: shape "box", drag_law "irmay" with its constants, as PorousRegion's initialisers.
  const seep::PorousRegion d;
  const seep::PorousRegion& box = s.porous[0];
  EXPECT_EQ(box.region.shape, seep::Region::Shape::box);
  EXPECT_EQ(box.region.lo, (std::vector<double>{0.1, 0.0}));
  EXPECT_EQ(box.region.hi, (std::vector<double>{0.3, 0.1}));
  EXPECT_EQ(box.porosity, 0.4);
  EXPECT_EQ(box.d50, 0.02);
  EXPECT_EQ(box.drag_law, seep::DragConstants::irmay);
  EXPECT_EQ(box.drag_law, d.drag_law);
  EXPECT_EQ(box.alpha_c, 100.0);
  EXPECT_EQ(box.beta_c, 1.1);
  EXPECT_EQ(box.alpha_c, d.alpha_c);
  EXPECT_EQ(box.beta_c, d.beta_c);
  EXPECT_EQ(box.drag_form, seep::DragForm::paper);
  EXPECT_EQ(box.drag_form, d.drag_form);

  const seep::PorousRegion& mound = s.porous[1];
  EXPECT_EQ(mound.region.shape, seep::Region::Shape::polygon);
  EXPECT_EQ(mound.region.vertices,
            (std::vector<Point>{{0.3, 0.0}, {0.6, 0.0}, {0.5, 0.1}, {0.4, 0.1}}));
  EXPECT_EQ(mound.porosity, 0.45);
  EXPECT_EQ(mound.d50, 0.01);
  EXPECT_EQ(mound.drag_law, seep::DragConstants::ergun);
  EXPECT_EQ(mound.alpha_c, 150.0);
  EXPECT_EQ(mound.beta_c, 1.75);
  EXPECT_EQ(mound.drag_form, seep::DragForm::head_loss);

  const seep::PorousRegion& custom = s.porous[2];
  EXPECT_EQ(custom.porosity, 1.0); // 1 is allowed: open water
  EXPECT_EQ(custom.d50, 0.005);
  EXPECT_EQ(custom.drag_law, seep::DragConstants::custom);
  EXPECT_EQ(custom.alpha_c, 200.0);
  EXPECT_EQ(custom.beta_c, 0.0);

  const seep::PorousRegion& dry = s.porous[3]; // above the water: a dry region is allowed
  EXPECT_EQ(dry.drag_law, seep::DragConstants::van_gent);
  EXPECT_EQ(dry.alpha_c, 1000.0);
  EXPECT_EQ(dry.beta_c, 1.1);

  // The new [physics] and [solver] keys.
  const seep::Scene t = seep::parse_scene(kScene2D + kPorousBox +
                                              "\n[physics]\nadded_mass_coefficient = 0\n"
                                              "\n[solver]\nporosity_profile = \"smoothed\"\n"
                                              "drag_treatment = \"explicit\"\n",
                                          kFile);
  EXPECT_EQ(t.added_mass_coefficient, 0.0);
  EXPECT_EQ(t.porosity_profile, seep::PorosityProfile::smoothed);
  EXPECT_EQ(t.drag_treatment, seep::DragTreatment::explicit_);
}

TEST(SceneParse, TouchingPorousRegionsAreAccepted) {
  // Boxes sharing a face.
  EXPECT_NO_THROW(
      seep::parse_scene(kScene2D + kPorousBox +
                            "[[porous]]\nlo = [0.3, 0.0]\nhi = [0.5, 0.1]\nporosity = 0.5\n"
                            "d50 = 0.01\n",
                        kFile));
  // A box and a triangle sharing an edge along the lattice row y = 0.105, in either order.
  const std::string box =
      "[[porous]]\nlo = [0.1, 0.0]\nhi = [0.3, 0.105]\nporosity = 0.4\nd50 = 0.02\n";
  const std::string triangle = "[[porous]]\nshape = \"polygon\"\n"
                               "vertices = [[0.1, 0.105], [0.3, 0.105], [0.2, 0.2]]\n"
                               "porosity = 0.5\nd50 = 0.01\n";
  EXPECT_NO_THROW(seep::parse_scene(kScene2D + box + triangle, kFile));
  EXPECT_NO_THROW(seep::parse_scene(kScene2D + triangle + box, kFile));
}

TEST(SceneParse, EmptyProbeListIsAccepted) {
  const std::string text =
      "probes = []\n" +
      replaced(kScene2D, "[[probes]]\nname = \"p0\"\nposition = [0.25, 0.1]\n", "");
  EXPECT_TRUE(seep::parse_scene(text, kFile).probes.empty());
}

TEST(SceneParse, StableFixedDtIsAccepted) {
  const seep::Scene s =
      seep::parse_scene(replaced(kScene2D, "t_end = 0.5", "t_end = 0.5\ndt = 0.001"), kFile);
  EXPECT_EQ(s.dt, 0.001);
}

TEST(SceneParse, LoadSceneReadsFileVerbatim) {
  const std::string path = write_temp_scene("verbatim.toml", kScene2D);
  const seep::Scene s = seep::load_scene(path);
  EXPECT_EQ(s.source_path, path);
  EXPECT_EQ(s.text, kScene2D);
  const seep::Scene no_overrides = seep::load_scene(path, {});
  EXPECT_EQ(no_overrides.text, kScene2D);
}

// ---------------------------------------------------------------------------------------------
// Bad input: one test per class of error

TEST(SceneErrors, SyntaxErrorNamesLineAndColumn) {
  const std::string text = replaced(kScene2D, "dx = 0.01", "dx = = 0.01");
  const std::string message = error_of_text(text);
  // dx is on line 10 of kScene2D.
  EXPECT_EQ(message.rfind(kFile + ":10:", 0), 0u) << message;
  expect_message(message, {"syntax error"});
}

TEST(SceneErrors, AmgAggressiveLevelsOutOfRange) {
  expect_error(kScene2D + "\n[ppe]\namg_aggressive_levels = 11\n",
               {"ppe.amg_aggressive_levels", "11"});
  expect_error(kScene2D + "\n[ppe]\namg_aggressive_levels = -1\n",
               {"ppe.amg_aggressive_levels", "-1"});
}

TEST(SceneErrors, WrongType) {
  expect_error(replaced(kScene2D, "dx = 0.01", "dx = \"0.01\""),
               {"discretisation.dx = \"0.01\"", "must be a number"});
  expect_error(replaced(kScene2D, "dx = 0.01", "dx = true"),
               {"discretisation.dx = true", "must be a number"});
  expect_error(replaced(kScene2D, "faces = [\"x-\", \"x+\", \"y-\"]",
                        "faces = [\"x-\", \"x+\", \"y-\"]\nlayers = 1.5"),
               {"walls.layers = 1.5", "must be an integer"});
  expect_error(replaced(kScene2D, "name = \"tank\"", "name = 7"),
               {"scene.name = 7", "must be a string"});
  expect_error(replaced(kScene2D, "hi = [1.0, 0.5]", "hi = [1.0, 0.5]\nperiodic = [0, 1]"),
               {"domain.periodic = [0, 1]", "must be an array of 2 booleans"});
  expect_error("solver = 3\n" + kScene2D, {"solver = 3", "must be a table ([solver])"});
}

TEST(SceneErrors, NonFiniteNumber) {
  expect_error(replaced(kScene2D, "dx = 0.01", "dx = inf"),
               {"discretisation.dx = inf", "must be finite"});
  expect_error(replaced(kScene2D, "lo = [0.0, 0.0]", "lo = [nan, 0.0]"),
               {"domain.lo = [nan, 0.0]", "must be finite"});
}

TEST(SceneErrors, UnknownTopLevelKey) {
  expect_error(kScene2D + "\n[solvr]\nalpha = 0.1\n",
               {"scenes/tank.toml: solvr: unknown key", "[solver]", "[[fluid]]"});
  expect_error("verbose = true\n" + kScene2D, {"verbose = true: unknown key"});
}

TEST(SceneErrors, UnknownNestedKey) {
  expect_error(kScene2D + "\n[solver]\nalpah = 0.1\n",
               {"solver.alpah = 0.1: unknown key (allowed in [solver]: scheme, alpha, beta,"});
}

TEST(SceneErrors, UnknownKeyInArrayOfTables) {
  expect_error(
      kScene2D + "\n[[fluid]]\nlox = [0.6, 0.0]\nhi = [0.7, 0.1]\n",
      {"fluid[1].lox = [0.6, 0.0]: unknown key (allowed in [[fluid]]: shape, lo, hi, vertices)"});
  expect_error(replaced(kScene2D, "position = [0.25, 0.1]", "position = [0.25, 0.1]\nheight = 2"),
               {"probes[0].height = 2: unknown key (allowed in [[probes]]: name, position)"});
}

TEST(SceneErrors, MissingRequiredKey) {
  expect_error(replaced(kScene2D, "dx = 0.01\n", ""),
               {"discretisation.dx: missing required key", "> 0"});
  expect_error(replaced(kScene2D, "[time]\nt_end = 0.5\n", ""),
               {"time.t_end: missing required key"});
  expect_error(replaced(kScene2D, "[[fluid]]\nlo = [0.0, 0.0]\nhi = [0.5, 0.3]\n", ""),
               {"fluid: at least 1 [[fluid]] entry is required"});
  expect_error("fluid = []\n" +
                   replaced(kScene2D, "[[fluid]]\nlo = [0.0, 0.0]\nhi = [0.5, 0.3]\n", ""),
               {"fluid: at least 1 [[fluid]] entry is required"});
  expect_error(replaced(kScene2D, "lo = [0.0, 0.0]\nhi = [0.5, 0.3]",
                        "shape = \"polygon\"\nhi = [0.5, 0.3]"),
               {"fluid[0].hi = [0.5, 0.3]", "only allowed when shape = \"box\""});
  expect_error(replaced(kScene2D, "lo = [0.0, 0.0]\nhi = [0.5, 0.3]", "shape = \"polygon\""),
               {"fluid[0].vertices: missing required key when shape = \"polygon\""});
}

TEST(SceneErrors, DxNotPositive) {
  expect_error(replaced(kScene2D, "dx = 0.01", "dx = -0.01"),
               {"scenes/tank.toml: discretisation.dx = -0.01: must be > 0"});
  expect_error(replaced(kScene2D, "dx = 0.01", "dx = 0"), {"discretisation.dx = 0: must be > 0"});
}

TEST(SceneErrors, AlphaAboveOne) {
  expect_error(kScene2D + "\n[solver]\nalpha = 1.5\n", {"solver.alpha = 1.5: must be in [0, 1]"});
}

TEST(SceneErrors, BetaOutOfRange) {
  for (const char* beta : {"0", "1", "1.0", "-0.5"})
    expect_error(kScene2D + "\n[solver]\nbeta = " + beta + "\n",
                 {"solver.beta = " + std::string(beta) + ": must be in (0, 1)"});
}

TEST(SceneErrors, OtherRangesAndChoices) {
  expect_error(replaced(kScene2D, "dimension = 2", "dimension = 4"),
               {"scene.dimension = 4: must be 2 or 3"});
  expect_error(
      replaced(kScene2D, "dx = 0.01", "dx = 0.01\nkernel = \"gaussian\""),
      {"discretisation.kernel = \"gaussian\": must be \"cubic_spline\" or \"wendland_c2\""});
  expect_error(kScene2D + "\n[ppe]\nbackend = \"lu\"\n",
               {"ppe.backend = \"lu\": must be one of \"cholmod\", \"cg_jacobi\", \"cg_ichol\""});
  expect_error(kScene2D + "\n[ppe]\ntolerance = 0.1\n",
               {"ppe.tolerance = 0.1: must be in (0, 0.01]"});
  expect_error(replaced(kScene2D, "name = \"tank\"", "name = \"my tank\""),
               {"scene.name = \"my tank\": must match [A-Za-z0-9_-]+"});
  expect_error(replaced(kScene2D, "faces = [\"x-\", \"x+\", \"y-\"]", "faces = [\"x-\", \"top\"]"),
               {"walls.faces = [\"x-\", \"top\"]", "\"top\" is not allowed"});
  expect_error(replaced(kScene2D, "faces = [\"x-\", \"x+\", \"y-\"]", "faces = [\"x-\", \"x-\"]"),
               {"walls.faces = [\"x-\", \"x-\"]", "lists \"x-\" twice"});
}

TEST(SceneErrors, WrongArrayLength) {
  expect_error(
      replaced(kScene2D, "lo = [0.0, 0.0]", "lo = [0.0, 0.0, 0.0]"),
      {"domain.lo = [0.0, 0.0, 0.0]", "must be an array of 2 numbers (scene.dimension = 2)"});
  expect_error(replaced(kScene2D, "position = [0.25, 0.1]", "position = [0.25]"),
               {"probes[0].position = [0.25]", "must be an array of 2 numbers"});
  expect_error(replaced(kScene2D, "lo = [0.0, 0.0]\nhi = [0.5, 0.3]",
                        "shape = \"polygon\"\nvertices = [[0.0, 0.0], [0.5, 0.0]]"),
               {"fluid[0].vertices = [[0.0, 0.0], [0.5, 0.0]]", "at least 3 [x, y] points"});
}

TEST(SceneErrors, DomainUpperCornerNotAboveLower) {
  expect_error(replaced(kScene2D, "hi = [1.0, 0.5]", "hi = [1.0, 0.0]"),
               {"domain.hi = [1.0, 0.0]", "must be greater than domain.lo"});
}

TEST(SceneErrors, RegionOutsideDomain) {
  expect_error(replaced(kScene2D, "hi = [0.5, 0.3]", "hi = [1.5, 0.3]"),
               {"fluid[0].hi = [1.5, 0.3]", "must lie inside the domain"});
  expect_error(replaced(kScene2D, "lo = [0.0, 0.0]\nhi = [0.5, 0.3]",
                        "shape = \"polygon\"\nvertices = [[0.0, 0.0], [0.5, 0.0], [0.0, 0.7]]"),
               {"fluid[0].vertices = [[0.0, 0.0], [0.5, 0.0], [0.0, 0.7]]",
                "vertex 2 must lie inside the domain"});
  expect_error(replaced(kScene2D, "hi = [0.5, 0.3]", "hi = [0.0, 0.3]"),
               {"fluid[0].hi = [0.0, 0.3]", "must be greater than lo"});
}

TEST(SceneErrors, EmptyRegion) {
  // Lattice points sit at 0.005, 0.015, ...: none has y <= 0.004.
  expect_error(replaced(kScene2D, "hi = [0.5, 0.3]", "hi = [0.5, 0.004]"),
               {"fluid[0]: empty region", "hi = [0.5, 0.004]"});
  expect_error(replaced(kScene2D, "lo = [0.0, 0.0]\nhi = [0.5, 0.3]",
                        "shape = \"polygon\"\nvertices = [[0.1, 0.1], [0.104, 0.1], [0.1, 0.104]]"),
               {"fluid[0]: empty region", "vertices = [[0.1, 0.1], [0.104, 0.1], [0.1, 0.104]]"});
}

TEST(SceneErrors, BadPolygon) {
  expect_error(replaced(kScene2D, "lo = [0.0, 0.0]\nhi = [0.5, 0.3]",
                        "shape = \"polygon\"\nvertices = [[0.0, 0.0], [0.25, 0.15], [0.5, 0.3]]"),
               {"fluid[0].vertices = [[0.0, 0.0], [0.25, 0.15], [0.5, 0.3]]", "non-zero area"});
  // In 3D too (the prism of a zero-area section).
  std::string text3d =
      replaced(kScene3D, "shape = \"box\"\nlo = [0.0, 0.0, 0.0]\nhi = [0.5, 0.5, 0.4]",
               "shape = \"polygon\"\nvertices = [[0.0, 0.0], [0.25, 0.15], [0.5, 0.3]]");
  expect_message(error_of_text(text3d), {"fluid[0].vertices", "non-zero area"});
}

TEST(SceneErrors, ProbeOutsideDomain) {
  expect_error(replaced(kScene2D, "position = [0.25, 0.1]", "position = [1.25, 0.1]"),
               {"probes[0].position = [1.25, 0.1]", "must lie inside the domain"});
}

TEST(SceneErrors, DuplicateProbeName) {
  expect_error(kScene2D + "\n[[probes]]\nname = \"p0\"\nposition = [0.5, 0.1]\n",
               {"probes[1].name = \"p0\"", "duplicate probe name (also probes[0].name)"});
}

TEST(SceneErrors, WallOnPeriodicDirection) {
  expect_error(replaced(kScene2D, "hi = [1.0, 0.5]", "hi = [1.0, 0.5]\nperiodic = [true, false]"),
               {"walls.faces = [\"x-\", \"x+\", \"y-\"]",
                "face \"x-\" lies on a periodic direction (domain.periodic = [true, false])"});
}

TEST(SceneErrors, ZFaceIn2D) {
  expect_error(replaced(kScene2D, "faces = [\"x-\", \"x+\", \"y-\"]", "faces = [\"y-\", \"z-\"]"),
               {"walls.faces = [\"y-\", \"z-\"]", "face \"z-\" needs scene.dimension = 3"});
}

TEST(SceneErrors, UnstableFixedDt) {
  // h = 0.012: force limit 0.25 * sqrt(0.012 / 9.81) = 0.0087 s.
  expect_error(replaced(kScene2D, "t_end = 0.5", "t_end = 0.5\ndt = 0.01"),
               {"time.dt = 0.01", "unstable dt", "force limit", "0.008744"});
  // Without gravity the viscous limit applies: 0.125 * 0.012^2 / 1 = 1.8e-05 s.
  expect_error(replaced(kScene2D, "t_end = 0.5", "t_end = 0.5\ndt = 1e-4") +
                   "\n[physics]\ngravity = [0.0, 0.0]\nnu = 1\n",
               {"time.dt = 1e-4", "unstable dt", "viscous limit", "1.8e-05"});
}

TEST(SceneErrors, TooManyParticles) {
  // 50 x 30 fluid points plus three wall faces of 3 layers: about 2154 particles.
  expect_error(kScene2D + "\n[output]\nmax_particles = 1000\n",
               {"output.max_particles = 1000: scene needs about 2154 particles"});
  EXPECT_NO_THROW(seep::parse_scene(kScene2D + "\n[output]\nmax_particles = 2200\n", kFile));
}

TEST(SceneErrors, PorosityOutOfRange) {
  expect_error(kScene2D + replaced(kPorousBox, "porosity = 0.4", "porosity = 1.5"),
               {"scenes/tank.toml: porous[0].porosity = 1.5: must be in (0, 1]"});
  expect_error(kScene2D + replaced(kPorousBox, "porosity = 0.4", "porosity = 0"),
               {"porous[0].porosity = 0: must be in (0, 1]"});
  expect_error(kScene2D + replaced(kPorousBox, "porosity = 0.4", "porosity = -0.3"),
               {"porous[0].porosity = -0.3: must be in (0, 1]"});
  expect_error(kScene2D + replaced(kPorousBox, "porosity = 0.4\n", ""),
               {"porous[0].porosity: missing required key (float, in (0, 1])"});
}

TEST(SceneErrors, D50NotPositive) {
  expect_error(kScene2D + replaced(kPorousBox, "d50 = 0.02", "d50 = 0"),
               {"porous[0].d50 = 0: must be > 0"});
  expect_error(kScene2D + replaced(kPorousBox, "d50 = 0.02", "d50 = -0.01"),
               {"porous[0].d50 = -0.01: must be > 0"});
  expect_error(kScene2D + replaced(kPorousBox, "d50 = 0.02\n", ""),
               {"porous[0].d50: missing required key"});
}

TEST(SceneErrors, DragLaw) {
  expect_error(kScene2D + kPorousBox + "drag_law = \"darcy\"\n",
               {"porous[0].drag_law = \"darcy\": must be one of \"irmay\", \"ergun\", "
                "\"van_gent\", \"custom\""});
  // A custom law needs both constants.
  expect_error(kScene2D + kPorousBox + "drag_law = \"custom\"\nbeta_c = 1.1\n",
               {"porous[0].alpha_c: missing required key when drag_law = \"custom\""});
  expect_error(kScene2D + kPorousBox + "drag_law = \"custom\"\nalpha_c = 120\n",
               {"porous[0].beta_c: missing required key when drag_law = \"custom\""});
  expect_error(kScene2D + kPorousBox + "drag_law = \"custom\"\nalpha_c = -5\nbeta_c = 1\n",
               {"porous[0].alpha_c = -5: must be >= 0"});
  // A named law sets them, explicitly or by default.
  expect_error(kScene2D + kPorousBox + "drag_law = \"ergun\"\nalpha_c = 120\n",
               {"porous[0].alpha_c = 120: only allowed when drag_law = \"custom\""});
  expect_error(kScene2D + kPorousBox + "beta_c = 2.5\n",
               {"porous[0].beta_c = 2.5: only allowed when drag_law = \"custom\""});
  expect_error(kScene2D + kPorousBox + "drag_form = \"darcy\"\n",
               {"porous[0].drag_form = \"darcy\": must be \"paper\" or \"head_loss\""});
}

TEST(SceneErrors, UnknownKeyInPorous) {
  expect_error(
      kScene2D + kPorousBox + "d_50 = 0.01\n",
      {"porous[0].d_50 = 0.01: unknown key (allowed in [[porous]]: shape, lo, hi, vertices, "
       "porosity, d50, drag_law, alpha_c, beta_c, drag_form)"});
}

TEST(SceneErrors, OverlappingPorousRegions) {
  // Boxes, compared exactly.
  expect_error(kScene2D + kPorousBox +
                   "[[porous]]\nlo = [0.25, 0.05]\nhi = [0.5, 0.2]\nporosity = 0.5\nd50 = 0.01\n",
               {"porous[1]: overlaps porous[0]", "porous[1].lo = [0.25, 0.05]",
                "porous[1].hi = [0.5, 0.2]", "porous[0].lo = [0.1, 0.0]",
                "porous[0].hi = [0.3, 0.1]", "must not overlap"});
  // A polygon against a box, by lattice points; also a polygon inside a polygon.
  expect_error(kScene2D + kPorousBox +
                   "[[porous]]\nshape = \"polygon\"\nvertices = [[0.2, 0.05], [0.4, 0.05], "
                   "[0.3, 0.2]]\nporosity = 0.5\nd50 = 0.01\n",
               {"porous[1]: overlaps porous[0]",
                "porous[1].vertices = [[0.2, 0.05], [0.4, 0.05], [0.3, 0.2]]",
                "porous[0].lo = [0.1, 0.0]"});
  const std::string big = "[[porous]]\nshape = \"polygon\"\nvertices = [[0.0, 0.0], [0.6, 0.0], "
                          "[0.3, 0.3]]\nporosity = 0.5\nd50 = 0.01\n";
  const std::string small = "[[porous]]\nshape = \"polygon\"\nvertices = [[0.28, 0.1], [0.32, "
                            "0.1], [0.3, 0.15]]\nporosity = 0.4\nd50 = 0.02\n";
  expect_error(kScene2D + big + small,
               {"porous[1]: overlaps porous[0]", "[[0.28, 0.1], [0.32, 0.1], [0.3, 0.15]]"});
  expect_error(kScene2D + small + big, {"porous[1]: overlaps porous[0]"});
  // 3D boxes.
  expect_error(kScene3D + "[[porous]]\nlo = [0.5, 0.0, 0.1]\nhi = [0.9, 0.5, 0.3]\nporosity = 0.5\n"
                          "d50 = 0.01\n",
               {"porous[1]: overlaps porous[0]", "porous[1].lo = [0.5, 0.0, 0.1]"});
}

// A 3D polygon is a prism across y: its (x, z) section against the box's decides overlap.
TEST(SceneErrors, PorousPolygonIn3DOverlapsByItsSection) {
  const std::string beside = "[[porous]]\nshape = \"polygon\"\n"
                             "vertices = [[0.6, 0.0], [0.9, 0.0], [0.8, 0.1]]\n"
                             "porosity = 0.5\nd50 = 0.01\n";
  const seep::Scene s = seep::parse_scene(kScene3D + beside, "box3d.toml");
  EXPECT_EQ(s.porous[1].region.lo, (std::vector<double>{0.6, 0.0, 0.0}));
  EXPECT_EQ(s.porous[1].region.hi, (std::vector<double>{0.9, 0.5, 0.1}));
  expect_error(kScene3D + "[[porous]]\nshape = \"polygon\"\n"
                          "vertices = [[0.5, 0.0], [0.9, 0.0], [0.8, 0.1]]\n"
                          "porosity = 0.5\nd50 = 0.01\n",
               {"porous[1]: overlaps porous[0]", "porous[1].vertices"});
}

TEST(SceneErrors, PeriodicLengthUnderThreeSearchRadii) {
  // 0.05 m periodic in x at dx = 0.01, h = 1.2 dx: 3 radii are 0.072 m.
  std::string scene = kScene2D;
  scene.replace(scene.find("hi = [1.0, 0.5]"), 15, "hi = [0.05, 0.5]\nperiodic = [true, false]");
  scene.replace(scene.find("hi = [0.5, 0.3]"), 15, "hi = [0.05, 0.3]");
  scene.replace(scene.find("[\"x-\", \"x+\", \"y-\"]"), 18, "[\"y-\"]");
  scene.replace(scene.find("[0.25, 0.1]"), 11, "[0.025, 0.1]");
  expect_error(scene, {"domain.periodic = [true, false]: the periodic length along x, 0.05 m, is "
                       "under 3 neighbor-search radii (3 x 0.024 m at discretisation.dx = 0.01)"});
}

TEST(SceneErrors, PorousRegionOutsideDomain) {
  expect_error(kScene2D + replaced(kPorousBox, "hi = [0.3, 0.1]", "hi = [1.5, 0.1]"),
               {"porous[0].hi = [1.5, 0.1]", "must lie inside the domain"});
  expect_error(kScene2D + replaced(kPorousBox, "lo = [0.1, 0.0]", "lo = [0.1, -0.2]"),
               {"porous[0].lo = [0.1, -0.2]", "must lie inside the domain"});
  expect_error(kScene2D + "[[porous]]\nshape = \"polygon\"\n"
                          "vertices = [[0.6, 0.0], [1.2, 0.0], [0.8, 0.1]]\n"
                          "porosity = 0.5\nd50 = 0.01\n",
               {"porous[0].vertices = [[0.6, 0.0], [1.2, 0.0], [0.8, 0.1]]",
                "vertex 1 must lie inside the domain"});
  // The other region checks of [[fluid]] apply too.
  expect_error(kScene2D + replaced(kPorousBox, "hi = [0.3, 0.1]", "hi = [0.1, 0.1]"),
               {"porous[0].hi = [0.1, 0.1]", "must be greater than lo"});
  expect_error(kScene2D + replaced(kPorousBox, "hi = [0.3, 0.1]", "hi = [0.3, 0.004]"),
               {"porous[0]: empty region", "hi = [0.3, 0.004]"});
  expect_error(kScene2D + replaced(kPorousBox, "lo = [0.1, 0.0]\nhi = [0.3, 0.1]",
                                   "shape = \"polygon\"\nvertices = [[0.1, 0.0], [0.2, 0.0], "
                                   "[0.3, 0.0]]"),
               {"porous[0].vertices = [[0.1, 0.0], [0.2, 0.0], [0.3, 0.0]]", "non-zero area"});
}

TEST(SceneErrors, PorousSolverAndPhysicsKeys) {
  expect_error(kScene2D + "\n[physics]\nadded_mass_coefficient = 11\n",
               {"physics.added_mass_coefficient = 11: must be in [0, 10]"});
  expect_error(kScene2D + "\n[physics]\nadded_mass_coefficient = -0.1\n",
               {"physics.added_mass_coefficient = -0.1: must be in [0, 10]"});
  expect_error(kScene2D + "\n[solver]\nporosity_profile = \"linear\"\n",
               {"solver.porosity_profile = \"linear\": must be one of \"sharp\", \"smoothed\", "
                "\"smoothed_resistance\""});
  expect_error(kScene2D + "\n[solver]\ndrag_treatment = \"semi\"\n",
               {"solver.drag_treatment = \"semi\": must be \"implicit\" or \"explicit\""});
}

TEST(SceneErrors, TooManyParticlesCountsPorousWaterAtPorosity) {
  // With pore-velocity advection, porous boxes take (1 - eps) of their overlap with the fluid
  // off the 1500 fluid points: 0.5 * 25 x 30 and 0.5 * 10 x 10 (only [0.4, 0.5] x [0, 0.1] of
  // the second is wet). With Darcy-velocity advection (the default) nothing is taken off.
  const std::string boxes =
      "[[porous]]\nlo = [0.0, 0.0]\nhi = [0.25, 0.3]\nporosity = 0.5\nd50 = 0.01\n"
      "[[porous]]\nlo = [0.4, 0.0]\nhi = [0.7, 0.1]\nporosity = 0.5\nd50 = 0.01\n";
  expect_error(kScene2D + boxes + "\n[output]\nmax_particles = 1000\n",
               {"output.max_particles = 1000: scene needs about 2154 particles (fluid 1500, "
                "walls 654)"});
  const std::string pore = "\n[solver]\nmound_advection = \"pore\"\n";
  expect_error(kScene2D + boxes + pore + "\n[output]\nmax_particles = 1000\n",
               {"output.max_particles = 1000: scene needs about 1729 particles (fluid 1075, "
                "walls 654)"});
  // A polygon by lattice counting: the triangle holds 755 lattice points, all wet.
  const std::string triangle = "[[porous]]\nshape = \"polygon\"\n"
                               "vertices = [[0.0, 0.0], [0.5, 0.0], [0.0, 0.3]]\n"
                               "porosity = 0.6\nd50 = 0.01\n";
  expect_error(kScene2D + triangle + pore + "\n[output]\nmax_particles = 1000\n",
               {"scene needs about 1852 particles (fluid 1198, walls 654)"});
}

TEST(SceneErrors, MissingFile) {
  const std::string path = "/nonexistent-seep-dir/tank.toml";
  try {
    seep::load_scene(path);
    ADD_FAILURE() << "loaded a missing file";
  } catch (const seep::SceneError& error) {
    EXPECT_STREQ(error.what(),
                 (path + ": cannot read scene file (No such file or directory)").c_str());
  }
}

// ---------------------------------------------------------------------------------------------
// Overrides

TEST(SceneOverrides, ChangeValuesAndAppearInText) {
  const std::string path = write_temp_scene("overrides.toml", kScene2D);
  const std::vector<std::string> overrides = {"solver.alpha=0.1", "ppe.backend=\"cg_jacobi\"",
                                              "discretisation.dx = 0.02", "time.dt=1e-3"};
  const seep::Scene s = seep::load_scene(path, overrides);
  EXPECT_EQ(s.alpha, 0.1);
  EXPECT_EQ(s.ppe_backend, seep::PpeBackend::cg_jacobi);
  EXPECT_EQ(s.dx, 0.02);
  EXPECT_EQ(s.dt, 0.001);
  EXPECT_EQ(s.source_path, path);

  const std::string first_line = s.text.substr(0, s.text.find('\n'));
  EXPECT_EQ(first_line.rfind("# ", 0), 0u) << first_line;
  for (const std::string& o : overrides)
    EXPECT_NE(first_line.find("--set " + o), std::string::npos) << first_line;
  // The created [solver] section and the new values are in the text; the old dx is not.
  expect_contains(s.text.substr(first_line.size()),
                  {"[solver]\nalpha = 0.1\n", "backend = \"cg_jacobi\"", "dx = 0.02\n"});
  EXPECT_EQ(s.text.find("dx = 0.01"), std::string::npos) << s.text;

  // The text is a complete record: it parses back to the same scene.
  expect_same_scene(seep::parse_scene(s.text, path), s);
}

TEST(SceneOverrides, PorousSceneRoundTrips) {
  const std::string path = write_temp_scene("porous.toml", kScene2D + kPorous2D);
  const seep::Scene s = seep::load_scene(path, {"solver.drag_treatment=explicit"});
  EXPECT_EQ(s.drag_treatment, seep::DragTreatment::explicit_);
  ASSERT_EQ(s.porous.size(), 4u);
  expect_contains(s.text, {"[[porous]]\nshape = \"polygon\"\n", "alpha_c = 200\n"});
  expect_same_scene(seep::parse_scene(s.text, path), s);
  expect_message(error_of_overrides(path, {"porous[0].porosity=0.5"}),
                 {"--set porous[0].porosity", "entries of [[porous]] cannot be overridden"});
}

TEST(SceneOverrides, BareStringsForStringKeys) {
  const std::string path = write_temp_scene("bare.toml", kScene2D);
  const seep::Scene s =
      seep::load_scene(path, {"ppe.backend=cg_ichol", "scene.title=Dam break, run 2"});
  EXPECT_EQ(s.ppe_backend, seep::PpeBackend::cg_ichol);
  EXPECT_EQ(s.title, "Dam break, run 2");
  EXPECT_EQ(seep::parse_scene(s.text).title, "Dam break, run 2");
}

TEST(SceneOverrides, LaterOverrideWins) {
  const std::string path = write_temp_scene("twice.toml", kScene2D);
  EXPECT_EQ(seep::load_scene(path, {"solver.alpha=0.1", "solver.alpha=0.2"}).alpha, 0.2);
}

TEST(SceneOverrides, BadOverride) {
  const std::string path = write_temp_scene("bad_override.toml", kScene2D);
  expect_message(error_of_overrides(path, {"solver.alpah=0.1"}),
                 {path + ": --set solver.alpah: unknown key (allowed in [solver]: scheme, alpha,"});
  expect_message(error_of_overrides(path, {"solvr.alpha=0.1"}), {"--set solvr.alpha: unknown key"});
  expect_message(error_of_overrides(path, {"solver.alpha=2"}),
                 {path + ": --set solver.alpha = 2: must be in [0, 1]"});
  expect_message(error_of_overrides(path, {"solver.alpha=fast"}),
                 {"--set solver.alpha", "fast", "is not TOML"});
  expect_message(error_of_overrides(path, {"ppe.backend=lu"}),
                 {"--set ppe.backend = \"lu\": must be one of"});
  expect_message(error_of_overrides(path, {"solver.alpha"}),
                 {"--set solver.alpha: expected key.path=value"});
  expect_message(error_of_overrides(path, {"fluid[0].lo=[0.1, 0.0]"}),
                 {"--set fluid[0].lo", "cannot be overridden"});
  // An override that breaks a check across keys still names the key.
  expect_message(error_of_overrides(path, {"time.dt=0.5"}), {"--set time.dt = 0.5: unstable dt"});
}

// ---------------------------------------------------------------------------------------------
// Schema and docs

TEST(SceneSchema, KeysAreUniqueAndSectionsKnown) {
  std::vector<std::string_view> paths;
  for (const seep::SchemaKey& key : seep::scene_schema()) {
    EXPECT_NE(seep::find_schema_section(key.section()), nullptr) << key.path;
    EXPECT_FALSE(key.description.empty()) << key.path;
    EXPECT_EQ(std::count(paths.begin(), paths.end(), key.path), 0) << key.path;
    paths.push_back(key.path);
  }
  for (const seep::SchemaSection& section : seep::scene_sections())
    EXPECT_FALSE(seep::schema_keys(section.name).empty()) << section.name;
}

TEST(SceneSchema, AllowedTextFollowsRanges) {
  EXPECT_EQ(seep::schema_allowed_text(*seep::find_schema_key("discretisation", "dx")), "> 0");
  EXPECT_EQ(seep::schema_allowed_text(*seep::find_schema_key("solver", "alpha")), "in [0, 1]");
  EXPECT_EQ(seep::schema_allowed_text(*seep::find_schema_key("solver", "beta")), "in (0, 1)");
  EXPECT_EQ(seep::schema_allowed_text(*seep::find_schema_key("time", "max_steps")), ">= 1");
  EXPECT_EQ(seep::schema_allowed_text(*seep::find_schema_key("ppe", "backend")),
            "one of \"cholmod\", \"cg_jacobi\", \"cg_ichol\", \"amg_cg\", \"amg_cg_fresh\"");
  EXPECT_EQ(seep::schema_allowed_text(*seep::find_schema_key("output", "head_datum")), "");
  EXPECT_EQ(seep::schema_allowed_text(*seep::find_schema_key("porous", "porosity")), "in (0, 1]");
  EXPECT_EQ(seep::schema_allowed_text(*seep::find_schema_key("porous", "alpha_c")), ">= 0");
}

// The drag_law choices are the named laws and "custom"; the constants are the documented ones.
TEST(SceneSchema, DragLawsMatchChoices) {
  std::vector<std::string_view> names;
  for (const seep::NamedDragLaw& law : seep::named_drag_laws())
    names.push_back(seep::choice_name(law.constants));
  names.push_back("custom");
  EXPECT_EQ(seep::find_schema_key("porous", "drag_law")->choices, names);
  const std::map<std::string_view, std::pair<double, double>> documented = {
      {"irmay", {100.0, 1.1}}, {"ergun", {150.0, 1.75}}, {"van_gent", {1000.0, 1.1}}};
  for (const auto& [name, constants] : documented) {
    const auto value = seep::choice_from_name<seep::DragConstants>(name);
    ASSERT_TRUE(value.has_value()) << name;
    const seep::NamedDragLaw* law = seep::find_drag_law(*value);
    ASSERT_NE(law, nullptr) << name;
    EXPECT_EQ(law->alpha_c, constants.first) << name;
    EXPECT_EQ(law->beta_c, constants.second) << name;
  }
  EXPECT_EQ(seep::find_drag_law(seep::DragConstants::custom), nullptr);
}

// A choice key's names are its enum's (scene_choices.hpp): each reads to its own value and
// prints back as written, so records keep the names a scene uses.
TEST(SceneSchema, ChoiceNamesReadBackToTheirValues) {
  for (const auto& [value, name] : seep::choices_of<seep::PpeBackend>()) {
    const seep::Scene s =
        seep::parse_scene(kScene2D, "<string>", {"ppe.backend=" + std::string(name)});
    EXPECT_EQ(s.ppe_backend, value) << name;
    EXPECT_EQ(seep::name_of(s.ppe_backend), name);
  }
  for (const auto& [value, name] : seep::choices_of<seep::DragTreatment>()) {
    const seep::Scene s =
        seep::parse_scene(kScene2D, "<string>", {"solver.drag_treatment=" + std::string(name)});
    EXPECT_EQ(s.drag_treatment, value) << name;
  }
  EXPECT_EQ(seep::name_of(seep::DragTreatment::explicit_), "explicit");
  EXPECT_EQ(seep::choice_from_name<seep::TimeScheme>("midpiont"), std::nullopt);
}

// Writing every default explicitly must give the scene that leaving them out gives: the defaults
// in the table are valid values and are the ones the parser applies.
TEST(SceneSchema, WrittenDefaultsEqualOmittedDefaults) {
  for (const int dim : {2, 3}) {
    SCOPED_TRACE("dimension " + std::to_string(dim));
    const std::string zero = dim == 2 ? "[0.0, 0.0]" : "[0.0, 0.0, 0.0]";
    const std::string one = dim == 2 ? "[1.0, 1.0]" : "[1.0, 1.0, 1.0]";
    std::map<std::string, std::string, std::less<>> required = {
        {"scene", "name = \"d\"\ndimension = " + std::to_string(dim) + "\n"},
        {"domain", "lo = " + zero + "\nhi = " + one + "\n"},
        {"discretisation", "dx = 0.1\n"},
        {"time", "t_end = 1.0\n"},
    };
    std::string omitted, written;
    for (const seep::SchemaSection& section : seep::scene_sections()) {
      if (section.array_of_tables) continue;
      const std::string header = "[" + std::string(section.name) + "]\n";
      const auto it = required.find(section.name);
      const std::string required_lines = it == required.end() ? "" : it->second;
      omitted += header + required_lines;
      written += header + required_lines;
      for (const seep::SchemaKey* key : seep::schema_keys(section.name)) {
        if (key->presence != seep::Presence::defaulted) continue;
        const std::string_view value =
            dim == 3 && !key->default_value_3d.empty() ? key->default_value_3d : key->default_value;
        written += std::string(key->name()) + " = " + std::string(value) + "\n";
      }
    }
    const std::string fluid = "[[fluid]]\nlo = " + zero + "\nhi = " + one + "\n";
    // Array entries too: one [[porous]] entry with its defaults written out or left out.
    const std::string porous =
        "[[porous]]\nlo = " + zero + "\nhi = " + one + "\nporosity = 0.5\nd50 = 0.01\n";
    std::string porous_defaults;
    for (const seep::SchemaKey* key : seep::schema_keys("porous"))
      if (key->presence == seep::Presence::defaulted)
        porous_defaults +=
            std::string(key->name()) + " = " + std::string(key->default_value) + "\n";
    expect_same_scene(seep::parse_scene(written + fluid + porous + porous_defaults),
                      seep::parse_scene(omitted + fluid + porous));
  }
}

TEST(SceneDocs, ExampleSceneParses) {
  const seep::Scene s = seep::parse_scene(std::string(seep::scene_example_toml()), "example");
  EXPECT_EQ(s.name, "dam_break");
  ASSERT_EQ(s.fluid.size(), 2u);
  ASSERT_EQ(s.porous.size(), 1u);
  EXPECT_EQ(s.porous[0].region.shape, seep::Region::Shape::polygon);
  EXPECT_EQ(s.porous[0].porosity, 0.45);
  EXPECT_EQ(s.porous[0].d50, 0.01);
  EXPECT_EQ(s.probes.size(), 1u);
}

TEST(SceneDocs, EveryKeyHasARow) {
  const std::string md = seep::scene_schema_markdown();
  for (const seep::SchemaSection& section : seep::scene_sections()) {
    const std::string heading = section.array_of_tables
                                    ? "## [[" + std::string(section.name) + "]]\n"
                                    : "## [" + std::string(section.name) + "]\n";
    const std::size_t at = md.find(heading);
    ASSERT_NE(at, std::string::npos) << heading;
    const std::size_t next = md.find("\n## ", at + 1);
    const std::string body = md.substr(at, next - at);
    for (const seep::SchemaKey* key : seep::schema_keys(section.name))
      EXPECT_NE(body.find("\n| `" + std::string(key->name()) + "` |"), std::string::npos)
          << key->path;
  }
  expect_contains(md, {"| 0 |", "| 2 |", "| 3 |"});
}

TEST(SceneDocs, ScenesMdIsUpToDate) {
  const std::string path = SEEP_SOURCE_DIR "/docs/scenes.md";
  std::ifstream file(path);
  ASSERT_TRUE(file) << "cannot read " << path
                    << "; generate it with: seepsph schema > docs/scenes.md";
  std::ostringstream contents;
  contents << file.rdbuf();
  EXPECT_TRUE(contents.str() == seep::scene_schema_markdown())
      << path << " is out of date with solver/src/scene_schema.cpp; regenerate it from the "
      << "repository root with: seepsph schema > docs/scenes.md";
}

} // namespace

TEST(SceneErrors, RemeshingAndTimeSchemeKeys) {
  // Remeshing returns particles to a lattice that fills the box: every direction periodic.
  expect_error(kScene2D + "\n[solver]\nremeshing = \"lattice\"\n",
               {"solver.remeshing = \"lattice\": remeshing needs a box periodic in every "
                "direction; domain.periodic is false along x"});
  expect_error(kScene2D + "\n[solver]\nremesh_interval = 0\n",
               {"solver.remesh_interval = 0: must be"});
  expect_error(kScene2D + "\n[solver]\ntime_scheme = \"rk4\"\n",
               {"solver.time_scheme = \"rk4\"", "euler", "midpoint"});
}
