// RunFile: HDF5 run file (snapshots, probes, metadata) plus an XDMF index for ParaView.
//
// Crash safety: everything goes to `<path>.partial`; finish() writes probes and metadata, closes
// and fsyncs the file, writes `<stem>.xdmf` (via a temporary name), and renames the partial to
// `path` last. So a file named `path` is always complete, and a previous complete `path` stays
// readable until the new one replaces it in one atomic rename.
#include "seep/run_file.hpp"

#include "durable_files.hpp"
#include "hdf5_checked.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace seep {
namespace {

using hdf5::Checker;
using hdf5::Handle;

// ---------------------------------------------------------------------------------------------
// Small helpers

std::string snapshot_name(std::size_t index) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%06zu", index);
  return buf.data();
}

// Shortest text that reads back as the same double, independent of the C locale.
std::string format_double(double v) {
  std::array<char, 64> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), result.ptr);
}

std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    case '\'':
      out += "&apos;";
      break;
    default:
      out += c;
    }
  }
  return out;
}

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("RunFile: " + message);
}

bool gzip_available() {
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0) return false;
  unsigned config = 0;
  if (H5Zget_filter_info(H5Z_FILTER_DEFLATE, &config) < 0) {
    H5Eclear2(H5E_DEFAULT);
    return false;
  }
  return (config & H5Z_FILTER_CONFIG_ENCODE_ENABLED) != 0;
}

struct SnapshotRecord {
  std::string name;
  double time = 0.0;
  int step = 0;
  std::size_t n = 0;
};

} // namespace

// -----------------------------------------------------------------------------------------------

struct RunFile::Impl {
  fs::path partial;      // <path>.partial, the file being written
  fs::path xdmf;         // <stem>.xdmf beside path
  fs::path xdmf_partial; // <stem>.xdmf.partial, renamed to xdmf
  int dim = 2;
  bool compress = false;
  Handle file;
  Handle snapshots; // the /snapshots group, kept open for the count attribute
  std::vector<SnapshotRecord> records;
  bool finished = false;
  // Set while HDF5 work is in progress: an exception there leaves the file in an unknown state,
  // so later calls are refused instead of writing on top of a half-made group.
  bool broken = false;

  Checker check() const { return Checker{partial}; }

  void ensure_usable(std::string_view what) const {
    if (finished) throw std::logic_error("RunFile: " + std::string(what) + " after finish()");
    if (broken || !file) {
      throw std::logic_error("RunFile: " + std::string(what) + " after an earlier failure on " +
                             partial.string());
    }
  }

  // Snapshot dataset creation properties: chunks of about 1 MiB (whole rows), shuffle + light
  // gzip when the library can encode it. Zero-size datasets stay contiguous (chunk dims must be
  // positive).
  Handle snapshot_dcpl(std::span<const hsize_t> dims, std::size_t elem_size,
                       std::string_view obj) const {
    const Checker c = check();
    Handle dcpl = c.make(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "H5Pcreate", obj);
    if (dims.empty() || dims[0] == 0) return dcpl;
    hsize_t row_bytes = elem_size;
    for (std::size_t i = 1; i < dims.size(); ++i)
      row_bytes *= dims[i];
    const hsize_t target_rows = std::max<hsize_t>(1, (hsize_t{1} << 20) / row_bytes);
    std::vector<hsize_t> chunk(dims.begin(), dims.end());
    chunk[0] = std::min(dims[0], target_rows);
    c.ok(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "H5Pset_chunk",
         obj);
    if (compress) {
      c.ok(H5Pset_shuffle(dcpl.get()), "H5Pset_shuffle", obj);
      c.ok(H5Pset_deflate(dcpl.get(), 1), "H5Pset_deflate", obj);
    }
    return dcpl;
  }

  void write_probes(const ProbeSeries& p) const {
    const Checker c = check();
    Handle g = c.group(file.get(), "probes", "/probes");
    const std::size_t np = p.names.size();
    const std::size_t nt = p.times.size();
    const auto unp = static_cast<hsize_t>(np);
    const auto unt = static_cast<hsize_t>(nt);
    const auto ud = static_cast<hsize_t>(dim);

    Handle str = c.string_type("/probes/names");
    std::vector<const char*> names;
    for (const auto& s : p.names)
      names.push_back(s.c_str());
    const std::array<hsize_t, 1> names_dims{unp};
    c.dataset(g.get(), "names", "/probes/names", str.get(), str.get(), names_dims, names.data());

    std::vector<double> positions, pressure, head, velocity;
    for (std::size_t i = 0; i < np; ++i) {
      positions.insert(positions.end(), p.positions[i].begin(), p.positions[i].end());
      pressure.insert(pressure.end(), p.pressure[i].begin(), p.pressure[i].end());
      head.insert(head.end(), p.head[i].begin(), p.head[i].end());
      velocity.insert(velocity.end(), p.velocity[i].begin(), p.velocity[i].end());
    }
    const std::array<hsize_t, 2> pos_dims{unp, ud};
    const std::array<hsize_t, 1> time_dims{unt};
    const std::array<hsize_t, 2> series_dims{unp, unt};
    const std::array<hsize_t, 3> vel_dims{unp, unt, ud};
    const hid_t f64 = H5T_IEEE_F64LE;
    const hid_t mem = H5T_NATIVE_DOUBLE;
    c.dataset(g.get(), "positions", "/probes/positions", f64, mem, pos_dims, positions.data());
    c.dataset(g.get(), "time", "/probes/time", f64, mem, time_dims, p.times.data());
    c.dataset(g.get(), "pressure", "/probes/pressure", f64, mem, series_dims, pressure.data());
    c.dataset(g.get(), "head", "/probes/head", f64, mem, series_dims, head.data());
    c.dataset(g.get(), "velocity", "/probes/velocity", f64, mem, vel_dims, velocity.data());
  }

  void write_levels(const LevelSeries& l, std::size_t nt) const {
    if (l.names.empty()) return;
    const Checker c = check();
    Handle g = c.group(file.get(), "levels", "/levels");
    const auto ng = static_cast<hsize_t>(l.names.size());
    Handle str = c.string_type("/levels/names");
    std::vector<const char*> names;
    for (const auto& s : l.names)
      names.push_back(s.c_str());
    const std::array<hsize_t, 1> n_dims{ng};
    c.dataset(g.get(), "names", "/levels/names", str.get(), str.get(), n_dims, names.data());
    const hid_t f64 = H5T_IEEE_F64LE;
    const hid_t mem = H5T_NATIVE_DOUBLE;
    c.dataset(g.get(), "x", "/levels/x", f64, mem, n_dims, l.x.data());
    c.dataset(g.get(), "width", "/levels/width", f64, mem, n_dims, l.width.data());
    std::vector<double> level, target;
    for (std::size_t k = 0; k < l.names.size(); ++k) {
      level.insert(level.end(), l.level[k].begin(), l.level[k].end());
      target.insert(target.end(), l.target[k].begin(), l.target[k].end());
    }
    const std::array<hsize_t, 2> series_dims{ng, static_cast<hsize_t>(nt)};
    c.dataset(g.get(), "level", "/levels/level", f64, mem, series_dims, level.data());
    c.dataset(g.get(), "target", "/levels/target", f64, mem, series_dims, target.data());
    const std::array<hsize_t, 1> t_dims{static_cast<hsize_t>(nt)};
    c.dataset(g.get(), "fluid_particles", "/levels/fluid_particles", f64, mem, t_dims,
              l.fluid_particles.data());
  }

  // /markers: positions and names once, then per interpolation (eq14, shepard) the fields over
  // time as [time, marker(, dim)] arrays; the XDMF reads one time's row by a hyperslab.
  void write_markers(const MarkerSeries& ms) const {
    if (ms.empty()) return;
    const Checker c = check();
    Handle g = c.group(file.get(), "markers", "/markers");
    const auto m = static_cast<hsize_t>(ms.size());
    const auto nt = static_cast<hsize_t>(ms.times.size());
    const auto ud = static_cast<hsize_t>(dim);
    c.attr_string(g.get(), "interpolation", ms.interpolation, "/markers");
    c.attr_string(g.get(), "gradient", ms.gradient, "/markers");
    c.attr_string(g.get(), "criterion", ms.criterion, "/markers");
    c.attr_double(g.get(), "head_datum", ms.datum, "/markers");
    c.attr_double(g.get(), "averaging_time", ms.averaging_time, "/markers");
    c.attr_double(g.get(), "judged_from", ms.judged_from, "/markers");
    Handle str = c.string_type("/markers/names");
    std::vector<const char*> names;
    for (const auto& s : ms.names)
      names.push_back(s.c_str());
    const std::array<hsize_t, 1> m_dims{m};
    c.dataset(g.get(), "names", "/markers/names", str.get(), str.get(), m_dims, names.data());
    const hid_t f64 = H5T_IEEE_F64LE;
    const hid_t mem = H5T_NATIVE_DOUBLE;
    const std::array<hsize_t, 2> pos_dims{m, ud};
    c.dataset(g.get(), "position", "/markers/position", f64, mem, pos_dims, ms.positions.data());
    c.dataset(g.get(), "is_gauge", "/markers/is_gauge", H5T_STD_I8LE, H5T_NATIVE_INT8, m_dims,
              ms.is_gauge.data());
    c.dataset(g.get(), "critical_gradient", "/markers/critical_gradient", f64, mem, m_dims,
              ms.critical_gradient.data());
    c.dataset(g.get(), "area", "/markers/area", f64, mem, m_dims, ms.area.data());
    if (ms.prism_depth.size() == ms.size())
      c.dataset(g.get(), "prism_depth", "/markers/prism_depth", f64, mem, m_dims,
                ms.prism_depth.data());
    const std::array<hsize_t, 1> t_dims{nt};
    c.dataset(g.get(), "time", "/markers/time", f64, mem, t_dims, ms.times.data());
    std::vector<std::int64_t> ids(ms.size());
    for (std::size_t j = 0; j < ids.size(); ++j)
      ids[j] = static_cast<std::int64_t>(j);
    c.dataset(g.get(), "vertex_ids", "/markers/vertex_ids", H5T_STD_I64LE, H5T_NATIVE_INT64, m_dims,
              ids.data());
    for (const auto& [name, f] : {std::pair<const char*, const MarkerFields*>{"eq14", &ms.eq14},
                                  {"shepard", &ms.shepard}}) {
      const std::string base = std::string("/markers/") + name;
      Handle fg = c.group(g.get(), name, base);
      const std::array<hsize_t, 2> s_dims{nt, m};
      const std::array<hsize_t, 3> v_dims{nt, m, ud};
      c.dataset(fg.get(), "head", base + "/head", f64, mem, s_dims, f->head.data());
      c.dataset(fg.get(), "gradient", base + "/gradient", f64, mem, v_dims, f->gradient.data());
      // |i| as its own array: the quantity the paper's state is judged on, a scalar to colour by.
      std::vector<double> norm(f->head.size());
      for (std::size_t q = 0; q < norm.size(); ++q) {
        double s2 = 0.0;
        for (int d = 0; d < dim; ++d)
          s2 += f->gradient[q * dim + d] * f->gradient[q * dim + d];
        norm[q] = std::sqrt(s2);
      }
      c.dataset(fg.get(), "gradient_norm", base + "/gradient_norm", f64, mem, s_dims, norm.data());
      c.dataset(fg.get(), "permeability", base + "/permeability", f64, mem, s_dims,
                f->permeability.data());
      c.dataset(fg.get(), "movable", base + "/movable", H5T_STD_I8LE, H5T_NATIVE_INT8, s_dims,
                f->movable.data());
      c.dataset(fg.get(), "onset", base + "/onset", f64, mem, m_dims, f->onset.data());
      if (f->exit_head.size() == f->head.size())
        c.dataset(fg.get(), "exit_head", base + "/exit_head", f64, mem, s_dims,
                  f->exit_head.data());
    }
  }

  void write_metadata(const RunMetadata& m) const {
    const Checker c = check();
    Handle g = c.group(file.get(), "metadata", "/metadata");
    const std::string w = "/metadata";
    c.attr_string(g.get(), "version", m.version, w);
    c.attr_string(g.get(), "git_commit", m.git_commit, w);
    c.attr_string(g.get(), "status", m.status, w);
    c.attr_string(g.get(), "message", m.message, w);
    c.attr_string(g.get(), "restarted_from", m.restarted_from, w);
    c.attr_string(g.get(), "scene_path", m.scene_path, w);
    c.attr_int(g.get(), "steps", m.steps, w);
    c.attr_double(g.get(), "t_end", m.t_end, w);
    c.attr_double(g.get(), "wall_seconds", m.wall_seconds, w);

    // The scene text can be long, so it is a dataset rather than an attribute (64 KiB limit).
    Handle str = c.string_type("/metadata/scene");
    const char* text = m.scene_text.c_str();
    c.dataset(g.get(), "scene", "/metadata/scene", str.get(), str.get(), {}, &text);

    Handle t = c.group(g.get(), "timings", "/metadata/timings");
    for (const auto& [name, seconds] : m.timings) {
      c.attr_double(t.get(), name, seconds, "/metadata/timings");
    }
  }

  // ParaView's Xdmf3 reader makes cells only from an explicit connectivity array (the cell count
  // is the array size / nodes per element), so a Polyvertex topology without one loads points
  // but no vertex cells to draw. One 0..n-1 index array per distinct particle count keeps that
  // cheap: usually n is constant and there is a single array.
  void write_vertex_ids() const {
    std::set<std::size_t> counts;
    for (const auto& r : records) {
      if (r.n > 0) counts.insert(r.n);
    }
    if (counts.empty()) return;
    const Checker c = check();
    Handle g = c.group(file.get(), "xdmf", "/xdmf");
    for (std::size_t n : counts) {
      std::vector<std::int64_t> ids(n);
      for (std::size_t i = 0; i < n; ++i)
        ids[i] = static_cast<std::int64_t>(i);
      const std::string name = "vertex_ids_" + std::to_string(n);
      const std::array<hsize_t, 1> dims{static_cast<hsize_t>(n)};
      c.dataset(g.get(), name, "/xdmf/" + name, H5T_STD_I64LE, H5T_NATIVE_INT64, dims, ids.data());
    }
  }

  // The markers as a second temporal grid: fixed points, each time's fields a hyperslab (one
  // row) of the [time, marker] arrays.
  std::string markers_xdmf(const MarkerSeries& ms, const std::string& file_ref) const {
    const std::string m = std::to_string(ms.size());
    const std::string nt = std::to_string(ms.times.size());
    auto heavy = [&](const std::string& dims, std::string_view type, int precision,
                     const std::string& dataset) {
      return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + std::string(type) +
             "\" Precision=\"" + std::to_string(precision) + "\" Format=\"HDF\">" + file_ref +
             dataset + "</DataItem>";
    };
    auto row = [&](std::size_t k, const std::string& dataset, std::string_view type,
                   int precision) {
      return "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" + m +
             "\" Type=\"HyperSlab\">\n            <DataItem Dimensions=\"3 2\" Format=\"XML\">" +
             std::to_string(k) + " 0 1 1 1 " + m + "</DataItem>\n            " +
             heavy(nt + " " + m, type, precision, dataset) + "\n          </DataItem>";
    };
    std::string x;
    x += "    <Grid Name=\"markers\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < ms.times.size(); ++k) {
      x += "      <Grid Name=\"markers_" + std::to_string(k) + "\" GridType=\"Uniform\">\n";
      x += "        <Time Value=\"" + format_double(ms.times[k]) + "\"/>\n";
      x += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + m +
           "\" NodesPerElement=\"1\">\n          " + heavy(m, "Int", 8, "/markers/vertex_ids") +
           "\n        </Topology>\n";
      x += "        <Geometry GeometryType=\"" + std::string(dim == 2 ? "XY" : "XYZ") +
           "\">\n          " +
           heavy(m + " " + std::to_string(dim), "Float", 8, "/markers/position") +
           "\n        </Geometry>\n";
      const std::string pick = "/markers/" + ms.interpolation + "/";
      for (const char* field : {"head", "gradient_norm", "permeability"}) {
        x += "        <Attribute Name=\"" + std::string(field) +
             "\" AttributeType=\"Scalar\" Center=\"Node\">\n          " +
             row(k, pick + field, "Float", 8) + "\n        </Attribute>\n";
      }
      x += "        <Attribute Name=\"movable\" AttributeType=\"Scalar\" Center=\"Node\">\n"
           "          " +
           row(k, pick + "movable", "Int", 4) + "\n        </Attribute>\n";
      x += "      </Grid>\n";
    }
    x += "    </Grid>\n";
    return x;
  }

  void write_xdmf(const std::string& h5_name, const MarkerSeries* markers) const {
    const std::string file_ref = xml_escape(h5_name) + ":";
    auto item = [&](const std::string& dims, std::string_view number_type, int precision,
                    const std::string& dataset) {
      return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + std::string(number_type) +
             "\" Precision=\"" + std::to_string(precision) + "\" Format=\"HDF\">" + file_ref +
             dataset + "</DataItem>";
    };

    std::string x;
    x += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
    x += "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n";
    x += "<Xdmf Version=\"3.0\">\n";
    x += "  <Domain>\n";
    x += "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    const std::string d = std::to_string(dim);
    for (const auto& r : records) {
      const std::string n = std::to_string(r.n);
      const std::string base = "/snapshots/" + r.name + "/";
      x += "      <Grid Name=\"snapshot_" + r.name + "\" GridType=\"Uniform\">\n";
      x += "        <Time Value=\"" + format_double(r.time) + "\"/>\n";
      x += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n +
           "\" NodesPerElement=\"1\"";
      if (r.n == 0) {
        // Empty snapshots keep their place in the timeline as empty grids, which ParaView's
        // readers load as such; leaving them out would not help, because an empty collection
        // (a run whose snapshots are all empty) crashes ParaView 5.11's legacy XDMF reader.
        x += "/>\n";
      } else {
        x += ">\n          " + item(n, "Int", 8, "/xdmf/vertex_ids_" + n) + "\n";
        x += "        </Topology>\n";
      }
      x += "        <Geometry GeometryType=\"" + std::string(dim == 2 ? "XY" : "XYZ") + "\">\n";
      x += "          " + item(n + " " + d, "Float", 8, base + "position") + "\n";
      x += "        </Geometry>\n";
      // 2D velocity points at the zero-padded velocity3 dataset: ParaView's legacy reader pads
      // vectors to 3 components itself but the Xdmf3 reader keeps n x 2, and Glyph orientation,
      // Stream Tracer etc. want 3-component vectors. Two scalar attributes would lose the
      // vector. Checked with ParaView 5.11 (Xdmf3ReaderS/T and XDMFReader).
      x += "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n";
      x += "          " + item(n + " 3", "Float", 8, base + (dim == 2 ? "velocity3" : "velocity")) +
           "\n";
      x += "        </Attribute>\n";
      for (const char* scalar : {"pressure", "density"}) {
        x += "        <Attribute Name=\"" + std::string(scalar) +
             "\" AttributeType=\"Scalar\" Center=\"Node\">\n";
        x += "          " + item(n, "Float", 8, base + scalar) + "\n";
        x += "        </Attribute>\n";
      }
      x += "        <Attribute Name=\"type\" AttributeType=\"Scalar\" Center=\"Node\">\n";
      // Declared Int32 although stored as int8: the readers let HDF5 widen it on read, and
      // ParaView then gets a plain integer array instead of a vtkCharArray, which its
      // spreadsheet shows as characters.
      x += "          " + item(n, "Int", 4, base + "type") + "\n";
      x += "        </Attribute>\n";
      x += "      </Grid>\n";
    }
    x += "    </Grid>\n";
    if (markers && !markers->empty()) x += markers_xdmf(*markers, file_ref);
    x += "  </Domain>\n";
    x += "</Xdmf>\n";

    {
      std::ofstream out(xdmf_partial, std::ios::binary | std::ios::trunc);
      if (!out) throw std::runtime_error("RunFile: cannot create " + xdmf_partial.string());
      out << x;
      out.close();
      if (!out) throw std::runtime_error("RunFile: cannot write " + xdmf_partial.string());
    }
    fsync_path(xdmf_partial, false);
  }

  void discard() noexcept {
    snapshots.reset();
    file.reset();
    std::error_code ec;
    fs::remove(partial, ec);
    fs::remove(xdmf_partial, ec);
  }
};

// -----------------------------------------------------------------------------------------------

RunFile::RunFile(std::filesystem::path path, int dim)
    : path_(std::move(path)), impl_(std::make_unique<Impl>()) {
  require(path_.extension() == ".h5", "path must end in .h5: " + path_.string());
  require(dim == 2 || dim == 3, "dim must be 2 or 3, got " + std::to_string(dim));
  // XDMF names heavy data as "file:/dataset" and splits at the first colon.
  require(path_.filename().string().find(':') == std::string::npos,
          "file name must not contain ':' (XDMF cannot reference it): " + path_.string());

  // Errors are reported by exceptions carrying the HDF5 message; the automatic printing to
  // stderr would duplicate them (this is process-wide, which suits a program with one HDF5 user).
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);

  Impl& m = *impl_;
  m.dim = dim;
  m.partial = with_suffix(path_, ".partial");
  fs::path stem = path_;
  stem.replace_extension(".xdmf");
  m.xdmf = stem;
  m.xdmf_partial = with_suffix(stem, ".partial");
  m.compress = gzip_available();

  const Checker c = m.check();
  // STRONG close: H5Fclose really closes the file even if some object were left open, so the
  // rename in finish() never races a still-open handle.
  Handle fapl = c.make(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "H5Pcreate", "");
  c.ok(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "H5Pset_fclose_degree", "");
  // TRUNC: a stale .partial from a crashed run is simply overwritten; `path` is untouched.
  m.file = c.make(H5Fcreate(m.partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose,
                  "H5Fcreate", "");
  try {
    c.attr_int(m.file.get(), "dim", dim, "/");
    m.snapshots = c.group(m.file.get(), "snapshots", "/snapshots");
    c.attr_int(m.snapshots.get(), "count", 0, "/snapshots");
  } catch (...) {
    m.discard(); // the destructor does not run when a constructor throws
    throw;
  }
}

RunFile::~RunFile() {
  if (impl_ && !impl_->finished) impl_->discard();
}

void RunFile::write_snapshot(const SnapshotView& s) {
  Impl& m = *impl_;
  m.ensure_usable("write_snapshot()");
  const std::size_t n = s.type.size();
  const auto nd = static_cast<std::size_t>(m.dim);
  require(s.dim == m.dim, "snapshot dim " + std::to_string(s.dim) + " differs from file dim " +
                              std::to_string(m.dim));
  require(s.position.size() == n * nd, "position has " + std::to_string(s.position.size()) +
                                           " values, expected n*dim = " + std::to_string(n * nd));
  require(s.velocity.size() == n * nd, "velocity has " + std::to_string(s.velocity.size()) +
                                           " values, expected n*dim = " + std::to_string(n * nd));
  require(s.pressure.size() == n, "pressure has " + std::to_string(s.pressure.size()) +
                                      " values, expected n = " + std::to_string(n));
  require(s.density.size() == n, "density has " + std::to_string(s.density.size()) +
                                     " values, expected n = " + std::to_string(n));

  m.broken = true;
  const Checker c = m.check();
  const std::string name = snapshot_name(m.records.size());
  const std::string base = "/snapshots/" + name;
  Handle g = c.group(m.snapshots.get(), name, base);
  c.attr_double(g.get(), "time", s.time, base);
  c.attr_int(g.get(), "step", s.step, base);

  const auto un = static_cast<hsize_t>(n);
  const auto ud = static_cast<hsize_t>(m.dim);
  auto write = [&](const char* ds, hid_t file_type, hid_t mem_type, std::size_t elem_size,
                   std::span<const hsize_t> dims, const void* data) {
    const std::string full = base + "/" + ds;
    Handle dcpl = m.snapshot_dcpl(dims, elem_size, full);
    c.dataset(g.get(), ds, full, file_type, mem_type, dims, data, dcpl.get());
  };
  const std::array<hsize_t, 2> vec_dims{un, ud};
  const std::array<hsize_t, 1> scalar_dims{un};
  const hid_t f64 = H5T_IEEE_F64LE;
  const hid_t mem = H5T_NATIVE_DOUBLE;
  write("position", f64, mem, 8, vec_dims, s.position.data());
  write("velocity", f64, mem, 8, vec_dims, s.velocity.data());
  write("pressure", f64, mem, 8, scalar_dims, s.pressure.data());
  write("density", f64, mem, 8, scalar_dims, s.density.data());
  write("type", H5T_STD_I8LE, H5T_NATIVE_INT8, 1, scalar_dims, s.type.data());
  if (m.dim == 2) {
    // Zero-padded copy for the XDMF Vector attribute (see write_xdmf).
    std::vector<double> v3(n * 3, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      v3[3 * i] = s.velocity[2 * i];
      v3[3 * i + 1] = s.velocity[2 * i + 1];
    }
    const std::array<hsize_t, 2> v3_dims{un, 3};
    write("velocity3", f64, mem, 8, v3_dims, v3.data());
  }
  g.reset();

  // Keep the count current so a partial file left by a hard crash is still self-describing.
  const auto count = static_cast<std::int64_t>(m.records.size() + 1);
  Handle attr = c.make(H5Aopen(m.snapshots.get(), "count", H5P_DEFAULT), H5Aclose, "H5Aopen",
                       "/snapshots@count");
  c.ok(H5Awrite(attr.get(), H5T_NATIVE_INT64, &count), "H5Awrite", "/snapshots@count");
  attr.reset();
  c.ok(H5Fflush(m.file.get(), H5F_SCOPE_LOCAL), "H5Fflush", "");

  m.records.push_back({name, s.time, s.step, n});
  m.broken = false;
}

void RunFile::finish(const ProbeSeries& probes, const RunMetadata& metadata,
                     const LevelSeries& levels, const MarkerSeries& markers) {
  Impl& m = *impl_;
  m.ensure_usable("finish()");

  // Validate everything before touching the file, so a bad argument leaves the RunFile usable.
  const std::size_t np = probes.names.size();
  const std::size_t nt = probes.times.size();
  const auto nd = static_cast<std::size_t>(m.dim);
  // An empty ProbeSeries keeps its default dim; only a non-empty one must match the file.
  require(np == 0 || probes.dim == m.dim, "probe dim " + std::to_string(probes.dim) +
                                              " differs from file dim " + std::to_string(m.dim));
  require(probes.positions.size() == np && probes.pressure.size() == np &&
              probes.head.size() == np && probes.velocity.size() == np,
          "probe positions/pressure/head/velocity must have one entry per name (" +
              std::to_string(np) + ")");
  for (std::size_t i = 0; i < np; ++i) {
    const std::string who = "probe '" + probes.names[i] + "': ";
    require(probes.positions[i].size() == nd, who + "position needs dim values");
    require(probes.pressure[i].size() == nt, who + "pressure needs one value per time");
    require(probes.head[i].size() == nt, who + "head needs one value per time");
    require(probes.velocity[i].size() == nt * nd, who + "velocity needs times*dim values");
  }
  require(levels.level.size() == levels.names.size() &&
              levels.target.size() == levels.names.size() &&
              levels.x.size() == levels.names.size() && levels.width.size() == levels.names.size(),
          "level series need one entry per name");
  for (std::size_t k = 0; k < levels.names.size(); ++k)
    require(levels.level[k].size() == nt && levels.target[k].size() == nt,
            "level '" + levels.names[k] + "' needs one value per probe time");
  require(levels.names.empty() || levels.fluid_particles.size() == nt,
          "level series need the particle count at every probe time");
  const std::size_t nm = markers.size(), mt = markers.times.size();
  require(markers.positions.size() == nm * nd && markers.critical_gradient.size() == nm &&
              markers.is_gauge.size() == nm && markers.area.size() == nm,
          "marker positions, critical gradients, gauge flags and areas need one entry per marker");
  for (const MarkerFields* f : {&markers.eq14, &markers.shepard})
    require(nm == 0 ||
                (f->head.size() == nm * mt && f->gradient.size() == nm * mt * nd &&
                 f->permeability.size() == nm * mt && f->movable.size() == nm * mt &&
                 f->onset.size() == nm && (f->exit_head.empty() || f->exit_head.size() == nm * mt)),
            "marker fields need one value per marker and time");
  require(markers.prism_depth.empty() || markers.prism_depth.size() == nm,
          "marker prism depths need one entry per marker");
  std::set<std::string> timing_names;
  for (const auto& [name, seconds] : metadata.timings) {
    require(!name.empty(), "timing names must be non-empty");
    require(timing_names.insert(name).second, "duplicate timing name '" + name + "'");
  }

  m.broken = true;
  const Checker c = m.check();
  m.write_probes(probes);
  m.write_levels(levels, nt);
  m.write_markers(markers);
  m.write_metadata(metadata);
  m.write_vertex_ids();
  m.snapshots.reset();
  c.ok(H5Fclose(m.file.release()), "H5Fclose", "");
  fsync_path(m.partial, false);

  m.write_xdmf(path_.filename().string(), &markers);
  // XDMF first, then the .h5: the complete .h5 appearing is the last step of a finished run.
  fs::rename(m.xdmf_partial, m.xdmf);
  fs::rename(m.partial, path_);
  m.finished = true; // the file is in place; nothing for the destructor to clean up
  m.broken = false;
  // Makes the renames themselves durable.
  fsync_path(path_.parent_path().empty() ? fs::path(".") : path_.parent_path(), true);
}

} // namespace seep
