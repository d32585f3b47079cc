// The flume capabilities of the Kasama-type scene: solids inside the domain, water-level zones
// and gauges, mound markers (head, hydraulic gradient, state), and the scene errors of their keys.
#include "seep/level_control.hpp"
#include "seep/mound_markers.hpp"
#include "seep/scene.hpp"
#include "seep/scene_builder.hpp"
#include "seep/simulation.hpp"

#include "flume_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace {

using seep::ParticleType;
using Vec2 = seep::Vec<2>;

using seep::test::kFlume;

// What a test of a flume scene starts from: the scene's kernel, its lattice number density n0
// (a particle's mass is rho / n0) and the particles at t = 0.
template <int Dim> struct FlumeStart {
  explicit FlumeStart(const seep::Scene& s)
      : kernel(s.kernel, s.h_over_dx * s.dx), n0(seep::lattice_number_density(kernel, s.dx)),
        mass(s.rho / n0), particles(seep::build_particles<Dim>(s, n0)) {}
  seep::Kernel<Dim> kernel;
  double n0;
  double mass;
  seep::ParticleStore<Dim> particles;
};

std::string error_of(const std::string& text) {
  try {
    seep::parse_scene(text, "flume.toml");
  } catch (const seep::SceneError& e) {
    return e.what();
  }
  return "parsed";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(Solids, AreBuiltAsBoundaryLayersWithNoWaterInside) {
  const seep::Scene s = seep::parse_scene(kFlume, "flume.toml");
  const FlumeStart<2> start(s);
  const auto& p = start.particles;
  const int layers = seep::wall_layer_count(s); // 3 at h = 1.2 dx
  int wall = 0, dummy = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& x = p.position[i];
    const bool inside = x[0] > 0.44 && x[0] < 0.56 && x[1] > 0.1 && x[1] < 0.3;
    if (!inside) continue;
    ASSERT_NE(p.type[i], ParticleType::fluid) << "water inside the solid at " << x.transpose();
    const double depth = std::min({x[0] - 0.44, 0.56 - x[0], x[1] - 0.1, 0.3 - x[1]});
    EXPECT_LT(depth, layers * s.dx);
    (p.type[i] == ParticleType::wall ? wall : dummy)++;
  }
  // The 6 x 10 lattice points of the solid, all within 3 layers of its surface: the outer ring
  // (28) is wall, the rest dummy.
  EXPECT_EQ(wall, 28);
  EXPECT_EQ(dummy, 60 - 28);
}

TEST(LevelControl, ColumnLevelIsExactOnTheLatticeAndSmoothAcrossEdges) {
  const seep::Scene s = seep::parse_scene(kFlume, "flume.toml");
  FlumeStart<2> start(s);
  auto& p = start.particles;
  const auto column = seep::gauge_column<2>(s, s.level_gauges[0]);
  EXPECT_NEAR(seep::column_level(p, column, s.dx), 0.2, 1e-12);
  // Shifting the water sideways by a fraction of dx changes a hard-edged count by whole columns
  // (0.2 m / 4 columns = 5 cm); through the window it stays within a fraction of dx.
  for (double shift : {0.25, 0.5, 0.75}) {
    auto q = p;
    for (std::size_t i = 0; i < q.size(); ++i)
      if (q.type[i] == ParticleType::fluid) q.position[i][0] += shift * s.dx;
    EXPECT_NEAR(seep::column_level(q, column, s.dx), 0.2, 1e-12) << "shift " << shift;
  }
}

// The surface measure reads the water's edge, not its volume: equal on the lattice and under
// sideways shifts, and lower by the compression where the column is compressed, which the
// volume measure cannot see.
TEST(LevelControl, SurfaceLevelReadsTheEdgeAndSeesCompression) {
  const seep::Scene s = seep::parse_scene(kFlume, "flume.toml");
  FlumeStart<2> start(s);
  auto& p = start.particles;
  const seep::LevelMeter<2> surface(s, seep::gauge_column<2>(s, s.level_gauges[0]),
                                    seep::LevelMeasure::surface);
  const seep::LevelMeter<2> volume(s, seep::gauge_column<2>(s, s.level_gauges[0]),
                                   seep::LevelMeasure::volume);
  EXPECT_NEAR(surface.level(p), 0.2, 1e-12);
  EXPECT_NEAR(volume.level(p), 0.2, 1e-12);
  for (double shift : {0.25, 0.5, 0.75}) {
    auto q = p;
    for (std::size_t i = 0; i < q.size(); ++i)
      if (q.type[i] == ParticleType::fluid) q.position[i][0] += shift * s.dx;
    EXPECT_NEAR(surface.level(q), 0.2, 1e-12) << "shift " << shift;
  }
  // 1% compressed toward the floor: the top row's centre at 0.99 (0.2 - dx/2).
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid) p.position[i][1] *= 0.99;
  EXPECT_NEAR(surface.level(p), 0.99 * (0.2 - 0.5 * s.dx) + 0.5 * s.dx, 1e-12);
  EXPECT_NEAR(volume.level(p), 0.2, 1e-12);
  // A dry window reads its floor.
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid) p.position[i][0] = 0.9;
  EXPECT_NEAR(surface.level(p), 0.0, 1e-12);
}

// The fraction measure reads the water's edge where the kernel's water fraction is 1/2: exact
// on the lattice, and unlike the surface measure it does not read a disordered top row low where
// a column's surface particle has moved into its neighbour column.
TEST(LevelControl, FractionLevelReadsTheEdgeWhereverTheSurfaceParticlesSit) {
  const seep::Scene s = seep::parse_scene(kFlume, "flume.toml");
  FlumeStart<2> start(s);
  auto& p = start.particles;
  const auto column = seep::gauge_column<2>(s, s.level_gauges[0]);
  const seep::LevelMeter<2> fraction(s, column, seep::LevelMeasure::fraction);
  const seep::LevelMeter<2> surface(s, column, seep::LevelMeasure::surface);
  EXPECT_NEAR(fraction.level(p), 0.2, 1e-9);
  for (double shift : {0.25, 0.5, 0.75}) {
    auto q = p;
    for (std::size_t i = 0; i < q.size(); ++i)
      if (q.type[i] == ParticleType::fluid) q.position[i][0] += shift * s.dx;
    // The kernel sum midway between two particle columns differs from that above one (h =
    // 1.2 dx): 1.4% of dx at half a spacing.
    EXPECT_NEAR(fraction.level(q), 0.2, 0.02 * s.dx) << "shift " << shift;
  }
  // Every other particle of the top row 0.55 dx to the right: half the columns hold two top-row
  // centres and half none, so the surface measure reads those a row low (dx/2 on the mean); the
  // water's edge has not moved.
  auto q = p;
  const double top = 0.2 - 0.5 * s.dx;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Vec2& x = q.position[i];
    if (q.type[i] != ParticleType::fluid || std::abs(x[1] - top) > 1e-9) continue;
    if (std::lround(x[0] / s.dx - 0.5) % 2 == 0) q.position[i][0] += 0.55 * s.dx;
  }
  EXPECT_NEAR(surface.level(q), 0.2 - 0.5 * s.dx, 0.1 * s.dx);
  EXPECT_NEAR(fraction.level(q), 0.2, 0.02 * s.dx);
  // 1% compressed toward the floor: the edge half a compressed spacing above the top row
  // (within the lattice effect above; measured 0.008 dx).
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid) p.position[i][1] *= 0.99;
  EXPECT_NEAR(fraction.level(p), 0.99 * 0.2, 0.02 * s.dx);
  // A dry window reads its floor.
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid) p.position[i][0] = 0.9;
  EXPECT_NEAR(fraction.level(p), 0.0, 1e-12);
}

// Next to a side wall the water beyond it is the mirror image of the water before it: a zone
// against the wall reads its flat lattice as anywhere else (without the image the column next to
// the wall reads 0.23 dx low, the zone's mean 0.02 dx).
TEST(LevelControl, FractionLevelMirrorsTheWaterAtASideWall) {
  const seep::Scene s = seep::parse_scene(kFlume, "flume.toml");
  const FlumeStart<2> start(s);
  const auto& p = start.particles;
  seep::WaterColumn<2> zone; // the flume's sea zone, 0 <= x <= 0.2, against the x- wall
  zone.lo = Vec2(0.0, 0.0);
  zone.hi = Vec2(0.2, 0.4);
  zone.ramp_hi[0] = s.dx;
  EXPECT_NEAR(seep::LevelMeter<2>(s, zone, seep::LevelMeasure::fraction).level(p), 0.2, 1e-9);
}

// The hydraulic measure reads the head of the water beneath the surface band: exact in a
// hydrostatic column, and a zone steers by the volume level plus that reading's offset from it,
// filtered over 1 s, which a checkpoint carries.
TEST(LevelControl, HydraulicLevelReadsTheHeadAndTheZoneFiltersItsOffset) {
  const seep::Scene s = seep::parse_scene(
      replaced(replaced(kFlume, "level = 0.24", "level = 0.2\nmeasure = \"hydraulic\""), "x = 0.25",
               "x = 0.25\nmeasure = \"hydraulic\""),
      "flume.toml");
  FlumeStart<2> start(s);
  auto& p = start.particles;
  const double rho_g = s.rho * 9.81;
  // Hydrostatic under a hydraulic level 5 mm above the water's volume level of 0.2 m.
  for (std::size_t i = 0; i < p.size(); ++i)
    p.pressure[i] = rho_g * (0.205 - p.position[i][1]);
  const seep::LevelMeter<2> gauge(s, seep::gauge_column<2>(s, s.level_gauges[0]),
                                  seep::LevelMeasure::hydraulic);
  EXPECT_NEAR(gauge.level(p), 0.205, 1e-9);
  seep::LevelController<2> zones(s);
  zones.start(p);
  EXPECT_NEAR(zones.level(p, 0), 0.2, 1e-12); // no offset yet
  const double dt = 0.1;
  zones.apply(p, 0.0, dt, start.mass); // 5 mm * (1 - e^-0.1) = 0.48 mm: under one particle
  const double offset = 0.005 * (1.0 - std::exp(-dt / 1.0));
  EXPECT_NEAR(zones.offsets()[0], offset, 1e-9);
  EXPECT_NEAR(zones.level(p, 0), 0.2 + offset, 1e-9);
  seep::LevelController<2> restarted(s);
  restarted.restore_offsets(zones.offsets());
  EXPECT_NEAR(restarted.level(p, 0), zones.level(p, 0), 1e-15);
  EXPECT_THROW(restarted.restore_offsets({}), seep::SceneError);
}

// A surface zone steers by its volume level plus the filtered offset of its surface reading
// from it (filter_time), or by the raw reading (filter_time = 0).
TEST(LevelControl, SurfaceZoneFiltersItsReadingsOffsetFromTheVolume) {
  for (const double tau : {0.0, 0.5}) {
    const seep::Scene s = seep::parse_scene(
        replaced(kFlume, "level = 0.24",
                 "level = 0.2\nmeasure = \"surface\"\nfilter_time = " + std::to_string(tau)),
        "flume.toml");
    FlumeStart<2> start(s);
    auto& p = start.particles;
    seep::LevelController<2> zones(s);
    zones.start(p);
    EXPECT_NEAR(zones.level(p, 0), 0.2, 1e-12);
    // 1% compressed: the surface reads 1.9 mm below the volume level (under one particle's
    // share, dx^2 / 0.2 m = 2 mm, so the zone adds nothing).
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == ParticleType::fluid) p.position[i][1] *= 0.99;
    const double surface = 0.99 * (0.2 - 0.5 * s.dx) + 0.5 * s.dx;
    const double dt = 0.1;
    const auto action = zones.apply(p, 0.0, dt, start.mass);
    EXPECT_EQ(action[0].added + action[0].removed, 0);
    const double expected = tau > 0 ? 0.2 + (surface - 0.2) * (1.0 - std::exp(-dt / tau)) : surface;
    EXPECT_NEAR(zones.level(p, 0), expected, 1e-12) << "filter_time " << tau;
  }
}

TEST(LevelControl, ZoneAddsBelowTargetAndRemovesAbove) {
  const seep::Scene s = seep::parse_scene(kFlume, "flume.toml");
  FlumeStart<2> start(s);
  auto& p = start.particles;
  seep::LevelController<2> zones(s);
  zones.start(p);
  ASSERT_EQ(zones.size(), 1u);
  EXPECT_NEAR(zones.level(p, 0), 0.2, 1e-12);
  const std::size_t before = p.count(ParticleType::fluid);
  // 4 cm below the target over a 0.2 m zone of 10 columns: 20 particles, at most 10 per call.
  const auto first = zones.apply(p, 0.0, 1e-3, start.mass);
  EXPECT_EQ(first[0].added, 10);
  for (int k = 0; k < 5; ++k)
    zones.apply(p, 0.0, 1e-3, start.mass);
  EXPECT_EQ(p.count(ParticleType::fluid), before + 20);
  EXPECT_NEAR(zones.level(p, 0), 0.24, s.dx * s.dx / 0.2); // within one particle's share
  // New water sits one spacing above the column, never closer than 0.9 dx to a particle.
  for (std::size_t i = before; i < p.size(); ++i)
    for (std::size_t j = 0; j < p.size(); ++j)
      if (j != i) {
        EXPECT_GT((p.position[i] - p.position[j]).norm(), 0.9 * s.dx - 1e-12);
      }
  // Above the target: the highest particles go.
  seep::Scene lower = seep::parse_scene(replaced(kFlume, "level = 0.24", "level = 0.18"), "f");
  seep::LevelController<2> drain(lower);
  drain.start(p);
  double top_before = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid && p.position[i][0] < 0.2)
      top_before = std::max(top_before, p.position[i][1]);
  for (int k = 0; k < 10; ++k)
    drain.apply(p, 0.0, 1e-3, start.mass);
  EXPECT_NEAR(drain.level(p, 0), 0.18, s.dx * s.dx / 0.2);
  EXPECT_EQ(p.count(ParticleType::fluid), before - 10);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid && p.position[i][0] < 0.2) {
      EXPECT_LT(p.position[i][1], 0.18);
    }
}

TEST(LevelControl, WaterTopStopsAtTheFirstWideGap) {
  std::vector<double> none;
  EXPECT_EQ(seep::water_top(none, 0.04), -std::numeric_limits<double>::infinity());
  std::vector<double> column{0.05, 0.01, 0.2, 0.03, 0.09};
  EXPECT_EQ(seep::water_top(column, 0.04), 0.09); // 0.09 - 0.05 = 0.04 is no gap; 0.2 is spray
  std::vector<double> spray_only{0.3};
  EXPECT_EQ(seep::water_top(spray_only, 0.04), 0.3);
}

// Water added by a zone lands on the water, not on spray above it: a drop five spacings above
// one column does not lift where that column's new particle goes (stacked on the drop, new
// water fell from its height and fed a rain: validation/README.md, the Kasama zone at 5 mm).
TEST(LevelControl, ZoneAddsOnTheWaterNotOnSprayAboveIt) {
  const seep::Scene s = seep::parse_scene(kFlume, "flume.toml");
  FlumeStart<2> start(s);
  auto& p = start.particles;
  seep::LevelController<2> zones(s);
  zones.start(p);
  const double top_row = 0.2 - 0.5 * s.dx;
  p.add(Vec2(0.07, top_row + 5 * s.dx), ParticleType::fluid, start.mass); // a drop over x = 0.07
  const std::size_t before = p.size();
  const auto added = zones.apply(p, 0.0, 1e-3, start.mass);
  EXPECT_EQ(added[0].added, 10); // one per column, the drop's too
  bool drop_column = false;
  for (std::size_t i = before; i < p.size(); ++i) {
    EXPECT_NEAR(p.position[i][1], top_row + s.dx, 1e-12) << "at x = " << p.position[i][0];
    drop_column = drop_column || std::abs(p.position[i][0] - 0.07) < 1e-12;
  }
  EXPECT_TRUE(drop_column);
}

TEST(LevelControl, InflowZoneOnlyAddsAndOutflowZoneOnlyRemoves) {
  const seep::Scene base = seep::parse_scene(kFlume, "flume.toml");
  const double mass = FlumeStart<2>(base).mass;
  // The zone's water stands at 0.2 m; targets 4 cm above it and 2 cm below it.
  auto moved = [&](const std::string& level, const std::string& role) {
    const seep::Scene s = seep::parse_scene(
        replaced(kFlume, "level = 0.24", level + "\nrole = \"" + role + "\""), "flume.toml");
    auto p = FlumeStart<2>(s).particles;
    seep::LevelController<2> zones(s);
    zones.start(p);
    int added = 0, removed = 0;
    for (int k = 0; k < 5; ++k) {
      const auto a = zones.apply(p, 0.0, 1e-3, mass);
      added += a[0].added;
      removed += a[0].removed;
    }
    return std::pair{added, removed};
  };
  EXPECT_EQ(moved("level = 0.24", "inflow"), std::pair(20, 0));
  EXPECT_EQ(moved("level = 0.24", "outflow"), std::pair(0, 0));
  EXPECT_EQ(moved("level = 0.18", "inflow"), std::pair(0, 0));
  EXPECT_EQ(moved("level = 0.18", "outflow"), std::pair(0, 10));
  EXPECT_EQ(moved("level = 0.18", "both"), std::pair(0, 10));
  const std::string error =
      error_of(replaced(kFlume, "level = 0.24", "level = 0.24\nrole = \"drain\""));
  EXPECT_NE(error.find("level_zones[0].role = \"drain\": must be one of \"inflow\""),
            std::string::npos)
      << error;
}

TEST(LevelControl, RampAndDamping) {
  const std::string text =
      replaced(replaced(kFlume, "level = 0.24", "level = 0.24\nramp_time = 2.0"), "name = \"sea\"",
               "name = \"sea\"\ndamping_time = 0.1");
  const seep::Scene s = seep::parse_scene(text, "flume.toml");
  FlumeStart<2> start(s);
  auto& p = start.particles;
  seep::LevelController<2> zones(s);
  zones.start(p);
  EXPECT_DOUBLE_EQ(zones.target(0, 0.0), 0.2);
  EXPECT_DOUBLE_EQ(zones.target(0, 1.0), 0.22);
  EXPECT_DOUBLE_EQ(zones.target(0, 3.0), 0.24);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == ParticleType::fluid) p.velocity[i] = Vec2(1.0, 0.0);
  zones.apply(p, 0.0, 0.1, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != ParticleType::fluid || p.velocity[i].norm() == 0.0) continue;
    const double x = p.position[i][0];
    if (x < 0.2 - 0.02) {
      EXPECT_NEAR(p.velocity[i][0], std::exp(-1.0), 1e-12) << x;
    }
    if (x > 0.2 + 0.02) {
      EXPECT_EQ(p.velocity[i][0], 1.0) << x;
    }
  }
}

// A zone with a sensor trims its target by the gauge's integrated miss, from the end of the ramp
// on (trim += dt / sensor_time (level - gauge)); the trim survives a restart.
TEST(LevelControl, SensorZoneTrimsItsTargetByTheGaugesMiss) {
  const std::string text = replaced(
      kFlume, "level = 0.24", "level = 0.21\nramp_time = 1.0\nsensor = \"mid\"\nsensor_time = 0.5");
  const seep::Scene s = seep::parse_scene(text, "flume.toml");
  FlumeStart<2> start(s);
  auto& p = start.particles;
  seep::LevelController<2> zones(s);
  zones.start(p);
  // The gauge at x = 0.25 m reads the still water's 0.2 m; the zone adds only within x < 0.2 m.
  const seep::LevelMeter<2> gauge(s, seep::gauge_column<2>(s, s.level_gauges[0]),
                                  seep::LevelMeasure::volume);
  ASSERT_NEAR(gauge.level(p), 0.2, 1e-12);
  zones.apply(p, 0.5, 0.1, start.mass); // during the ramp: no trim
  EXPECT_EQ(zones.trims()[0], 0.0);
  EXPECT_DOUBLE_EQ(zones.target(0, 0.5), 0.205);
  zones.apply(p, 1.0, 0.1, start.mass); // 1 cm short at the gauge
  ASSERT_NEAR(gauge.level(p), 0.2, 1e-12);
  EXPECT_NEAR(zones.trims()[0], 0.1 / 0.5 * 0.01, 1e-12);
  EXPECT_NEAR(zones.target(0, 1.0), 0.212, 1e-12);
  seep::LevelController<2> restarted(s);
  restarted.restore_start_levels(zones.start_levels());
  restarted.restore_trims(zones.trims());
  EXPECT_DOUBLE_EQ(restarted.target(0, 2.0), zones.target(0, 2.0));
  EXPECT_THROW(restarted.restore_trims({}), seep::SceneError);
  // A zone without a sensor has no trim.
  seep::LevelController<2> plain(seep::parse_scene(kFlume, "flume.toml"));
  EXPECT_EQ(plain.trims(), std::vector<double>{0.0});

  EXPECT_NE(error_of(replaced(kFlume, "level = 0.24", "level = 0.24\nsensor = \"far\""))
                .find("level_zones[0].sensor = \"far\": no [[level_gauges]] entry of that name "
                      "(the scene's: mid)"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kFlume, "level = 0.24", "level = 0.24\nsensor_time = 0.0"))
                .find("level_zones[0].sensor_time = 0.0"),
            std::string::npos);
}

// sensor_trim = "offset": from the end of the ramp the trim is the zone's reading minus the
// gauge's, averaged over sensor_time (trim += (1 - exp(-dt / sensor_time)) ((zone - gauge) -
// trim)), not the gauge's integrated miss: where the two read the same, no trim, whatever the
// gauge misses the target by.
TEST(LevelControl, OffsetSensorZoneTrimsItsTargetByTheReadingsDifference) {
  const std::string text =
      replaced(kFlume, "level = 0.24",
               "level = 0.21\nramp_time = 1.0\nsensor = \"mid\"\nsensor_time = 0.5\n"
               "sensor_trim = \"offset\"");
  const seep::Scene s = seep::parse_scene(text, "flume.toml");
  ASSERT_EQ(s.level_zones[0].sensor_trim, seep::LevelSensorTrim::offset);
  FlumeStart<2> start(s);
  auto& p = start.particles;
  const seep::LevelMeter<2> gauge(s, seep::gauge_column<2>(s, s.level_gauges[0]),
                                  seep::LevelMeasure::volume);
  {
    // Zone and gauge both read the still water's 0.2 m, 1 cm short of the target: no trim.
    seep::LevelController<2> still(s);
    still.start(p);
    auto q = p;
    still.apply(q, 1.0, 0.1, start.mass);
    EXPECT_NEAR(still.trims()[0], 0.0, 1e-15);
  }
  seep::LevelController<2> zones(s);
  zones.start(p);
  zones.apply(p, 0.5, 0.1, start.mass); // during the ramp: no trim; water added in the zone
  EXPECT_EQ(zones.trims()[0], 0.0);
  const double zone = zones.level(p, 0);
  ASSERT_GT(zone, 0.2 + 1e-3);
  ASSERT_NEAR(gauge.level(p), 0.2, 1e-12); // the zone adds only within x < 0.2 m
  const double rate = 1.0 - std::exp(-0.1 / 0.5);
  zones.apply(p, 1.0, 0.1, start.mass);
  EXPECT_NEAR(zones.trims()[0], rate * (zone - 0.2), 1e-12);
  EXPECT_NEAR(zones.target(0, 1.0), 0.21 + rate * (zone - 0.2), 1e-12);
  const double trim = zones.trims()[0], zone2 = zones.level(p, 0);
  zones.apply(p, 1.1, 0.1, start.mass);
  EXPECT_NEAR(zones.trims()[0], trim + rate * (zone2 - 0.2 - trim), 1e-12);

  EXPECT_NE(error_of(replaced(kFlume, "level = 0.24", "level = 0.24\nsensor_trim = \"pid\""))
                .find("level_zones[0].sensor_trim = \"pid\": must be \"integral\" or \"offset\""),
            std::string::npos);
}

// Water particles on the lattice with a prescribed head h(x, z); the markers read it back.
void set_head(seep::ParticleStore<2>& p, const seep::Scene& s, double gx, double gz) {
  const double rho_g = s.rho * 9.81;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& x = p.position[i];
    const double head = 0.05 + gx * x[0] + gz * x[1];
    p.pressure[i] = rho_g * (head - x[1] + s.head_datum);
  }
}

// The flume's markers, its water at the lattice's summation density (a full support's).
seep::MoundMarkers<2> markers_of(const seep::Scene& s, FlumeStart<2>& start) {
  for (double& rho : start.particles.density)
    rho = s.rho;
  return seep::MoundMarkers<2>(s, start.kernel, seep::periodic_box<2>(s));
}

TEST(MoundMarkers, ReadALinearHeadAndItsGradientAndFlagTheCriticalGradient) {
  for (const std::string gradient : {"corrected", "symmetric"}) {
    const std::string text = replaced(kFlume, "specific_gravity = 2.03",
                                      "specific_gravity = 2.03\ngradient = \"" + gradient + "\"");
    const seep::Scene s = seep::parse_scene(text, "flume.toml");
    FlumeStart<2> start(s);
    auto& p = start.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      p.density[i] = s.rho; // the lattice's summation density in a full support
    seep::MoundMarkers<2> markers(s, start.kernel, seep::periodic_box<2>(s));
    const auto& m = markers.series();
    ASSERT_GT(m.size(), 10u);
    EXPECT_EQ(m.names[0], "G1");
    EXPECT_EQ(m.is_gauge[0], 1);
    const double ic = (2.03 - 1.0) * (1.0 - 0.45);
    EXPECT_NEAR(m.critical_gradient[0], ic, 1e-12); // (Gs - 1)/(1 + e), e = eps/(1 - eps)
    // |i| = 0.3: below i_c = 0.5665; then 0.8: above.
    set_head(p, s, 0.3, 0.0);
    markers.sample(p, 0.0);
    set_head(p, s, 0.8, 0.0);
    markers.sample(p, 1.0);
    const std::size_t nm = m.size();
    // The gauge G1 (0.5, 0.05) has a full support of water (solid and walls are beyond 2h).
    const double head1 = 0.05 + 0.8 * 0.5;
    EXPECT_NEAR(m.shepard.head[nm + 0], head1, 1e-12);
    EXPECT_NEAR(m.eq14.head[nm + 0], head1, 0.02 * head1);    // eq. 14 is off by 1 - sum W V
    const double tol = gradient == "corrected" ? 1e-9 : 0.03; // symmetric: lattice moment floor
    EXPECT_NEAR(m.shepard.gradient[(nm + 0) * 2], 0.8, tol * 0.8) << gradient;
    EXPECT_NEAR(m.shepard.gradient[(nm + 0) * 2 + 1], 0.0, tol) << gradient;
    EXPECT_EQ(m.shepard.movable[0], 0);
    EXPECT_EQ(m.shepard.movable[nm + 0], 1);
    EXPECT_EQ(m.shepard.onset[0], 1.0);
  }
}

TEST(MoundMarkers, AveragingRemovesAStepToStepOscillationAndDecidesTheStateOnTheMean) {
  // The head gradient alternates 0.3 +- 0.4 from step to step (0.7 is above i_c = 0.5665, -0.1
  // below): the instant's samples flag the marker movable; averaged over the steps (time
  // constant 20 steps) the gradient settles at 0.3 and the marker stays fixed, the start-up's
  // first 0.7 included (no state before one time constant).
  for (const double tau : {0.0, 0.2}) {
    const seep::Scene s = seep::parse_scene(
        replaced(kFlume, "specific_gravity = 2.03",
                 "specific_gravity = 2.03\ngradient = \"corrected\"\naveraging_time = " +
                     std::to_string(tau)),
        "flume.toml");
    FlumeStart<2> start(s);
    auto& p = start.particles;
    seep::MoundMarkers<2> markers = markers_of(s, start);
    const double dt = 0.01;
    int movable = 0;
    for (int step = 1; step <= 400; ++step) {
      set_head(p, s, 0.3 + (step % 2 ? 0.4 : -0.4), 0.0);
      markers.observe(p, step * dt, dt);
      if (step % 10 == 5) { // odd steps: 0.7 at the instant
        markers.sample(p, step * dt);
        movable +=
            markers.series()
                .shepard.movable[(markers.series().times.size() - 1) * markers.series().size()];
      }
    }
    const auto& m = markers.series();
    const double last = m.shepard.gradient[(m.times.size() - 1) * m.size() * 2];
    if (tau == 0.0) {
      EXPECT_EQ(movable, 40);
      EXPECT_NEAR(last, 0.7, 1e-9);
    } else {
      EXPECT_EQ(movable, 0);
      // The mean of an alternating +-0.4 under weights a(1-a)^k, a = 1 - exp(-dt/tau): the
      // last sample (an odd step) sits 0.4 a/(2 - a) above 0.3.
      const double a = 1.0 - std::exp(-dt / tau);
      EXPECT_NEAR(last, 0.3 + 0.4 * a / (2.0 - a), 1e-6);
      EXPECT_EQ(m.averaging_time, 0.2);
    }
  }
}

TEST(MoundMarkers, TheSceneCriterionDecidesTheState) {
  // A horizontal gradient of 0.8 (> i_c) flags G1 under the paper's |i| and not under the
  // upward reading; an upward one of 0.8 flags it under both.
  for (const std::string criterion : {"magnitude", "upward"}) {
    const seep::Scene s = seep::parse_scene(
        replaced(kFlume, "specific_gravity = 2.03",
                 "specific_gravity = 2.03\ngradient = \"corrected\"\ncriterion = \"" + criterion +
                     "\""),
        "flume.toml");
    FlumeStart<2> start(s);
    auto& p = start.particles;
    seep::MoundMarkers<2> markers = markers_of(s, start);
    const auto& m = markers.series();
    EXPECT_EQ(m.criterion, criterion);
    set_head(p, s, 0.8, 0.0);
    markers.sample(p, 0.5);
    set_head(p, s, 0.0, -0.8);
    markers.sample(p, 1.0);
    EXPECT_EQ(m.shepard.movable[0], criterion == "magnitude" ? 1 : 0) << criterion;
    EXPECT_EQ(m.shepard.movable[m.size()], 1) << criterion;
    EXPECT_EQ(m.shepard.onset[0], criterion == "magnitude" ? 0.5 : 1.0) << criterion;
  }
}

// The flume's markers under the heave prism (with `extra` scene lines under [markers]),
// sampled once on a head of 0.05 - 0.8 z in the mound (z < 0.1, the crest) and constant above.
seep::MarkerSeries heave_prism_markers(const std::string& extra = "") {
  const seep::Scene s = seep::parse_scene(
      replaced(kFlume, "specific_gravity = 2.03",
               "specific_gravity = 2.03\ngradient = \"corrected\"\ncriterion = \"heave_prism\"" +
                   extra),
      "flume.toml");
  FlumeStart<2> start(s);
  auto& p = start.particles;
  const double rho_g = s.rho * 9.81;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.density[i] = s.rho;
    const double z = p.position[i][1];
    p.pressure[i] = rho_g * (0.05 - 0.8 * std::min(z, 0.1) - z + s.head_datum);
  }
  seep::MoundMarkers<2> markers(s, start.kernel, seep::periodic_box<2>(s));
  markers.sample(p, 1.0);
  return markers.series();
}

TEST(MoundMarkers, TheHeavePrismReachesFromTheMarkerToTheOpenWaterAboveTheMound) {
  // Head 0.05 - 0.8 z in the mound (z < 0.1, the crest) and constant above: the water above
  // the mound is still. The marker at (0.41, 0.05) under the free crest: depth 0.05, exit in the
  // water; (h - h_exit)/d = 0.8, exact (Shepard is exact for the linear and the constant head
  // it sees). G1 (0.5, 0.05) is under the caisson: no exit, no reading, fixed.
  const seep::MarkerSeries m = heave_prism_markers();
  std::size_t crest = m.size();
  for (std::size_t j = 0; j < m.size(); ++j)
    if (std::abs(m.positions[2 * j] - 0.41) < 1e-9 &&
        std::abs(m.positions[2 * j + 1] - 0.05) < 1e-9)
      crest = j;
  ASSERT_LT(crest, m.size());
  EXPECT_NEAR(m.prism_depth[crest], 0.05, 1e-9);
  EXPECT_TRUE(std::isnan(m.prism_depth[0])); // G1, under the caisson: no prism
  EXPECT_NEAR(m.shepard.head[crest] - m.shepard.exit_head[crest], 0.8 * 0.05, 1e-9);
  EXPECT_TRUE(std::isnan(m.shepard.exit_head[0]));
  EXPECT_EQ(m.shepard.movable[crest], 1);
  EXPECT_EQ(m.shepard.movable[0], 0);
  EXPECT_EQ(m.criterion, "heave_prism");
}

TEST(MoundMarkers, APrismShallowerThanTheLeastDepthHasNoReading) {
  // The head of the test above, which flags the crest marker (depth 0.05, reading 0.8 > i_c =
  // 0.567). Below a least depth of 0.06 its prism is no body of soil: no prism, fixed; at 0.04
  // it keeps its prism and its flag. Unset, the least depth is the region's D50 (0.01): the
  // top row (depth 0.01 at spacing 0.02) keeps its prism, as deep as one grain.
  auto crest_state = [&](const std::string& least) {
    const seep::MarkerSeries m =
        heave_prism_markers(least.empty() ? "" : "\nmin_prism_depth = " + least);
    std::size_t crest = m.size(), top = m.size();
    for (std::size_t j = 0; j < m.size(); ++j) {
      if (std::abs(m.positions[2 * j] - 0.41) < 1e-9) {
        if (std::abs(m.positions[2 * j + 1] - 0.05) < 1e-9) crest = j;
        if (std::abs(m.positions[2 * j + 1] - 0.09) < 1e-9) top = j;
      }
    }
    EXPECT_LT(crest, m.size());
    EXPECT_LT(top, m.size());
    return std::tuple{m.prism_depth[crest], m.shepard.movable[crest], m.prism_depth[top]};
  };
  const auto [deep_depth, deep_movable, deep_top] = crest_state("0.06");
  EXPECT_TRUE(std::isnan(deep_depth));
  EXPECT_EQ(deep_movable, 0);
  EXPECT_TRUE(std::isnan(deep_top));
  const auto [shallow_depth, shallow_movable, shallow_top] = crest_state("0.04");
  EXPECT_NEAR(shallow_depth, 0.05, 1e-9);
  EXPECT_EQ(shallow_movable, 1);
  EXPECT_TRUE(std::isnan(shallow_top)); // depth 0.01 < 0.04
  const auto [grain_depth, grain_movable, grain_top] = crest_state("");
  EXPECT_NEAR(grain_depth, 0.05, 1e-9);
  EXPECT_EQ(grain_movable, 1);
  EXPECT_NEAR(grain_top, 0.01, 1e-9);
}

TEST(MoundMarkers, ALeastPrismDepthOutsideTheRegionIsASceneError) {
  auto error_of = [](const std::string& least) -> std::string {
    try {
      seep::parse_scene(replaced(kFlume, "specific_gravity = 2.03",
                                 "specific_gravity = 2.03\nmin_prism_depth = " + least),
                        "flume.toml");
    } catch (const seep::SceneError& e) {
      return e.what();
    }
    return "parsed";
  };
  for (const std::string bad : {"0.1", "0.25", "0.0", "-0.01"}) {
    const std::string message = error_of(bad);
    EXPECT_NE(message.find("markers.min_prism_depth"), std::string::npos) << message;
    EXPECT_NE(message.find(bad), std::string::npos) << message;
  }
  EXPECT_NE(error_of("0.25").find("less than the height of porous[0] (0.1 m)"), std::string::npos);
  EXPECT_EQ(error_of("0.02"), "parsed");
}

TEST(MoundMarkers, TheHeadCountsTheBodyForcesPotential) {
  // Water at rest under gravity and an extra uniform body force f = (0.3, 2.0): its pressure
  // is that of the body acceleration b = g + f, P = rho b.x + c, and its head (P/rho - b.x)/g
  // is uniform: no gradient, although P/(rho g) + z alone has one of (0.3, 2.0)/g.
  const seep::Scene s =
      seep::parse_scene(replaced(kFlume, "specific_gravity = 2.03",
                                 "specific_gravity = 2.03\ngradient = \"corrected\""),
                        "flume.toml");
  FlumeStart<2> start(s);
  auto& p = start.particles;
  const Vec2 f(0.3, 2.0), b = Vec2(0.0, -9.81) + f;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.density[i] = s.rho;
    p.pressure[i] = s.rho * (b.dot(p.position[i]) + 5.0);
  }
  seep::MoundMarkers<2> markers(s, start.kernel, seep::periodic_box<2>(s));
  markers.sample(p, 0.5);
  markers.set_body_force([f](const Vec2&, double) { return f; });
  markers.sample(p, 1.0);
  const auto& m = markers.series();
  const std::size_t nm = m.size();
  EXPECT_NEAR(m.shepard.gradient[0], 0.3 / 9.81, 1e-9);
  EXPECT_NEAR(m.shepard.gradient[1], 2.0 / 9.81, 1e-9);
  EXPECT_NEAR(m.shepard.gradient[nm * 2], 0.0, 1e-9);
  EXPECT_NEAR(m.shepard.gradient[nm * 2 + 1], 0.0, 1e-9);
  EXPECT_NEAR(m.shepard.head[nm], 5.0 / 9.81 - s.head_datum, 1e-9);
}

TEST(SceneErrors, FlumeKeys) {
  EXPECT_NE(error_of(replaced(kFlume, "level = 0.24", "level = 0.5"))
                .find("level_zones[0].level = 0.5: must lie inside the zone's height"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kFlume, "specific_gravity = 2.03\n", ""))
                .find("markers.specific_gravity: missing required key"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kFlume, "position = [0.5, 0.05]", "position = [0.9, 0.05]"))
                .find("gauges[0].position = [0.9, 0.05]: must lie inside a porous region"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kFlume, "x = 0.25", "x = 0.99"))
                .find("level_gauges[0].x = 0.99: the gauge's column"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kFlume, "hi = [0.56, 0.3]", "hi = [0.56, 0.5]"))
                .find("solids[0].hi = [0.56, 0.5]: must lie inside the domain"),
            std::string::npos);
  EXPECT_NE(error_of(kFlume + "[[gauges]]\nname = \"G1\"\nposition = [0.5, 0.07]\n")
                .find("gauges[1].name = \"G1\": duplicate gauge name"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kFlume, "specific_gravity = 2.03", "specific_gravity = 0.9"))
                .find("markers.specific_gravity = 0.9: must be > 1"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kFlume, "x = 0.25", "x = 0.25\nmeasure = \"top\""))
                .find("level_gauges[0].measure = \"top\""),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kFlume, "spacing = 0.02", "spacing = 0.02\nporous = 3"))
                .find("markers.porous = 3: no such porous region"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kFlume, "spacing = 0.02", "spacing = 0.02\ncriterion = \"up\""))
                .find("markers.criterion = \"up\""),
            std::string::npos);
}

// The flume in 3D: a slab 8 dx across, periodic in y, its mound and caisson the prisms of the
// 2D scene's polygons. Every y layer of the 3D lattice is the 2D scene: per particle type and
// for the markers, 8 times the 2D counts, at the 2D positions.
TEST(Flume, PolygonsIn3DArePrismsAcrossTheDomain) {
  const std::string caisson = "[[solids]]\nlo = [0.44, 0.1]\nhi = [0.56, 0.3]";
  const std::string prism = "[[solids]]\nshape = \"polygon\"\n"
                            "vertices = [[0.44, 0.1], [0.56, 0.1], [0.56, 0.3], [0.44, 0.3]]";
  const std::string flat = replaced(kFlume, caisson, prism);
  std::string slab = replaced(flat, "dimension = 2", "dimension = 3");
  slab = replaced(slab, "lo = [0.0, 0.0]\nhi = [1.0, 0.4]",
                  "lo = [0.0, 0.0, 0.0]\nhi = [1.0, 0.16, 0.4]\nperiodic = [false, true, false]");
  slab = replaced(slab, "lo = [0.0, 0.0]\nhi = [1.0, 0.2]",
                  "lo = [0.0, 0.0, 0.0]\nhi = [1.0, 0.16, 0.2]");
  slab = replaced(slab, "\"y-\"", "\"z-\"");
  slab = replaced(slab, "lo = [0.0, 0.0]\nhi = [0.2, 0.4]",
                  "lo = [0.0, 0.0, 0.0]\nhi = [0.2, 0.16, 0.4]");
  slab = replaced(slab, "position = [0.5, 0.05]", "position = [0.5, 0.08, 0.05]");
  const seep::Scene s2 = seep::parse_scene(flat, "flume.toml");
  const seep::Scene s3 = seep::parse_scene(slab, "slab.toml");
  const auto& mound = s3.porous[0].region;
  EXPECT_EQ(mound.lo, (std::vector<double>{0.3, 0.0, 0.0}));
  EXPECT_EQ(mound.hi, (std::vector<double>{0.7, 0.16, 0.1}));

  const FlumeStart<2> start2(s2);
  const FlumeStart<3> start3(s3);
  const auto& p2 = start2.particles;
  const auto& p3 = start3.particles;
  for (const auto type : {ParticleType::fluid, ParticleType::wall, ParticleType::dummy})
    EXPECT_EQ(p3.count(type), 8 * p2.count(type)) << static_cast<int>(type);
  std::map<std::pair<long, long>, int> layers; // (x, z) lattice point -> particles across y
  for (std::size_t i = 0; i < p3.size(); ++i)
    ++layers[{std::lround(p3.position[i][0] / 0.01), std::lround(p3.position[i][2] / 0.01)}];
  for (std::size_t i = 0; i < p2.size(); ++i)
    EXPECT_EQ(
        (layers[{std::lround(p2.position[i][0] / 0.01), std::lround(p2.position[i][1] / 0.01)}]),
        8);
  // The caisson as a polygon is built as the box was: 28 wall and 32 dummy points per layer.
  const seep::Scene box = seep::parse_scene(kFlume, "flume.toml");
  const FlumeStart<2> start_box(box);
  const auto& pb = start_box.particles;
  EXPECT_EQ(p2.count(ParticleType::wall), pb.count(ParticleType::wall));
  EXPECT_EQ(p2.count(ParticleType::dummy), pb.count(ParticleType::dummy));

  const seep::PeriodicBox<2> b2 = seep::periodic_box<2>(s2);
  const seep::PeriodicBox<3> b3 = seep::periodic_box<3>(s3);
  const seep::MoundMarkers<2> m2(s2, start2.kernel, b2);
  const seep::MoundMarkers<3> m3(s3, start3.kernel, b3);
  EXPECT_EQ(m3.size() - 1, 8 * (m2.size() - 1)); // the gauge G1 once in each
  // Estimated like the lattice: a prism's cells are its section's times the layers across y.
  EXPECT_NEAR(seep::estimate_particles(s3).fluid, 8 * seep::estimate_particles(s2).fluid, 1e-9);

  // A 3D vertex is (x, z): one outside the domain's z range is refused, naming it.
  const std::string error =
      error_of(replaced(slab, "[0.6, 0.1], [0.4, 0.1]", "[0.6, 0.1], [0.4, 0.5]"));
  EXPECT_NE(error.find("porous[0].vertices = [[0.3, 0.0], [0.7, 0.0], [0.6, 0.1], [0.4, 0.5]]: "
                       "vertex 3 must lie inside the domain"),
            std::string::npos)
      << error;
}

TEST(Flume, RunsWithChangingParticleCountAndWritesLevelsAndMarkers) {
  const seep::Scene s = seep::parse_scene(kFlume, "flume.toml");
  seep::Simulation<2> sim(s);
  const std::size_t before = sim.particles().count(ParticleType::fluid);
  const auto run = sim.run();
  ASSERT_EQ(run.status, seep::RunStatus::ok) << run.message;
  EXPECT_GT(run.particles_added, 0);
  EXPECT_EQ(sim.particles().count(ParticleType::fluid),
            before + run.particles_added - run.particles_removed);
  const auto& levels = sim.level_series();
  ASSERT_EQ(levels.names.size(), 2u);
  EXPECT_EQ(levels.names[1], "zone:sea");
  EXPECT_EQ(levels.level[0].size(), sim.probe_series().times.size());
  // t_end = 0.01 s, interval 0.05 s: sampled once, at the end.
  EXPECT_EQ(sim.marker_series().times.size(), 1u);
  EXPECT_GT(sim.marker_series().times[0], 0.0);
}

} // namespace
