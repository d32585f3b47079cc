// Checkpoint file: scalars as attributes of the root group, arrays as 1D datasets beside them,
// texts as byte arrays. One field list (visit_fields) drives both writing and reading, so the two
// cannot drift apart.
#include "seep/checkpoint.hpp"

#include "durable_files.hpp"
#include "hdf5_checked.hpp"
#include "seep/scene.hpp"

#include <hdf5.h>

#include <array>
#include <cstring>
#include <system_error>

namespace seep {
namespace {

using hdf5::Checker;
using hdf5::Handle;

constexpr std::int64_t format_version = 5; // 2: the level zones' trims; 3: the PPE's state;
                                           // 4: the markers' exit heads; 5: the AMG levels,
                                           // not the setup's matrix
constexpr const char* version_attribute = "seepsph_checkpoint_version";

// Every field of a checkpoint with its name in the file; C is Checkpoint or const Checkpoint.
template <class C, class Visitor> void visit_fields(C& c, Visitor&& v) {
  v("scene_text", c.scene_text);
  v("scene_path", c.scene_path);
  v("git_commit", c.git_commit);
  v("dim", c.dim);
  v("step", c.step);
  v("time", c.time);
  v("next_probe", c.next_probe);
  v("next_marker", c.next_marker);
  v("next_output", c.next_output);
  v("max_speed", c.max_speed);
  v("dt_min", c.dt_min);
  v("dt_max", c.dt_max);
  v("ppe_residual_max", c.ppe_residual_max);
  v("ppe_iterations", c.ppe_iterations);
  v("particles_added", c.particles_added);
  v("particles_removed", c.particles_removed);
  v("particles_at_start", c.particles_at_start);
  v("fluid_particles_at_start", c.fluid_particles_at_start);
  v("position", c.position);
  v("velocity", c.velocity);
  v("pressure", c.pressure);
  v("density", c.density);
  v("mass", c.mass);
  v("porosity", c.porosity);
  v("type", c.type);
  v("viscous_previous", c.viscous_previous);
  v("dt_previous", c.dt_previous);
  v("stepper_steps", c.stepper_steps);
  v("coefficients", c.coefficients);
  v("ppe_level_shapes", c.ppe_level_shapes);
  v("ppe_level_starts", c.ppe_level_starts);
  v("ppe_level_columns", c.ppe_level_columns);
  v("ppe_level_values", c.ppe_level_values);
  v("ppe_setup_particles", c.ppe_setup_particles);
  v("ppe_setup_same_layout", c.ppe_setup_same_layout);
  v("ppe_fresh_iterations", c.ppe_fresh_iterations);
  v("ppe_excess_iterations", c.ppe_excess_iterations);
  v("zone_start_levels", c.zone_start_levels);
  v("zone_level_offsets", c.zone_level_offsets);
  v("zone_level_trims", c.zone_level_trims);
  v("probe_times", c.probe_times);
  v("probe_pressure", c.probe_pressure);
  v("probe_head", c.probe_head);
  v("probe_velocity", c.probe_velocity);
  v("level", c.level);
  v("level_target", c.level_target);
  v("level_fluid_particles", c.level_fluid_particles);
  v("marker_times", c.marker_times);
  v("marker_averages", c.marker_averages);
  v("marker_averages_formed_at", c.marker_averages_formed_at);
  for (auto [prefix, f] : {std::pair{std::string("markers_eq14_"), &c.markers_eq14},
                           std::pair{std::string("markers_shepard_"), &c.markers_shepard}}) {
    v((prefix + "head").c_str(), f->head);
    v((prefix + "gradient").c_str(), f->gradient);
    v((prefix + "permeability").c_str(), f->permeability);
    v((prefix + "movable").c_str(), f->movable);
    v((prefix + "onset").c_str(), f->onset);
    v((prefix + "exit_head").c_str(), f->exit_head);
  }
}

struct FieldWriter {
  const Checker& c;
  hid_t file;

  void array(const char* name, hid_t file_type, hid_t mem_type, std::size_t n,
             const void* data) const {
    const std::array<hsize_t, 1> dims{static_cast<hsize_t>(n)};
    c.dataset(file, name, std::string("/") + name, file_type, mem_type, dims, data);
  }
  void operator()(const char* name, const std::string& text) const {
    array(name, H5T_STD_U8LE, H5T_NATIVE_UCHAR, text.size(), text.data());
  }
  void operator()(const char* name, std::int64_t value) const {
    c.attr_int(file, name, value, "/");
  }
  void operator()(const char* name, double value) const { c.attr_double(file, name, value, "/"); }
  void operator()(const char* name, const std::vector<double>& v) const {
    array(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.size(), v.data());
  }
  void operator()(const char* name, const std::vector<std::int8_t>& v) const {
    array(name, H5T_STD_I8LE, H5T_NATIVE_INT8, v.size(), v.data());
  }
  void operator()(const char* name, const std::vector<std::int64_t>& v) const {
    array(name, H5T_STD_I64LE, H5T_NATIVE_INT64, v.size(), v.data());
  }
  // Rows of any length: concatenated, with the lengths beside them.
  void operator()(const char* name, const std::vector<std::vector<double>>& rows) const {
    std::vector<double> values;
    std::vector<std::int64_t> lengths;
    for (const auto& row : rows) {
      values.insert(values.end(), row.begin(), row.end());
      lengths.push_back(static_cast<std::int64_t>(row.size()));
    }
    (*this)(name, values);
    const std::string lengths_name = std::string(name) + "_lengths";
    array(lengths_name.c_str(), H5T_STD_I64LE, H5T_NATIVE_INT64, lengths.size(), lengths.data());
  }
};

struct FieldReader {
  const Checker& c;
  hid_t file;

  template <class T> std::vector<T> array(const char* name, hid_t mem_type) const {
    Handle ds = c.make(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose, "H5Dopen2", name);
    Handle space = c.make(H5Dget_space(ds.get()), H5Sclose, "H5Dget_space", name);
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    if (n < 0) c.ok(-1, "H5Sget_simple_extent_npoints", name);
    std::vector<T> out(static_cast<std::size_t>(n));
    if (n > 0)
      c.ok(H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "H5Dread", name);
    return out;
  }
  template <class T> void attribute(const char* name, hid_t mem_type, T& value) const {
    Handle a = c.make(H5Aopen(file, name, H5P_DEFAULT), H5Aclose, "H5Aopen", name);
    c.ok(H5Aread(a.get(), mem_type, &value), "H5Aread", name);
  }
  void operator()(const char* name, std::string& text) const {
    const auto bytes = array<unsigned char>(name, H5T_NATIVE_UCHAR);
    text.assign(bytes.begin(), bytes.end());
  }
  void operator()(const char* name, std::int64_t& value) const {
    attribute(name, H5T_NATIVE_INT64, value);
  }
  void operator()(const char* name, double& value) const {
    attribute(name, H5T_NATIVE_DOUBLE, value);
  }
  void operator()(const char* name, std::vector<double>& v) const {
    v = array<double>(name, H5T_NATIVE_DOUBLE);
  }
  void operator()(const char* name, std::vector<std::int8_t>& v) const {
    v = array<std::int8_t>(name, H5T_NATIVE_INT8);
  }
  void operator()(const char* name, std::vector<std::int64_t>& v) const {
    v = array<std::int64_t>(name, H5T_NATIVE_INT64);
  }
  void operator()(const char* name, std::vector<std::vector<double>>& rows) const {
    const auto values = array<double>(name, H5T_NATIVE_DOUBLE);
    const std::string lengths_name = std::string(name) + "_lengths";
    const auto lengths = array<std::int64_t>(lengths_name.c_str(), H5T_NATIVE_INT64);
    rows.clear();
    std::size_t at = 0;
    for (const std::int64_t length : lengths) {
      if (length < 0 || static_cast<std::size_t>(length) > values.size() - at)
        throw std::runtime_error(std::string("checkpoint: ") + lengths_name +
                                 " exceeds the values of " + name);
      rows.emplace_back(values.begin() + static_cast<std::ptrdiff_t>(at),
                        values.begin() + static_cast<std::ptrdiff_t>(at + length));
      at += static_cast<std::size_t>(length);
    }
  }
};

} // namespace

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors come back as exceptions
  const std::filesystem::path partial = with_suffix(path, ".partial");
  const Checker c{partial};
  try {
    Handle file = c.make(H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                         H5Fclose, "H5Fcreate", "");
    visit_fields(checkpoint, FieldWriter{c, file.get()});
    // Last: a file without the version attribute was never finished.
    c.attr_int(file.get(), version_attribute, format_version, "/");
    c.ok(H5Fclose(file.release()), "H5Fclose", "");
    fsync_path(partial, false);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw;
  }
  std::filesystem::rename(partial, path);
  fsync_path(path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path(), true);
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  const std::string where = path.string() + ": ";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw SceneError(
        where + "cannot read checkpoint (" +
        (std::filesystem::exists(path, ec) ? "not a regular file" : std::strerror(ENOENT)) + ")");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const Checker c{path};
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) {
    H5Eclear2(H5E_DEFAULT);
    throw SceneError(where + "not a checkpoint: cannot be opened as an HDF5 file");
  }
  Handle file(id, H5Fclose);
  if (H5Aexists(file.get(), version_attribute) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw SceneError(where + "not a seepsph checkpoint (no " + version_attribute + " attribute)");
  }
  std::int64_t version = 0;
  FieldReader read{c, file.get()};
  read(version_attribute, version);
  if (version != format_version)
    throw SceneError(where + "checkpoint format version " + std::to_string(version) +
                     ": this seepsph reads version " + std::to_string(format_version));
  Checkpoint checkpoint;
  visit_fields(checkpoint, read);
  return checkpoint;
}

} // namespace seep
