#include "granfd/formats/results_writer.hpp"

#include <algorithm>
#include <cstdint>

#include "granfd/version.hpp"
#include "hdf5.hpp"

namespace granfd {

void write_results(const std::filesystem::path& path, const std::vector<ResultCurve>& curves,
                   const std::vector<ResultScalar>& scalars, const std::string& provenance, const std::string& json) {
  const std::string w = path.string();
  hdf5::Handle file = hdf5::create_file(path);
  const hid_t f = file.id();
  auto h5md = hdf5::create_group(f, "/h5md", w);
  hdf5::write_int_attribute(h5md.id(), "version", {1, 1}, false, w);
  auto creator = hdf5::create_group(f, "/h5md/creator", w);
  hdf5::write_string_attribute(creator.id(), "name", "granfd", w);
  hdf5::write_string_attribute(creator.id(), "version", code_version, w);
  auto author = hdf5::create_group(f, "/h5md/author", w);
  hdf5::write_string_attribute(author.id(), "name", "granfd analyze", w);
  auto params = hdf5::create_group(f, "/parameters/granfd", w);
  hdf5::write_string_attribute(params.id(), "analysis", provenance, w);
  for (const auto& c : curves) {
    const std::string base = "/observables/analysis/" + c.name;
    const hsize_t n = c.value.size();
    std::vector<std::int64_t> count(c.count.begin(), c.count.end());
    hdf5::write_fixed(f, base + "/lag_time", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {n}, c.lag_time.data(), w);
    hdf5::write_fixed(f, base + "/value", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {n}, c.value.data(), w);
    hdf5::write_fixed(f, base + "/error", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {n}, c.error.data(), w);
    hdf5::write_fixed(f, base + "/count", H5T_NATIVE_INT64, H5T_STD_I64LE, {n}, count.data(), w);
  }
  for (const auto& s : scalars) {
    const double v[2] = {s.value, s.error};
    const auto ds =
        hdf5::write_fixed(f, "/observables/analysis/scalars/" + s.name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {2}, v, w);
    hdf5::write_int_attribute(ds.id(), "samples", {static_cast<std::int32_t>(std::min<std::size_t>(s.samples, INT32_MAX))},
                              true, w);
    if (!s.warning.empty()) hdf5::write_string_attribute(ds.id(), "warning", s.warning, w);
  }
  if (!json.empty())
    hdf5::write_fixed(params.id(), "analysis_json", H5T_NATIVE_UINT8, H5T_STD_U8LE, {json.size()}, json.data(), w);
  hdf5::written([&] { return H5Fflush(f, H5F_SCOPE_LOCAL); }, w, "cannot flush");
}

}  // namespace granfd
