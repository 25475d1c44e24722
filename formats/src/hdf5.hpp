#pragma once
// A small RAII layer over the HDF5 C API, private to formats/. Every identifier is owned by a
// move-only Handle; every call that can fail is checked and throws FormatError with the file and
// object it was about. HDF5's own error printing is switched off: granfd reports in one line.
#include <hdf5.h>

#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace granfd::hdf5 {

class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : m_id(id) {}
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : m_id(std::exchange(o.m_id, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      m_id = std::exchange(o.m_id, H5I_INVALID_HID);
    }
    return *this;
  }
  [[nodiscard]] hid_t id() const { return m_id; }
  [[nodiscard]] bool valid() const { return m_id >= 0; }
  void reset() noexcept;
  /// Forgets the identifier without closing it (a file abandoned after a failed write: closing
  /// would flush metadata that points at data the disk refused).
  void release() noexcept { m_id = H5I_INVALID_HID; }

 private:
  hid_t m_id = H5I_INVALID_HID;
};

/// Switches off HDF5's automatic error stack printing (idempotent).
void silence_library_errors();

/// Throws FormatError("<where>: <what>") when id < 0, else returns the owning handle.
Handle checked(hid_t id, const std::string& where, const std::string& what);
void checked(herr_t status, const std::string& where, const std::string& what);
[[noreturn]] void throw_write_error(int error, const std::string& where, const std::string& what);
/// For calls that write to the disk: `call` run with errno cleared; a failure is a WriteError
/// (exit 4) with the system's reason, e.g. "run.h5: cannot write rows: No space left on device".
template <class Call>
void written(Call call, const std::string& where, const std::string& what) {
  errno = 0;
  const herr_t status = call();
  if (status < 0) throw_write_error(errno, where, what);
}

[[nodiscard]] bool is_hdf5(const std::filesystem::path& path);
Handle open_file(const std::filesystem::path& path);  ///< read-only
[[nodiscard]] Handle create_file(const std::filesystem::path& path, H5F_libver_t oldest_format = H5F_LIBVER_V18);

/// True when every component of the relative or absolute `path` below `loc` exists. A file is read
/// as itself: a component that is an external (or user-defined) link is a FormatError naming the
/// file, the link and its target, before anything follows it (a link to a FIFO would block).
[[nodiscard]] bool exists(hid_t loc, const std::string& path);
[[nodiscard]] bool is_group(hid_t loc, const std::string& path);
[[nodiscard]] bool is_dataset(hid_t loc, const std::string& path);
Handle open_group(hid_t loc, const std::string& path, const std::string& where);
Handle open_dataset(hid_t loc, const std::string& path, const std::string& where);
Handle create_group(hid_t loc, const std::string& path, const std::string& where);
/// Names of the direct members of a group.
[[nodiscard]] std::vector<std::string> members(hid_t group);
/// Full path of an object, as HDF5 names it.
[[nodiscard]] std::string object_name(hid_t obj);

[[nodiscard]] bool has_attribute(hid_t loc, const std::string& name);
/// A scalar or one-element string attribute, fixed- or variable-length, with or without NUL.
[[nodiscard]] std::string read_string_attribute(hid_t loc, const std::string& name, const std::string& where);
[[nodiscard]] std::vector<std::string> read_strings_attribute(hid_t loc, const std::string& name,
                                                              const std::string& where);
[[nodiscard]] std::vector<std::int64_t> read_int_attribute(hid_t loc, const std::string& name,
                                                           const std::string& where);
[[nodiscard]] std::vector<double> read_double_attribute(hid_t loc, const std::string& name, const std::string& where);
void write_string_attribute(hid_t loc, const std::string& name, const std::string& value, const std::string& where);
void write_strings_attribute(hid_t loc, const std::string& name, const std::vector<std::string>& values,
                             const std::string& where);
void write_int_attribute(hid_t loc, const std::string& name, const std::vector<std::int32_t>& values, bool scalar,
                         const std::string& where);
/// A scalar float64 attribute.
void write_double_attribute(hid_t loc, const std::string& name, double value, const std::string& where);

/// Dimensions of a dataset; {} for a scalar.
[[nodiscard]] std::vector<hsize_t> shape(hid_t dataset);
[[nodiscard]] H5T_class_t type_class(hid_t dataset);
/// Refuses a dataset whose filters libhdf5 cannot decode (lzf, blosc, …), naming the filter.
void require_available_filters(hid_t dataset, const std::string& where);

/// Reads a hyperslab [start, start+count) of a dataset into `buffer`, converted to `mem_type`.
void read_slab(hid_t dataset, const std::vector<hsize_t>& start, const std::vector<hsize_t>& count, hid_t mem_type,
               void* buffer, const std::string& where);
/// FormatError when a dataset claims far more data than the file stores (over 64 MiB claimed and
/// under a quarter of it stored without compression, or nothing stored at all): memory follows
/// what is read, never what a header claims. Also refuses a dataset whose data live elsewhere — a
/// virtual dataset (its sources may be missing: read as fill values) or external raw storage
/// (bytes of any other file) — naming its layout.
void require_stored(hid_t dataset, const std::string& where);
/// Reads a whole dataset converted to T (double, int64, int32 or int8).
template <class T>
[[nodiscard]] std::vector<T> read_all(hid_t dataset, const std::string& where);

/// A whole dataset `name` under `loc` converted to T, the one way to read one: errors name it as
/// `where` + "/" + name for a name relative to the group `where` names, `where` + ": " + name for
/// an absolute path (`where` then names the file).
template <class T>
[[nodiscard]] std::vector<T> read_dataset(hid_t loc, const std::string& name, const std::string& where) {
  const Handle dataset = open_dataset(loc, name, where);
  return read_all<T>(dataset.id(), name.starts_with('/') ? where + ": " + name : where + "/" + name);
}

template <class T>
[[nodiscard]] hid_t native_type();

/// Creates an extensible chunked dataset of `type` with shape [0][inner…], chunk [chunk_rows][inner…];
/// `deflate` > 0: lossless compression, byte shuffle then deflate at that level (1–9).
Handle create_extensible(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& inner,
                         hsize_t chunk_rows, const std::string& where, int deflate = 0);
/// Writes the H5MD `unit` attribute (a fixed-length ASCII string) of a dataset.
void write_unit(hid_t dataset, const char* unit, const std::string& where);
/// Creates a fixed dataset with the given shape and writes `data`.
Handle write_fixed(hid_t loc, const std::string& name, hid_t mem_type, hid_t file_type,
                   const std::vector<hsize_t>& dims, const void* data, const std::string& where);
/// Appends `rows` rows of `mem_type` to an extensible dataset of row shape `inner`.
void append_rows(hid_t dataset, hsize_t rows, const std::vector<hsize_t>& inner, hid_t mem_type, const void* data,
                 const std::string& where);

}  // namespace granfd::hdf5
