// Checkpoint and restart: a run continued from a checkpoint takes the same steps as the run that
// wrote it, bit for bit (same binary, one thread: nothing in the step depends on anything but
// the state the checkpoint holds, and doubles are stored as IEEE binary64). Also the stop flag
// (what SIGINT raises) and the refusal of files that are no checkpoint.
#include "seep/checkpoint.hpp"
#include "seep/scene.hpp"
#include "seep/simulation.hpp"

#include "flume_scene.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <bit>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// The shared flume, run longer with every piece of state carried between steps in play: the
// midpoint scheme (the last viscous term), explicit drag in the mound (the dt limit reads the
// last geometry's drag coefficients), the level zone adding water (the count changes), the level
// gauge, the markers with their running averages, and a probe.
seep::Scene flume_scene() {
  return seep::parse_scene(
      seep::test::kFlume + "[[probes]]\nname = \"p\"\nposition = [0.3, 0.05]\n",
      "restart_flume.toml",
      {"solver.time_scheme=midpoint", "solver.drag_treatment=explicit", "time.t_end=0.06",
       "output.interval=0.02", "markers.interval=0.01", "markers.averaging_time=0.02"});
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SEEP_TEST_OUTPUT_DIR) / "checkpoint" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Bitwise equality, NaN included (dry markers record NaN).
void expect_identical(const std::vector<double>& a, const std::vector<double>& b,
                      const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  std::size_t differ = 0, first = a.size();
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) {
      if (differ++ == 0) first = i;
    }
  EXPECT_EQ(differ, 0u) << what << ": " << differ << " of " << a.size()
                        << " values differ, first at " << first << " (" << a[first] << " vs "
                        << b[first] << ")";
}

template <int Dim> std::vector<double> flat(const std::vector<seep::Vec<Dim>>& v) {
  std::vector<double> out;
  for (const auto& x : v)
    out.insert(out.end(), x.data(), x.data() + Dim);
  return out;
}

void expect_same_run(const seep::Simulation<2>& a, const seep::RunSummary& sa,
                     const seep::Simulation<2>& b, const seep::RunSummary& sb) {
  EXPECT_EQ(sa.status, sb.status);
  EXPECT_EQ(sa.steps, sb.steps);
  EXPECT_EQ(sa.time, sb.time);
  EXPECT_EQ(sa.dt_min, sb.dt_min);
  EXPECT_EQ(sa.dt_max, sb.dt_max);
  EXPECT_EQ(sa.max_speed, sb.max_speed);
  EXPECT_EQ(sa.ppe_iterations, sb.ppe_iterations);
  EXPECT_EQ(sa.particles_added, sb.particles_added);
  EXPECT_EQ(sa.particles_removed, sb.particles_removed);
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  ASSERT_EQ(pa.size(), pb.size());
  expect_identical(flat<2>(pa.position), flat<2>(pb.position), "positions");
  expect_identical(flat<2>(pa.velocity), flat<2>(pb.velocity), "velocities");
  expect_identical(pa.pressure, pb.pressure, "pressures");
  expect_identical(pa.density, pb.density, "densities");
  expect_identical(a.probe_series().times, b.probe_series().times, "probe times");
  expect_identical(a.probe_series().pressure[0], b.probe_series().pressure[0], "probe pressure");
  for (std::size_t k = 0; k < a.level_series().level.size(); ++k)
    expect_identical(a.level_series().level[k], b.level_series().level[k], "levels");
  expect_identical(a.marker_series().times, b.marker_series().times, "marker times");
  expect_identical(a.marker_series().shepard.head, b.marker_series().shepard.head, "marker heads");
  expect_identical(a.marker_series().eq14.gradient, b.marker_series().eq14.gradient,
                   "marker gradients");
}

TEST(Checkpoint, RestartedRunMatchesTheContinuousRunBitwise) {
  const seep::Scene scene = flume_scene();
  seep::Simulation<2> continuous(scene);
  const seep::RunSummary sc = continuous.run();
  ASSERT_EQ(sc.status, seep::RunStatus::ok) << sc.message;
  ASSERT_GE(sc.steps, 9);
  ASSERT_GT(sc.particles_added, 0) << "the level zone should add water: the count must change";

  // One checkpoint, after two thirds of the steps (the next multiple lies beyond the end).
  const long every = 2 * sc.steps / 3;
  const fs::path file = scratch("bitwise") / "restart_flume.checkpoint.h5";
  seep::Simulation<2> writer(scene);
  seep::RunOptions options;
  options.checkpoint_file = file;
  options.checkpoint_every = every;
  const seep::RunSummary sw = writer.run(options);
  // Writing checkpoints does not change the run.
  expect_same_run(continuous, sc, writer, sw);

  const seep::Checkpoint checkpoint = seep::read_checkpoint(file);
  EXPECT_EQ(checkpoint.step, every);
  EXPECT_LT(checkpoint.time, sc.time);
  EXPECT_FALSE(fs::exists(file.string() + ".partial"));
  seep::Simulation<2> restarted(seep::parse_scene(checkpoint.scene_text, checkpoint.scene_path));
  seep::RunOptions from;
  from.restart = &checkpoint;
  const seep::RunSummary sr = restarted.run(from);
  expect_same_run(continuous, sc, restarted, sr);
}

// What SIGINT does in the CLI: the flag stops the run after the step in progress, with a
// checkpoint from which the run continues as if never stopped.
TEST(Checkpoint, StopFlagEndsTheRunWithACheckpointToContinueFrom) {
  const seep::Scene scene = flume_scene();
  seep::Simulation<2> continuous(scene);
  const seep::RunSummary sc = continuous.run();
  ASSERT_EQ(sc.status, seep::RunStatus::ok) << sc.message;

  const fs::path dir = scratch("stop");
  volatile std::sig_atomic_t stop = 1; // raised before the first step: stops after it
  seep::Simulation<2> stopped(scene);
  seep::RunOptions options;
  options.run_file = dir / "restart_flume.h5";
  options.checkpoint_file = dir / "restart_flume.checkpoint.h5";
  options.stop = &stop;
  const seep::RunSummary ss = stopped.run(options);
  EXPECT_EQ(ss.status, seep::RunStatus::interrupted);
  EXPECT_EQ(ss.steps, 1);
  EXPECT_TRUE(fs::exists(dir / "restart_flume.h5")) << "an interrupted run still finishes its file";

  const seep::Checkpoint checkpoint = seep::read_checkpoint(*options.checkpoint_file);
  EXPECT_EQ(checkpoint.step, 1);
  seep::Simulation<2> restarted(scene);
  seep::RunOptions from;
  from.restart = &checkpoint;
  const seep::RunSummary sr = restarted.run(from);
  expect_same_run(continuous, sc, restarted, sr);
}

// No HDF5 object stays open after a run that wrote its run file and checkpoints, after reading
// a checkpoint back, or after refusing a file (ci/lsan-open-mpi.supp: LeakSanitizer does not
// see libhdf5's allocations).
TEST(Checkpoint, LeavesNoHdfObjectOpen) {
  auto open_objects = [] { return H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL); };
  const fs::path dir = scratch("objects");
  seep::Simulation<2> sim(flume_scene());
  seep::RunOptions options;
  options.run_file = dir / "restart_flume.h5";
  options.checkpoint_file = dir / "restart_flume.checkpoint.h5";
  options.checkpoint_every = 2;
  ASSERT_EQ(sim.run(options).status, seep::RunStatus::ok);
  EXPECT_EQ(open_objects(), 0) << "after the run";
  const seep::Checkpoint checkpoint = seep::read_checkpoint(*options.checkpoint_file);
  EXPECT_EQ(open_objects(), 0) << "after reading the checkpoint";
  EXPECT_THROW(seep::read_checkpoint(*options.run_file), seep::SceneError);
  EXPECT_EQ(open_objects(), 0) << "after refusing a run file as a checkpoint";
}

TEST(Checkpoint, FilesThatAreNoCheckpointAreBadInput) {
  const fs::path dir = scratch("refused");
  EXPECT_THROW(seep::read_checkpoint(dir / "missing.h5"), seep::SceneError);
  std::ofstream(dir / "text.h5") << "not HDF5";
  EXPECT_THROW(seep::read_checkpoint(dir / "text.h5"), seep::SceneError);
  // A run file is HDF5 but no checkpoint.
  seep::Simulation<2> sim(flume_scene());
  seep::RunOptions options;
  options.run_file = dir / "run.h5";
  volatile std::sig_atomic_t stop = 1;
  options.stop = &stop;
  sim.run(options);
  try {
    seep::read_checkpoint(dir / "run.h5");
    ADD_FAILURE() << "a run file was read as a checkpoint";
  } catch (const seep::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("not a seepsph checkpoint"), std::string::npos)
        << e.what();
  }
}

// The checkpoint of the flume stopped after its first step (the flag set before the run).
seep::Checkpoint first_step_checkpoint(const std::string& folder) {
  const fs::path file = scratch(folder) / "c.h5";
  seep::Simulation<2> sim(flume_scene());
  seep::RunOptions options;
  options.checkpoint_file = file;
  volatile std::sig_atomic_t stop = 1;
  options.stop = &stop;
  sim.run(options);
  return seep::read_checkpoint(file);
}

TEST(Checkpoint, CheckpointOfAnotherSceneIsRefused) {
  const seep::Checkpoint checkpoint = first_step_checkpoint("other");
  // The flume without the probe: the checkpoint's series no longer fit.
  seep::Simulation<2> other(seep::parse_scene(seep::test::kFlume, "other.toml"));
  seep::RunOptions from;
  from.restart = &checkpoint;
  EXPECT_THROW(other.run(from), seep::SceneError);
}

// A checkpoint whose AMG levels are damaged is bad input, named as such, not a crash or an
// internal error: arrays that do not add up, a column past its level, a zero diagonal.
TEST(Checkpoint, DamagedAmgLevelsAreBadInput) {
  const seep::Checkpoint good = first_step_checkpoint("levels");
  ASSERT_GE(good.ppe_level_shapes.size(), 9u) << "the flume's hierarchy should have levels";
  auto refused = [&](const seep::Checkpoint& damaged, const std::string& why) {
    seep::Simulation<2> restarted(seep::parse_scene(damaged.scene_text, damaged.scene_path));
    seep::RunOptions from;
    from.restart = &damaged;
    try {
      restarted.run(from);
      ADD_FAILURE() << why << ": restarted";
    } catch (const seep::SceneError& e) {
      EXPECT_TRUE(std::string(e.what()).find("PPE") != std::string::npos ||
                  std::string(e.what()).find("AMG") != std::string::npos)
          << why << ": " << e.what();
    }
  };
  seep::Checkpoint short_shapes = good;
  short_shapes.ppe_level_shapes.resize(good.ppe_level_shapes.size() - 3);
  refused(short_shapes, "a level missing");
  seep::Checkpoint wide = good;
  wide.ppe_level_columns.back() = 1 << 20;
  refused(wide, "a column past its level");
  seep::Checkpoint singular = good;
  std::fill(singular.ppe_level_values.end() - good.ppe_level_shapes.back(),
            singular.ppe_level_values.end(), 0.0);
  refused(singular, "a zero coarsest level");
}

} // namespace
