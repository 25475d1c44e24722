#include "hdf5.hpp"

#include <poll.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "granfd/core/error.hpp"
#include "granfd/core/memory_budget.hpp"

namespace granfd::hdf5 {

void Handle::reset() noexcept {
  if (m_id < 0) return;
  switch (H5Iget_type(m_id)) {
    case H5I_FILE:
      H5Fclose(m_id);
      break;
    case H5I_GROUP:
      H5Gclose(m_id);
      break;
    case H5I_DATASET:
      H5Dclose(m_id);
      break;
    case H5I_ATTR:
      H5Aclose(m_id);
      break;
    case H5I_DATASPACE:
      H5Sclose(m_id);
      break;
    case H5I_DATATYPE:
      H5Tclose(m_id);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(m_id);
      break;
    default:
      H5Idec_ref(m_id);
      break;
  }
  m_id = H5I_INVALID_HID;
}

namespace {
// No library clean-up at exit: HDF5's would close (and so flush) a file the writer abandoned after
// a failed write, overwriting the last good metadata. Every file granfd opens is closed by its
// Handle; this runs before main, before any other HDF5 call.
const bool no_cleanup_at_exit = [] {
  H5dont_atexit();
  return true;
}();
}  // namespace

void silence_library_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle checked(hid_t id, const std::string& where, const std::string& what) {
  if (id < 0) throw FormatError(where + ": " + what);
  return Handle(id);
}

void checked(herr_t status, const std::string& where, const std::string& what) {
  if (status < 0) throw FormatError(where + ": " + what);
}

void throw_write_error(int error, const std::string& where, const std::string& what) {
  throw WriteError(where + ": " + what + ": " +
                   (error != 0 ? std::strerror(error) : "the HDF5 library gives no reason"));
}

bool is_hdf5(const std::filesystem::path& path) {
  silence_library_errors();
  return H5Fis_hdf5(path.c_str()) > 0;
}

Handle open_file(const std::filesystem::path& path) {
  silence_library_errors();
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw FormatError(path.string() + ": cannot open for reading");
  // One attempt at each metadata read: a corrupt checksum is then an error at once, where the
  // SWMR-read default retries (with sleeps) for minutes.
  Handle fapl = checked(H5Pcreate(H5P_FILE_ACCESS), path.string(), "cannot create file access list");
  H5Pset_metadata_read_attempts(fapl.id(), 1);
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.id());
  // A granfd run that was killed leaves its single-writer flag set in the superblock; such a file
  // opens in single-writer/multiple-reader read mode (or after `h5clear -s`).
  if (id < 0) id = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl.id());
  return checked(id, path.string(), "not a readable HDF5 file (truncated or corrupt)");
}

Handle create_file(const std::filesystem::path& path, H5F_libver_t oldest_format) {
  silence_library_errors();
  Handle fapl = checked(H5Pcreate(H5P_FILE_ACCESS), path.string(), "cannot create file access list");
  // File format of HDF5 1.8 or later by default (compact groups, readable by every current tool).
  checked(H5Pset_libver_bounds(fapl.id(), oldest_format, H5F_LIBVER_LATEST), path.string(),
          "cannot set the file format version");
  // The root group without modification times, as every object granfd creates (create_group).
  Handle fcpl = checked(H5Pcreate(H5P_FILE_CREATE), path.string(), "cannot create file creation list");
  checked(H5Pset_obj_track_times(fcpl.id(), 0), path.string(), "cannot switch off object times");
  errno = 0;
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id(), fapl.id());
  // HDF5's own message does not say why; the system's reason of its open(2) does.
  const int why = errno;
  return checked(id, path.string(), std::string("cannot create the file") + (why != 0 ? std::string(": ") + std::strerror(why) : ""));
}

namespace {

std::string file_name_of(hid_t loc) {
  const ssize_t size = H5Fget_name(loc, nullptr, 0);
  if (size <= 0) return "HDF5 file";
  std::string name(static_cast<std::size_t>(size), '\0');
  H5Fget_name(loc, name.data(), name.size() + 1);
  return name;
}

// A link that leaves the file (external) or whose meaning a plug-in defines (user-defined):
// refused before H5Lexists' successor calls follow it.
void refuse_foreign_link(hid_t loc, const std::string& path) {
  H5L_info_t info{};
  if (H5Lget_info(loc, path.c_str(), &info, H5P_DEFAULT) < 0 || info.type == H5L_TYPE_HARD ||
      info.type == H5L_TYPE_SOFT)
    return;
  std::string target;
  if (info.type == H5L_TYPE_EXTERNAL && info.u.val_size > 0 && info.u.val_size < 65536) {
    std::vector<char> value(info.u.val_size);
    const char* file = nullptr;
    const char* object = nullptr;
    if (H5Lget_val(loc, path.c_str(), value.data(), value.size(), H5P_DEFAULT) >= 0 &&
        H5Lunpack_elink_val(value.data(), value.size(), nullptr, &file, &object) >= 0 && file && object)
      target = std::string(" to ") + file + ":" + object;
  }
  throw FormatError(file_name_of(loc) + ": " + path +
                    (info.type == H5L_TYPE_EXTERNAL ? " is an external link" + target
                                                    : " is a user-defined link (type " + std::to_string(info.type) + ")") +
                    ": refused, a file is read as itself");
}

}  // namespace

bool exists(hid_t loc, const std::string& path) {
  std::string prefix = path.starts_with('/') ? "/" : "";
  std::size_t begin = prefix.size();
  while (begin <= path.size()) {
    std::size_t end = path.find('/', begin);
    if (end == std::string::npos) end = path.size();
    if (end > begin) {
      prefix += path.substr(begin, end - begin);
      if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      refuse_foreign_link(loc, prefix);
      if (H5Oexists_by_name(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      prefix += '/';
    }
    begin = end + 1;
  }
  return true;
}

static H5O_type_t object_type(hid_t loc, const std::string& path) {
  if (!exists(loc, path)) return H5O_TYPE_UNKNOWN;
  H5O_info_t info;
  if (H5Oget_info_by_name(loc, path.c_str(), &info, H5P_DEFAULT) < 0) return H5O_TYPE_UNKNOWN;
  return info.type;
}

bool is_group(hid_t loc, const std::string& path) { return object_type(loc, path) == H5O_TYPE_GROUP; }
bool is_dataset(hid_t loc, const std::string& path) { return object_type(loc, path) == H5O_TYPE_DATASET; }

Handle open_group(hid_t loc, const std::string& path, const std::string& where) {
  if (!is_group(loc, path)) throw FormatError(where + ": group " + path + " is missing");
  return checked(H5Gopen2(loc, path.c_str(), H5P_DEFAULT), where, "cannot open group " + path);
}

Handle open_dataset(hid_t loc, const std::string& path, const std::string& where) {
  if (!is_dataset(loc, path)) throw FormatError(where + ": dataset " + path + " is missing");
  return checked(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), where, "cannot open dataset " + path);
}

namespace {

// Object creation without modification times, so that the same scene and seed give the same
// bytes whenever they run.
Handle untimed(hid_t property_class, const std::string& where) {
  Handle p = checked(H5Pcreate(property_class), where, "cannot create a property list");
  checked(H5Pset_obj_track_times(p.id(), 0), where, "cannot switch off object times");
  return p;
}

// The missing groups on the way to `path` ("/a/b/c" → /a, /a/b), each untimed: HDF5's own
// intermediate groups would carry times.
void create_parents(hid_t loc, const std::string& path, const std::string& where) {
  for (std::size_t slash = path.find('/', 1); slash != std::string::npos; slash = path.find('/', slash + 1)) {
    const std::string parent = path.substr(0, slash);
    if (parent.empty() || H5Lexists(loc, parent.c_str(), H5P_DEFAULT) > 0) continue;
    Handle gcpl = untimed(H5P_GROUP_CREATE, where);
    checked(H5Gcreate2(loc, parent.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT), where,
            "cannot create group " + parent);
  }
}

}  // namespace

Handle create_group(hid_t loc, const std::string& path, const std::string& where) {
  create_parents(loc, path, where);
  Handle gcpl = untimed(H5P_GROUP_CREATE, where);
  return checked(H5Gcreate2(loc, path.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT), where,
                 "cannot create group " + path);
}

std::vector<std::string> members(hid_t group) {
  H5G_info_t info;
  std::vector<std::string> names;
  if (H5Gget_info(group, &info) < 0) return names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t size = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (size < 0) continue;
    std::string name(static_cast<std::size_t>(size), '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

std::string object_name(hid_t obj) {
  const ssize_t size = H5Iget_name(obj, nullptr, 0);
  if (size <= 0) return {};
  std::string name(static_cast<std::size_t>(size), '\0');
  H5Iget_name(obj, name.data(), name.size() + 1);
  return name;
}

bool has_attribute(hid_t loc, const std::string& name) { return H5Aexists(loc, name.c_str()) > 0; }

static Handle open_attribute(hid_t loc, const std::string& name, const std::string& where) {
  if (!has_attribute(loc, name)) throw FormatError(where + ": attribute " + name + " is missing");
  return checked(H5Aopen(loc, name.c_str(), H5P_DEFAULT), where, "cannot open attribute " + name);
}

static std::size_t element_count(hid_t space) {
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  return n < 0 ? 0 : static_cast<std::size_t>(n);
}

namespace {

// HDF5 follows a variable-length string into the file's global heap without checking it: a
// corrupt heap address crashes the library (in H5HG_read) instead of failing. The strings are
// therefore read in a child process, which may die, and handed back through a pipe; the parent
// sees a crash as a corrupt attribute.
std::vector<std::string> read_variable_strings(hid_t attr, hid_t mem, std::size_t n, const std::string& name,
                                               const std::string& where) {
  int fds[2];
  if (::pipe(fds) != 0) throw StateError(where + ": cannot read attribute " + name + ": " + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw StateError(where + ": cannot read attribute " + name + ": " + std::strerror(errno));
  if (pid == 0) {
    ::close(fds[0]);
    std::vector<char*> raw(n, nullptr);
    if (H5Aread(attr, mem, raw.data()) < 0) ::_exit(3);
    std::string packed;
    for (char* str : raw) {
      const std::uint64_t length = str ? std::strlen(str) : 0;
      packed.append(reinterpret_cast<const char*>(&length), sizeof length);
      if (str) packed.append(str, length);
    }
    for (std::size_t done = 0; done < packed.size();) {
      const auto k = ::write(fds[1], packed.data() + done, packed.size() - done);
      if (k <= 0) ::_exit(4);
      done += static_cast<std::size_t>(k);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  // A corrupt heap can also make HDF5 loop forever: the child gets 5 s.
  std::string packed;
  char buffer[4096];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  bool hung = false;
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      hung = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      hung = ready == 0;
      break;
    }
    const ssize_t k = ::read(fds[0], buffer, sizeof buffer);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) break;
    packed.append(buffer, static_cast<std::size_t>(k));
  }
  ::close(fds[0]);
  if (hung) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (hung) throw FormatError(where + ": attribute " + name + " is corrupt (reading it hangs the HDF5 library)");
  if (WIFSIGNALED(status))
    throw FormatError(where + ": attribute " + name + " is corrupt (reading it crashes the HDF5 library, signal " +
                      std::to_string(WTERMSIG(status)) + ")");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw FormatError(where + ": cannot read attribute " + name + " (file truncated or corrupt?)");
  std::vector<std::string> out;
  for (std::size_t at = 0; at < packed.size() && out.size() < n;) {
    std::uint64_t length = 0;
    if (packed.size() - at < sizeof length) break;
    std::memcpy(&length, packed.data() + at, sizeof length);
    at += sizeof length;
    if (packed.size() - at < length) break;
    out.emplace_back(packed.data() + at, length);
    at += length;
  }
  if (out.size() != n) throw FormatError(where + ": cannot read attribute " + name + " (file truncated or corrupt?)");
  return out;
}

}  // namespace

std::vector<std::string> read_strings_attribute(hid_t loc, const std::string& name, const std::string& where) {
  Handle attr = open_attribute(loc, name, where);
  Handle type = checked(H5Aget_type(attr.id()), where, "cannot read the type of attribute " + name);
  if (H5Tget_class(type.id()) != H5T_STRING) throw FormatError(where + ": attribute " + name + " is not a string");
  Handle space = checked(H5Aget_space(attr.id()), where, "cannot read attribute " + name);
  const std::size_t n = element_count(space.id());
  std::vector<std::string> out;
  if (H5Tis_variable_str(type.id()) > 0) {
    Handle mem = checked(H5Tcopy(H5T_C_S1), where, "string type");
    H5Tset_size(mem.id(), H5T_VARIABLE);
    H5Tset_cset(mem.id(), H5Tget_cset(type.id()));
    if (n > (std::size_t{1} << 20U))
      throw FormatError(where + ": attribute " + name + " claims " + std::to_string(n) + " strings");
    out = read_variable_strings(attr.id(), mem.id(), n, name, where);
  } else {
    const std::size_t size = H5Tget_size(type.id());
    // Read with one spare byte per string: some writers (LAMMPS) store no terminating NUL.
    Handle mem = checked(H5Tcopy(H5T_C_S1), where, "string type");
    H5Tset_size(mem.id(), size + 1);
    H5Tset_strpad(mem.id(), H5T_STR_NULLTERM);
    H5Tset_cset(mem.id(), H5Tget_cset(type.id()));
    std::vector<char> raw(n * (size + 1), '\0');
    checked(H5Aread(attr.id(), mem.id(), raw.data()), where, "cannot read attribute " + name);
    for (std::size_t i = 0; i < n; ++i) {
      const char* s = raw.data() + i * (size + 1);
      out.emplace_back(s, strnlen(s, size));
    }
  }
  return out;
}

std::string read_string_attribute(hid_t loc, const std::string& name, const std::string& where) {
  auto all = read_strings_attribute(loc, name, where);
  if (all.empty()) throw FormatError(where + ": attribute " + name + " is empty");
  return all.front();
}

template <class T>
static std::vector<T> read_numeric_attribute(hid_t loc, const std::string& name, hid_t mem, const std::string& where) {
  Handle attr = open_attribute(loc, name, where);
  Handle type = checked(H5Aget_type(attr.id()), where, "cannot read the type of attribute " + name);
  const H5T_class_t cls = H5Tget_class(type.id());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) throw FormatError(where + ": attribute " + name + " is not numeric");
  Handle space = checked(H5Aget_space(attr.id()), where, "cannot read attribute " + name);
  std::vector<T> out(element_count(space.id()));
  checked(H5Aread(attr.id(), mem, out.data()), where, "cannot read attribute " + name);
  return out;
}

std::vector<std::int64_t> read_int_attribute(hid_t loc, const std::string& name, const std::string& where) {
  return read_numeric_attribute<std::int64_t>(loc, name, H5T_NATIVE_INT64, where);
}

std::vector<double> read_double_attribute(hid_t loc, const std::string& name, const std::string& where) {
  return read_numeric_attribute<double>(loc, name, H5T_NATIVE_DOUBLE, where);
}

void write_strings_attribute(hid_t loc, const std::string& name, const std::vector<std::string>& values,
                             const std::string& where) {
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size() + 1);
  Handle type = checked(H5Tcopy(H5T_C_S1), where, "string type");
  H5Tset_size(type.id(), width);
  H5Tset_strpad(type.id(), H5T_STR_NULLTERM);
  H5Tset_cset(type.id(), H5T_CSET_UTF8);
  const hsize_t n = values.size();
  Handle space = checked(H5Screate_simple(1, &n, nullptr), where, "dataspace");
  std::vector<char> raw(values.size() * width, '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    std::memcpy(raw.data() + i * width, values[i].data(), values[i].size());
  Handle attr = checked(H5Acreate2(loc, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), where,
                        "cannot create attribute " + name);
  checked(H5Awrite(attr.id(), type.id(), raw.data()), where, "cannot write attribute " + name);
}

namespace {
// A scalar fixed-length string, NUL-terminated, sized to the value (the scene text too):
// fixed-length strings are read in place, without the guarded child a variable-length one
// needs (read_variable_strings), so reading granfd's own files forks nothing.
void write_fixed_string_attribute(hid_t loc, const std::string& name, const std::string& value, H5T_cset_t cset,
                                  const std::string& where) {
  Handle type = checked(H5Tcopy(H5T_C_S1), where, "string type");
  H5Tset_size(type.id(), value.size() + 1);
  H5Tset_strpad(type.id(), H5T_STR_NULLTERM);
  H5Tset_cset(type.id(), cset);
  Handle space = checked(H5Screate(H5S_SCALAR), where, "dataspace");
  Handle attr = checked(H5Acreate2(loc, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), where,
                        "cannot create attribute " + name);
  checked(H5Awrite(attr.id(), type.id(), value.c_str()), where, "cannot write attribute " + name);
}
}  // namespace

void write_string_attribute(hid_t loc, const std::string& name, const std::string& value, const std::string& where) {
  write_fixed_string_attribute(loc, name, value, H5T_CSET_UTF8, where);
}

void write_int_attribute(hid_t loc, const std::string& name, const std::vector<std::int32_t>& values, bool scalar,
                         const std::string& where) {
  const hsize_t n = values.size();
  Handle space = checked(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), where, "dataspace");
  Handle attr = checked(H5Acreate2(loc, name.c_str(), H5T_STD_I32LE, space.id(), H5P_DEFAULT, H5P_DEFAULT), where,
                        "cannot create attribute " + name);
  checked(H5Awrite(attr.id(), H5T_NATIVE_INT32, values.data()), where, "cannot write attribute " + name);
}

void write_double_attribute(hid_t loc, const std::string& name, double value, const std::string& where) {
  Handle space = checked(H5Screate(H5S_SCALAR), where, "dataspace");
  Handle attr = checked(H5Acreate2(loc, name.c_str(), H5T_IEEE_F64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT), where,
                        "cannot create attribute " + name);
  checked(H5Awrite(attr.id(), H5T_NATIVE_DOUBLE, &value), where, "cannot write attribute " + name);
}

std::vector<hsize_t> shape(hid_t dataset) {
  Handle space(H5Dget_space(dataset));
  if (!space.valid()) return {};
  const int rank = H5Sget_simple_extent_ndims(space.id());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  return dims;
}

H5T_class_t type_class(hid_t dataset) {
  Handle type(H5Dget_type(dataset));
  return type.valid() ? H5Tget_class(type.id()) : H5T_NO_CLASS;
}

void require_available_filters(hid_t dataset, const std::string& where) {
  Handle dcpl(H5Dget_create_plist(dataset));
  if (!dcpl.valid()) return;
  const int n = H5Pget_nfilters(dcpl.id());
  for (int i = 0; i < n; ++i) {
    unsigned flags = 0;
    std::size_t n_values = 0;
    char name[256] = {};
    unsigned config = 0;
    const H5Z_filter_t filter =
        H5Pget_filter2(dcpl.id(), static_cast<unsigned>(i), &flags, &n_values, nullptr, sizeof name, name, &config);
    if (filter < 0) continue;
    if (H5Zfilter_avail(filter) <= 0) {
      std::string label = name[0] != '\0' ? std::string(name) : std::string("unnamed");
      if (filter == 32000) label = "lzf";
      if (filter == 32001) label = "blosc";
      throw FormatError(where + ": compressed with filter " + std::to_string(filter) + " (" + label +
                        "), which this HDF5 library cannot decode");
    }
  }
}

void read_slab(hid_t dataset, const std::vector<hsize_t>& start, const std::vector<hsize_t>& count, hid_t mem_type,
               void* buffer, const std::string& where) {
  Handle file_space = checked(H5Dget_space(dataset), where, "cannot read the dataspace");
  if (!start.empty()) {
    checked(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), where,
            "cannot select frames");
  }
  std::vector<hsize_t> mem_dims = count;
  Handle mem_space =
      checked(mem_dims.empty() ? H5Screate(H5S_SCALAR)
                               : H5Screate_simple(static_cast<int>(mem_dims.size()), mem_dims.data(), nullptr),
              where, "dataspace");
  checked(H5Dread(dataset, mem_type, mem_space.id(), file_space.id(), H5P_DEFAULT, buffer), where,
          "cannot read data (file truncated or corrupt?)");
}

template <>
hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
hid_t native_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
hid_t native_type<std::int32_t>() {
  return H5T_NATIVE_INT32;
}
template <>
hid_t native_type<std::int8_t>() {
  return H5T_NATIVE_INT8;
}

void require_stored(hid_t dataset, const std::string& where) {
  {
    Handle dcpl(H5Dget_create_plist(dataset));
    if (dcpl.valid()) {
      if (H5Pget_layout(dcpl.id()) == H5D_VIRTUAL)
        throw FormatError(where + ": a virtual dataset (its data are in other files, which may be missing): refused, "
                                  "a file is read as itself");
      if (H5Pget_external_count(dcpl.id()) > 0)
        throw FormatError(where + ": stored in " + std::to_string(H5Pget_external_count(dcpl.id())) +
                          " external raw file(s): refused, a file is read as itself");
    }
  }
  const auto dims = shape(dataset);
  // A chunked dataset's index is walked by the calls below, chunk by chunk: a shape of 10¹² over
  // chunks of 64 took minutes. Every chunk a writer wrote costs the file at least a byte, so more
  // chunks than the file has bytes were never written.
  {
    Handle dcpl(H5Dget_create_plist(dataset));
    if (dcpl.valid() && H5Pget_layout(dcpl.id()) == H5D_CHUNKED && !dims.empty()) {
      std::vector<hsize_t> chunk(dims.size(), 1);
      H5Pget_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data());
      double chunks = 1;
      for (std::size_t a = 0; a < dims.size(); ++a)
        chunks *= std::ceil(static_cast<double>(dims[a]) / static_cast<double>(std::max<hsize_t>(chunk[a], 1)));
      // The bytes stored on disk: not H5Fget_filesize (the end of the address space, which a lying
      // index moves as far as it likes), nor the apparent size (such a file is sparse).
      std::uintmax_t file_bytes = 0;
      if (const ssize_t n = H5Fget_name(dataset, nullptr, 0); n > 0) {
        std::string name(static_cast<std::size_t>(n), '\0');
        H5Fget_name(dataset, name.data(), name.size() + 1);
        struct stat st {};
        if (::stat(name.c_str(), &st) == 0)
          file_bytes = std::min<std::uintmax_t>(static_cast<std::uintmax_t>(st.st_size),
                                                static_cast<std::uintmax_t>(st.st_blocks) * 512);
      }
      if (file_bytes > 0 && chunks > static_cast<double>(file_bytes)) {
        std::string shape_text;
        for (auto d : dims) shape_text += (shape_text.empty() ? "" : " x ") + std::to_string(d);
        throw FormatError(where + ": its shape [" + shape_text + "] claims " + short_number(chunks) +
                          " chunks in a file of " + byte_text(static_cast<double>(file_bytes)) + " (never written)");
      }
    }
  }
  double claimed = 1;
  for (auto d : dims) claimed *= static_cast<double>(d);
  Handle type(H5Dget_type(dataset));
  claimed *= type.valid() ? static_cast<double>(H5Tget_size(type.id())) : 8.0;
  if (claimed <= 64.0 * 1024 * 1024) return;
  std::string shape_text;
  for (auto d : dims) shape_text += (shape_text.empty() ? "" : " x ") + std::to_string(d);
  H5D_space_status_t status{};
  if (H5Dget_space_status(dataset, &status) >= 0 && status == H5D_SPACE_STATUS_NOT_ALLOCATED)
    throw FormatError(where + ": its shape [" + shape_text + "] is not stored in the file (never written)");
  Handle dcpl(H5Dget_create_plist(dataset));
  const bool filtered = dcpl.valid() && H5Pget_nfilters(dcpl.id()) > 0;
  const auto stored = static_cast<double>(H5Dget_storage_size(dataset));
  if (!filtered && stored < claimed / 4)
    throw FormatError(where + ": its shape [" + shape_text + "] claims " +
                      std::to_string(static_cast<long long>(claimed)) + " bytes, the file stores " +
                      std::to_string(static_cast<long long>(stored)) + " (unwritten chunks)");
}

template <class T>
std::vector<T> read_all(hid_t dataset, const std::string& where) {
  const auto dims = shape(dataset);
  std::size_t n = 1;
  double claimed = sizeof(T);
  for (auto d : dims) n *= d, claimed *= static_cast<double>(d);
  // A compressed dataset can claim any shape in a few bytes: what it claims must fit the budget.
  if (claimed > static_cast<double>(memory_budget())) {
    std::string shape_text;
    for (auto d : dims) shape_text += (shape_text.empty() ? "" : " x ") + std::to_string(d);
    throw FormatError(where + ": its shape [" + shape_text + "] needs " + byte_text(claimed) +
                      ", over the memory budget of " + byte_text(static_cast<double>(memory_budget())) +
                      " (--max-memory)");
  }
  require_stored(dataset, where);
  std::vector<T> out(n);
  if (n == 0) return out;
  const H5T_class_t cls = type_class(dataset);
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) throw FormatError(where + ": is not numeric");
  checked(H5Dread(dataset, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), where,
          "cannot read data (file truncated or corrupt?)");
  return out;
}
template std::vector<double> read_all<double>(hid_t, const std::string&);
template std::vector<std::int64_t> read_all<std::int64_t>(hid_t, const std::string&);
template std::vector<std::int32_t> read_all<std::int32_t>(hid_t, const std::string&);
template std::vector<std::int8_t> read_all<std::int8_t>(hid_t, const std::string&);

Handle create_extensible(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& inner,
                         hsize_t chunk_rows, const std::string& where, int deflate) {
  std::vector<hsize_t> dims{0};
  std::vector<hsize_t> max_dims{H5S_UNLIMITED};
  std::vector<hsize_t> chunk{std::max<hsize_t>(chunk_rows, 1)};
  for (hsize_t d : inner) {
    dims.push_back(d);
    max_dims.push_back(d);
    chunk.push_back(std::max<hsize_t>(d, 1));
  }
  Handle space =
      checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()), where, "dataspace");
  Handle dcpl = untimed(H5P_DATASET_CREATE, where);
  checked(H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data()), where, "cannot set chunking");
  if (deflate > 0) {
    checked(H5Pset_shuffle(dcpl.id()), where, "cannot set the shuffle filter");
    checked(H5Pset_deflate(dcpl.id(), static_cast<unsigned>(deflate)), where, "cannot set deflate");
  }
  create_parents(loc, name, where);
  return checked(H5Dcreate2(loc, name.c_str(), type, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT), where,
                 "cannot create dataset " + name);
}

void write_unit(hid_t dataset, const char* unit, const std::string& where) {
  write_fixed_string_attribute(dataset, "unit", unit, H5T_CSET_ASCII, where);  // ASCII, as the units module asks
}

Handle write_fixed(hid_t loc, const std::string& name, hid_t mem_type, hid_t file_type,
                   const std::vector<hsize_t>& dims, const void* data, const std::string& where) {
  Handle space = checked(
      dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
      where, "dataspace");
  Handle dcpl = untimed(H5P_DATASET_CREATE, where);
  create_parents(loc, name, where);
  Handle dset = checked(H5Dcreate2(loc, name.c_str(), file_type, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
                        where, "cannot create dataset " + name);
  written([&] { return H5Dwrite(dset.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data); }, where,
          "cannot write dataset " + name);
  return dset;
}

void append_rows(hid_t dataset, hsize_t rows, const std::vector<hsize_t>& inner, hid_t mem_type, const void* data,
                 const std::string& where) {
  if (rows == 0) return;
  auto dims = shape(dataset);
  const hsize_t old_rows = dims.at(0);
  dims[0] = old_rows + rows;
  written([&] { return H5Dset_extent(dataset, dims.data()); }, where, "cannot extend dataset");
  Handle file_space = checked(H5Dget_space(dataset), where, "dataspace");
  std::vector<hsize_t> start(dims.size(), 0);
  start[0] = old_rows;
  std::vector<hsize_t> count{rows};
  count.insert(count.end(), inner.begin(), inner.end());
  checked(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), where,
          "cannot select rows");
  Handle mem_space =
      checked(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), where, "dataspace");
  written([&] { return H5Dwrite(dataset, mem_type, mem_space.id(), file_space.id(), H5P_DEFAULT, data); }, where,
          "cannot write rows");
}

}  // namespace granfd::hdf5
