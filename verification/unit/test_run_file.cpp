// RunFile: layout and values round-trip through the HDF5 C API, crash safety (.partial handling
// and replacing an earlier file only at the end), 3D, empty runs, and a sample file for the
// h5py/XDMF check in check_run_file.py.
#include "seep/run_file.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using seep::ProbeSeries;
using seep::RunFile;
using seep::RunMetadata;
using seep::SnapshotView;

namespace {

// ---------------------------------------------------------------------------------------------
// Reading back with the C API (independent of the writer's helpers).

class Id {
public:
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5 call failed in test reader");
  }
  Id(Id&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id& operator=(Id&&) = delete;
  ~Id() {
    if (id_ >= 0) close_(id_);
  }
  operator hid_t() const { return id_; }

private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

struct Array {
  std::vector<hsize_t> dims;
  std::vector<double> values;
};

Id open_file(const fs::path& p) {
  return Id(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
}

std::vector<hsize_t> extent(hid_t dataset) {
  Id space(H5Dget_space(dataset), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

Array read_doubles(hid_t file, const std::string& path) {
  Id ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  Array a;
  a.dims = extent(ds);
  std::size_t count = 1;
  for (hsize_t d : a.dims)
    count *= d;
  a.values.resize(count);
  if (count > 0) {
    EXPECT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.values.data()), 0);
  }
  return a;
}

std::vector<std::int8_t> read_int8(hid_t file, const std::string& path) {
  Id ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  const auto dims = extent(ds);
  std::vector<std::int8_t> v(dims.empty() ? 1 : dims[0]);
  if (!v.empty()) {
    EXPECT_GE(H5Dread(ds, H5T_NATIVE_INT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  }
  return v;
}

Id vlen_string_type() {
  Id t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

std::vector<std::string> read_strings(hid_t file, const std::string& path) {
  Id ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  const auto dims = extent(ds);
  std::vector<char*> raw(dims.empty() ? 1 : dims[0], nullptr);
  std::vector<std::string> out;
  if (raw.empty()) return out;
  Id type = vlen_string_type();
  EXPECT_GE(H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()), 0);
  for (char* s : raw) {
    out.emplace_back(s ? s : "");
    H5free_memory(s);
  }
  return out;
}

double attr_double(hid_t file, const std::string& obj, const std::string& name) {
  Id a(H5Aopen_by_name(file, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  double v = 0.0;
  EXPECT_GE(H5Aread(a, H5T_NATIVE_DOUBLE, &v), 0);
  return v;
}

std::int64_t attr_int(hid_t file, const std::string& obj, const std::string& name) {
  Id a(H5Aopen_by_name(file, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  std::int64_t v = 0;
  EXPECT_GE(H5Aread(a, H5T_NATIVE_INT64, &v), 0);
  return v;
}

std::string attr_string(hid_t file, const std::string& obj, const std::string& name) {
  Id a(H5Aopen_by_name(file, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  Id type = vlen_string_type();
  char* s = nullptr;
  EXPECT_GE(H5Aread(a, type, &s), 0);
  std::string out = s ? s : "";
  H5free_memory(s);
  return out;
}

int attr_count(hid_t file, const std::string& obj) {
  H5O_info_t info;
#if H5_VERSION_GE(1, 12, 0)
  H5Oget_info_by_name3(file, obj.c_str(), &info, H5O_INFO_NUM_ATTRS, H5P_DEFAULT);
#else
  H5Oget_info_by_name2(file, obj.c_str(), &info, H5O_INFO_NUM_ATTRS, H5P_DEFAULT);
#endif
  return static_cast<int>(info.num_attrs);
}

bool link_exists(hid_t file, const std::string& path) {
  // H5Lexists needs every intermediate link to exist, so walk the path.
  std::string prefix;
  std::stringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '/')) {
    if (part.empty()) continue;
    prefix += "/" + part;
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---------------------------------------------------------------------------------------------
// Test data

struct Particles {
  int dim = 2;
  std::vector<double> position, velocity, pressure, density;
  std::vector<std::int8_t> type;

  SnapshotView view(int step, double time) const {
    SnapshotView v;
    v.step = step;
    v.time = time;
    v.dim = dim;
    v.position = position;
    v.velocity = velocity;
    v.pressure = pressure;
    v.density = density;
    v.type = type;
    return v;
  }
};

// The sample's formulas (shared with check_run_file.py, which recomputes them): particle i of
// snapshot s has position (0.1 i + s, 0.2 i [, 0.3 i]), velocity (s + 0.01 i, -0.5 i [, 0.25 s]),
// pressure 1000 s + i, density 1000 + i + 0.5 s and type i % 3.
Particles make_particles(int dim, int n, int s) {
  Particles p;
  p.dim = dim;
  for (int i = 0; i < n; ++i) {
    p.position.push_back(0.1 * i + s);
    p.position.push_back(0.2 * i);
    p.velocity.push_back(s + 0.01 * i);
    p.velocity.push_back(-0.5 * i);
    if (dim == 3) {
      p.position.push_back(0.3 * i);
      p.velocity.push_back(0.25 * s);
    }
    p.pressure.push_back(1000.0 * s + i);
    p.density.push_back(1000.0 + i + 0.5 * s);
    p.type.push_back(static_cast<std::int8_t>(i % 3));
  }
  return p;
}

// Probe p at time index k: time 0.1 k, pressure 100 p + k, head 0.5 + p + 0.01 k, velocity
// component d = p + 0.1 k + 0.01 d; names "left"/"right"/"probe<p>", positions (p, 0.5[, 0.25]).
ProbeSeries make_probes(int dim, int np, int nt) {
  ProbeSeries s;
  s.dim = dim;
  for (int k = 0; k < nt; ++k)
    s.times.push_back(0.1 * k);
  for (int p = 0; p < np; ++p) {
    s.names.push_back(p == 0 ? "left" : p == 1 ? "right" : "probe" + std::to_string(p));
    std::vector<double> pos{1.0 * p, 0.5};
    if (dim == 3) pos.push_back(0.25);
    s.positions.push_back(pos);
    std::vector<double> pr, hd, vel;
    for (int k = 0; k < nt; ++k) {
      pr.push_back(100.0 * p + k);
      hd.push_back(0.5 + p + 0.01 * k);
      for (int d = 0; d < dim; ++d)
        vel.push_back(p + 0.1 * k + 0.01 * d);
    }
    s.pressure.push_back(pr);
    s.head.push_back(hd);
    s.velocity.push_back(vel);
  }
  return s;
}

RunMetadata make_metadata(const std::string& message = "") {
  RunMetadata m;
  m.scene_text = "[scene]\nname = \"sample\"\ndim = 2\n";
  m.scene_path = "scenes/sample.toml";
  m.version = "0.1.0-test";
  m.git_commit = "0123456789ab";
  m.status = message.empty() ? "ok" : "failed";
  m.message = message;
  m.steps = 20;
  m.t_end = 0.5;
  m.wall_seconds = 1.25;
  m.timings = {{"neighbors", 0.5}, {"ppe_assembly", 0.125}, {"ppe_solve", 0.25}};
  return m;
}

// A fresh, empty directory per test (a fixture class would have to be named RunFile, which is
// taken by seep::RunFile).
fs::path fresh_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(SEEP_TEST_OUTPUT_DIR) / "run_file" / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void expect_snapshot(hid_t file, const std::string& name, const Particles& p, int step,
                     double time) {
  const std::string base = "/snapshots/" + name;
  const auto n = static_cast<hsize_t>(p.type.size());
  const auto dim = static_cast<hsize_t>(p.dim);
  EXPECT_EQ(attr_int(file, base, "step"), step);
  EXPECT_DOUBLE_EQ(attr_double(file, base, "time"), time);
  const Array pos = read_doubles(file, base + "/position");
  EXPECT_EQ(pos.dims, (std::vector<hsize_t>{n, dim}));
  EXPECT_EQ(pos.values, p.position);
  const Array vel = read_doubles(file, base + "/velocity");
  EXPECT_EQ(vel.dims, (std::vector<hsize_t>{n, dim}));
  EXPECT_EQ(vel.values, p.velocity);
  const Array pr = read_doubles(file, base + "/pressure");
  EXPECT_EQ(pr.dims, (std::vector<hsize_t>{n}));
  EXPECT_EQ(pr.values, p.pressure);
  const Array rho = read_doubles(file, base + "/density");
  EXPECT_EQ(rho.dims, (std::vector<hsize_t>{n}));
  EXPECT_EQ(rho.values, p.density);
  EXPECT_EQ(read_int8(file, base + "/type"), p.type);
}

} // namespace

// ---------------------------------------------------------------------------------------------

TEST(RunFile, RoundTrips2D) {
  const fs::path dir_ = fresh_dir();
  const fs::path path = dir_ / "run.h5";
  const Particles s0 = make_particles(2, 3, 0);
  const Particles s1 = make_particles(2, 3, 1);
  const ProbeSeries probes = make_probes(2, 2, 4);
  {
    RunFile rf(path, 2);
    EXPECT_EQ(rf.path(), path);
    rf.write_snapshot(s0.view(0, 0.0));
    rf.write_snapshot(s1.view(10, 0.25));
    EXPECT_TRUE(fs::exists(dir_ / "run.h5.partial"));
    EXPECT_FALSE(fs::exists(path));
    rf.finish(probes, make_metadata());
  }
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(dir_ / "run.h5.partial"));
  EXPECT_FALSE(fs::exists(dir_ / "run.xdmf.partial"));

  Id f = open_file(path);
  EXPECT_EQ(attr_int(f, "/", "dim"), 2);
  EXPECT_EQ(attr_int(f, "/snapshots", "count"), 2);
  expect_snapshot(f, "000000", s0, 0, 0.0);
  expect_snapshot(f, "000001", s1, 10, 0.25);
  EXPECT_FALSE(link_exists(f, "/snapshots/000002"));

  // 2D velocity is also stored zero-padded to 3 components for ParaView.
  const Array v3 = read_doubles(f, "/snapshots/000001/velocity3");
  EXPECT_EQ(v3.dims, (std::vector<hsize_t>{3, 3}));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(v3.values[3 * i], s1.velocity[2 * i]);
    EXPECT_EQ(v3.values[3 * i + 1], s1.velocity[2 * i + 1]);
    EXPECT_EQ(v3.values[3 * i + 2], 0.0);
  }

  EXPECT_EQ(read_strings(f, "/probes/names"), probes.names);
  const Array ppos = read_doubles(f, "/probes/positions");
  EXPECT_EQ(ppos.dims, (std::vector<hsize_t>{2, 2}));
  EXPECT_EQ(ppos.values, (std::vector<double>{0.0, 0.5, 1.0, 0.5}));
  const Array pt = read_doubles(f, "/probes/time");
  EXPECT_EQ(pt.dims, (std::vector<hsize_t>{4}));
  EXPECT_EQ(pt.values, probes.times);
  const Array pp = read_doubles(f, "/probes/pressure");
  EXPECT_EQ(pp.dims, (std::vector<hsize_t>{2, 4}));
  const Array ph = read_doubles(f, "/probes/head");
  EXPECT_EQ(ph.dims, (std::vector<hsize_t>{2, 4}));
  const Array pv = read_doubles(f, "/probes/velocity");
  EXPECT_EQ(pv.dims, (std::vector<hsize_t>{2, 4, 2}));
  for (std::size_t p = 0; p < 2; ++p) {
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_EQ(pp.values[p * 4 + k], probes.pressure[p][k]);
      EXPECT_EQ(ph.values[p * 4 + k], probes.head[p][k]);
      for (std::size_t d = 0; d < 2; ++d) {
        EXPECT_EQ(pv.values[(p * 4 + k) * 2 + d], probes.velocity[p][k * 2 + d]);
      }
    }
  }

  const RunMetadata m = make_metadata();
  EXPECT_EQ(attr_string(f, "/metadata", "version"), m.version);
  EXPECT_EQ(attr_string(f, "/metadata", "git_commit"), m.git_commit);
  EXPECT_EQ(attr_string(f, "/metadata", "status"), "ok");
  EXPECT_EQ(attr_string(f, "/metadata", "message"), "");
  EXPECT_EQ(attr_string(f, "/metadata", "scene_path"), m.scene_path);
  EXPECT_EQ(attr_int(f, "/metadata", "steps"), 20);
  EXPECT_DOUBLE_EQ(attr_double(f, "/metadata", "t_end"), 0.5);
  EXPECT_DOUBLE_EQ(attr_double(f, "/metadata", "wall_seconds"), 1.25);
  EXPECT_EQ(read_strings(f, "/metadata/scene"), std::vector<std::string>{m.scene_text});
  EXPECT_EQ(attr_count(f, "/metadata/timings"), 3);
  EXPECT_DOUBLE_EQ(attr_double(f, "/metadata/timings", "neighbors"), 0.5);
  EXPECT_DOUBLE_EQ(attr_double(f, "/metadata/timings", "ppe_assembly"), 0.125);
  EXPECT_DOUBLE_EQ(attr_double(f, "/metadata/timings", "ppe_solve"), 0.25);

  // The XDMF names the final file, relatively, and 2D geometry as XY.
  const std::string xdmf = read_text(dir_ / "run.xdmf");
  EXPECT_NE(xdmf.find(">run.h5:/snapshots/000000/position<"), std::string::npos);
  EXPECT_NE(xdmf.find(">run.h5:/snapshots/000001/velocity3<"), std::string::npos);
  EXPECT_NE(xdmf.find("GeometryType=\"XY\""), std::string::npos);
  EXPECT_NE(xdmf.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_EQ(xdmf.find(".partial"), std::string::npos);
  EXPECT_EQ(xdmf.find(dir_.string()), std::string::npos);
}

TEST(RunFile, DestroyedWithoutFinishLeavesNothing) {
  const fs::path dir_ = fresh_dir();
  const fs::path path = dir_ / "crashed.h5";
  {
    RunFile rf(path, 2);
    const Particles p = make_particles(2, 5, 0);
    rf.write_snapshot(p.view(0, 0.0));
    ASSERT_TRUE(fs::exists(dir_ / "crashed.h5.partial"));
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(dir_ / "crashed.h5.partial"));
  EXPECT_FALSE(fs::exists(dir_ / "crashed.xdmf"));
  EXPECT_FALSE(fs::exists(dir_ / "crashed.xdmf.partial"));
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST(RunFile, ExistingFileKeptUntilNewOneFinishes) {
  const fs::path dir_ = fresh_dir();
  const fs::path path = dir_ / "run.h5";
  const Particles p = make_particles(2, 4, 0);
  {
    RunFile first(path, 2);
    first.write_snapshot(p.view(0, 0.0));
    first.finish(make_probes(2, 1, 2), make_metadata("first run"));
  }
  auto expect_first = [&] {
    Id f = open_file(path);
    EXPECT_EQ(attr_string(f, "/metadata", "message"), "first run");
    EXPECT_EQ(attr_int(f, "/snapshots", "count"), 1);
  };

  // An abandoned second run never touches the first run's file.
  {
    RunFile abandoned(path, 2);
    abandoned.write_snapshot(p.view(0, 0.0));
    expect_first();
  }
  expect_first();

  {
    RunFile second(path, 2);
    second.write_snapshot(p.view(0, 0.0));
    second.write_snapshot(p.view(1, 0.1));
    expect_first();
    second.finish(make_probes(2, 1, 2), make_metadata("second run"));
  }
  Id f = open_file(path);
  EXPECT_EQ(attr_string(f, "/metadata", "message"), "second run");
  EXPECT_EQ(attr_int(f, "/snapshots", "count"), 2);
  EXPECT_FALSE(fs::exists(dir_ / "run.h5.partial"));
}

TEST(RunFile, ThreeDimensional) {
  const fs::path dir_ = fresh_dir();
  const fs::path path = dir_ / "cube.h5";
  const Particles p = make_particles(3, 6, 2);
  const ProbeSeries probes = make_probes(3, 3, 2);
  {
    RunFile rf(path, 3);
    rf.write_snapshot(p.view(7, 0.5));
    rf.finish(probes, make_metadata());
  }
  Id f = open_file(path);
  EXPECT_EQ(attr_int(f, "/", "dim"), 3);
  expect_snapshot(f, "000000", p, 7, 0.5);
  EXPECT_FALSE(link_exists(f, "/snapshots/000000/velocity3"));
  EXPECT_EQ(read_doubles(f, "/probes/positions").dims, (std::vector<hsize_t>{3, 3}));
  const Array pv = read_doubles(f, "/probes/velocity");
  EXPECT_EQ(pv.dims, (std::vector<hsize_t>{3, 2, 3}));
  EXPECT_EQ(pv.values[(2 * 2 + 1) * 3 + 2], probes.velocity[2][1 * 3 + 2]);

  const std::string xdmf = read_text(dir_ / "cube.xdmf");
  EXPECT_NE(xdmf.find("GeometryType=\"XYZ\""), std::string::npos);
  EXPECT_NE(xdmf.find("Dimensions=\"6 3\""), std::string::npos);
  EXPECT_NE(xdmf.find(">cube.h5:/snapshots/000000/velocity<"), std::string::npos);
}

TEST(RunFile, ZeroParticlesAndZeroProbes) {
  const fs::path dir_ = fresh_dir();
  const fs::path path = dir_ / "empty.h5";
  {
    RunFile rf(path, 2);
    const Particles none = make_particles(2, 0, 0);
    rf.write_snapshot(none.view(0, 0.0));
    RunMetadata m = make_metadata();
    m.timings.clear();
    m.scene_text.clear();
    rf.finish(ProbeSeries{}, m);
  }
  Id f = open_file(path);
  EXPECT_EQ(attr_int(f, "/snapshots", "count"), 1);
  EXPECT_EQ(read_doubles(f, "/snapshots/000000/position").dims, (std::vector<hsize_t>{0, 2}));
  EXPECT_EQ(read_doubles(f, "/snapshots/000000/pressure").dims, (std::vector<hsize_t>{0}));
  EXPECT_TRUE(read_int8(f, "/snapshots/000000/type").empty());
  EXPECT_TRUE(read_strings(f, "/probes/names").empty());
  EXPECT_EQ(read_doubles(f, "/probes/positions").dims, (std::vector<hsize_t>{0, 2}));
  EXPECT_EQ(read_doubles(f, "/probes/time").dims, (std::vector<hsize_t>{0}));
  EXPECT_EQ(read_doubles(f, "/probes/pressure").dims, (std::vector<hsize_t>{0, 0}));
  EXPECT_EQ(read_doubles(f, "/probes/velocity").dims, (std::vector<hsize_t>{0, 0, 2}));
  EXPECT_EQ(read_strings(f, "/metadata/scene"), std::vector<std::string>{""});
  EXPECT_EQ(attr_count(f, "/metadata/timings"), 0);
  // The empty snapshot keeps its place in the XDMF timeline as an empty grid.
  const std::string xdmf = read_text(dir_ / "empty.xdmf");
  EXPECT_NE(xdmf.find("NumberOfElements=\"0\""), std::string::npos);
  EXPECT_NE(xdmf.find("Dimensions=\"0 2\""), std::string::npos);

  // A run with no snapshots at all is also a valid (if dull) file.
  const fs::path bare = dir_ / "bare.h5";
  {
    RunFile rf(bare, 3);
    rf.finish(ProbeSeries{}, make_metadata());
  }
  Id g = open_file(bare);
  EXPECT_EQ(attr_int(g, "/snapshots", "count"), 0);
  EXPECT_EQ(read_doubles(g, "/probes/positions").dims, (std::vector<hsize_t>{0, 3}));
}

TEST(RunFile, RejectsBadInput) {
  const fs::path dir_ = fresh_dir();
  EXPECT_THROW(RunFile(dir_ / "run.hdf5", 2), std::invalid_argument);
  EXPECT_THROW(RunFile(dir_ / "run.h5", 4), std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(dir_));

  RunFile rf(dir_ / "run.h5", 2);
  Particles p = make_particles(2, 3, 0);
  p.pressure.pop_back();
  EXPECT_THROW(rf.write_snapshot(p.view(0, 0.0)), std::invalid_argument);
  Particles p3 = make_particles(3, 3, 0);
  EXPECT_THROW(rf.write_snapshot(p3.view(0, 0.0)), std::invalid_argument);

  ProbeSeries bad = make_probes(2, 2, 3);
  bad.head[1].pop_back();
  EXPECT_THROW(rf.finish(bad, make_metadata()), std::invalid_argument);
  RunMetadata dup = make_metadata();
  dup.timings.push_back({"neighbors", 1.0});
  EXPECT_THROW(rf.finish(make_probes(2, 2, 3), dup), std::invalid_argument);

  // Bad arguments leave the file usable.
  const Particles good = make_particles(2, 3, 0);
  rf.write_snapshot(good.view(0, 0.0));
  rf.finish(make_probes(2, 2, 3), make_metadata());
  EXPECT_THROW(rf.write_snapshot(good.view(1, 0.1)), std::logic_error);
  EXPECT_THROW(rf.finish(make_probes(2, 2, 3), make_metadata()), std::logic_error);
  Id f = open_file(dir_ / "run.h5");
  EXPECT_EQ(attr_int(f, "/snapshots", "count"), 1);
}

TEST(RunFile, HdfErrorNamesOperationAndPath) {
  const fs::path dir_ = fresh_dir();
  const fs::path path = dir_ / "missing_dir" / "run.h5";
  try {
    RunFile rf(path, 2);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("H5Fcreate"), std::string::npos) << what;
    EXPECT_NE(what.find(path.string() + ".partial"), std::string::npos) << what;
  }
}

// No HDF5 object (file, group, dataset, attribute, datatype) stays open after the writer has
// finished, been destroyed unfinished, or failed to create its file. The asan preset's
// LeakSanitizer cannot see this (ci/lsan-open-mpi.supp suppresses libhdf5's allocations).
TEST(RunFile, LeavesNoHdfObjectOpen) {
  const fs::path dir_ = fresh_dir();
  auto open_objects = [] { return H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL); };
  ASSERT_EQ(open_objects(), 0);
  {
    RunFile rf(dir_ / "done.h5", 2);
    rf.write_snapshot(make_particles(2, 3, 0).view(0, 0.0));
    EXPECT_GT(open_objects(), 0) << "the writer holds its file open while it runs";
    rf.finish(make_probes(2, 2, 4), make_metadata());
  }
  EXPECT_EQ(open_objects(), 0) << "after finish";
  {
    RunFile rf(dir_ / "crashed.h5", 3);
    rf.write_snapshot(make_particles(3, 3, 0).view(0, 0.0));
  }
  EXPECT_EQ(open_objects(), 0) << "after destruction without finish";
  EXPECT_THROW(RunFile(dir_ / "missing_dir" / "run.h5", 2), std::runtime_error);
  EXPECT_EQ(open_objects(), 0) << "after a failed create";
}

// Writes the sample read by check_run_file.py (ctest: unit.run_file_opens_in_h5py). Known values:
//   dim 2; 3 snapshots s = 0, 1, 2 with time 0.25 s, step 10 s, 4 particles each, particle i:
//     position (0.1 i + s, 0.2 i), velocity (s + 0.01 i, -0.5 i), pressure 1000 s + i,
//     density 1000 + i + 0.5 s, type i % 3;
//   probes "left" at (0, 0.5) and "right" at (1, 0.5), 5 times t_k = 0.1 k; probe p at k:
//     pressure 100 p + k, head 0.5 + p + 0.01 k, velocity component d: p + 0.1 k + 0.01 d;
//   metadata: version "0.1.0-test", git_commit "0123456789ab", status "ok", message "",
//     scene_path "scenes/sample.toml", scene "[scene]\nname = \"sample\"\ndim = 2\n",
//     steps 20, t_end 0.5, wall_seconds 1.25,
//     timings neighbors 0.5, ppe_assembly 0.125, ppe_solve 0.25.
TEST(RunFile, WritesSampleForPythonCheck) {
  const fs::path dir = SEEP_TEST_OUTPUT_DIR;
  // ctest may run this test (discovered) and the unit.run_file_sample_writer fixture at the
  // same time, so write in a private directory and move the finished pair into place: each
  // rename is atomic and both writers produce the same content. The names stay the same, so
  // the XDMF's relative reference to run_file_sample.h5 still holds after the move.
  const fs::path stage = dir / "run_file" / ("sample." + std::to_string(::getpid()));
  fs::remove_all(stage);
  fs::create_directories(stage);
  {
    RunFile rf(stage / "run_file_sample.h5", 2);
    for (int s = 0; s < 3; ++s) {
      const Particles p = make_particles(2, 4, s);
      rf.write_snapshot(p.view(10 * s, 0.25 * s));
    }
    rf.finish(make_probes(2, 2, 5), make_metadata());
  }
  fs::rename(stage / "run_file_sample.xdmf", dir / "run_file_sample.xdmf");
  fs::rename(stage / "run_file_sample.h5", dir / "run_file_sample.h5");
  EXPECT_TRUE(fs::is_empty(stage));
  fs::remove_all(stage);
  EXPECT_TRUE(fs::exists(dir / "run_file_sample.h5"));
  EXPECT_TRUE(fs::exists(dir / "run_file_sample.xdmf"));
}
