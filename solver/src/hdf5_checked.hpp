// Checked HDF5 calls for the files seepsph writes and reads (run file, checkpoint): RAII handles
// and a Checker through which every call goes, so that a failure throws naming the call, the
// object and the file. Internal to the library.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace seep::hdf5 {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Errors

// The innermost message on HDF5's error stack (the most specific one), then clear the stack.
inline std::string take_hdf5_error() {
  std::string detail;
  auto walker = [](unsigned n, const H5E_error2_t* err, void* data) -> herr_t {
    auto* out = static_cast<std::string*>(data);
    if (n == 0 && err != nullptr) {
      *out = std::string(err->func_name ? err->func_name : "?") + ": " +
             (err->desc ? err->desc : "(no description)");
    }
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, walker, &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail;
}

[[noreturn]] inline void fail(std::string_view operation, std::string_view object,
                              const fs::path& file) {
  std::string message = "HDF5 " + std::string(operation) + " failed";
  if (!object.empty()) message += " for '" + std::string(object) + "'";
  message += " in " + file.string();
  const std::string detail = take_hdf5_error();
  if (!detail.empty()) message += " (" + detail + ")";
  throw std::runtime_error(message);
}

// ---------------------------------------------------------------------------------------------
// RAII for hid_t: one closer per HDF5 object class.

class Handle {
public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(Handle&& other) noexcept
      : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }
  // Destructors cannot report; callers that need the result use release() and close by hand.
  void reset() noexcept {
    if (id_ >= 0 && closer_ != nullptr) closer_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t release() noexcept { return std::exchange(id_, H5I_INVALID_HID); }

private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// Every HDF5 call goes through one of these, so a failure always names the call and the file.
struct Checker {
  const fs::path& file;

  Handle make(hid_t id, Handle::Closer closer, std::string_view op, std::string_view obj) const {
    if (id < 0) fail(op, obj, file);
    return Handle(id, closer);
  }
  void ok(herr_t status, std::string_view op, std::string_view obj) const {
    if (status < 0) fail(op, obj, file);
  }

  Handle group(hid_t loc, const std::string& name, const std::string& full) const {
    return make(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                "H5Gcreate2", full);
  }
  Handle space(std::span<const hsize_t> dims, std::string_view obj) const {
    if (dims.empty()) return make(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate", obj);
    return make(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
                "H5Screate_simple", obj);
  }
  Handle string_type(std::string_view obj) const {
    Handle type = make(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy", obj);
    ok(H5Tset_size(type.get(), H5T_VARIABLE), "H5Tset_size", obj);
    ok(H5Tset_cset(type.get(), H5T_CSET_UTF8), "H5Tset_cset", obj);
    return type;
  }

  // Scalar attributes. Strings are variable-length UTF-8: h5py reads them as str, and an empty
  // string (e.g. message on success) is valid, which a zero-size fixed string type is not.
  void attribute(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type,
                 const void* value, std::string_view where) const {
    const std::string full = std::string(where) + "@" + name;
    Handle sp = make(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate", full);
    Handle attr = make(H5Acreate2(obj, name.c_str(), file_type, sp.get(), H5P_DEFAULT, H5P_DEFAULT),
                       H5Aclose, "H5Acreate2", full);
    ok(H5Awrite(attr.get(), mem_type, value), "H5Awrite", full);
  }
  void attr_double(hid_t obj, const std::string& name, double v, std::string_view where) const {
    attribute(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, where);
  }
  void attr_int(hid_t obj, const std::string& name, std::int64_t v, std::string_view where) const {
    attribute(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v, where);
  }
  void attr_string(hid_t obj, const std::string& name, const std::string& v,
                   std::string_view where) const {
    Handle type = string_type(where);
    const char* p = v.c_str();
    attribute(obj, name, type.get(), type.get(), &p, where);
  }

  // A dataset written in one go. `dcpl` selects chunking/filters; zero-size datasets are
  // created (so readers always find them) but not written, as there is nothing to write.
  void dataset(hid_t loc, const std::string& name, const std::string& full, hid_t file_type,
               hid_t mem_type, std::span<const hsize_t> dims, const void* data,
               hid_t dcpl = H5P_DEFAULT) const {
    Handle sp = space(dims, full);
    Handle ds =
        make(H5Dcreate2(loc, name.c_str(), file_type, sp.get(), H5P_DEFAULT, dcpl, H5P_DEFAULT),
             H5Dclose, "H5Dcreate2", full);
    hsize_t count = 1;
    for (hsize_t d : dims)
      count *= d;
    if (count > 0) {
      ok(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "H5Dwrite", full);
    }
  }
};

} // namespace seep::hdf5
