#include "granfd/formats/validate.hpp"

#include <algorithm>

#include "granfd/core/error.hpp"
#include "granfd/formats/trajectory.hpp"
#include "hdf5.hpp"

namespace granfd {

namespace {

haddr_t address_of(hid_t file, const std::string& path) {
  H5O_info_t info;
  if (H5Oget_info_by_name(file, path.c_str(), &info, H5P_DEFAULT) < 0) return HADDR_UNDEF;
  return info.addr;
}

}  // namespace

namespace {

// Every frame must read back with finite values.
void read_every_frame(TrajectoryReader& reader, std::vector<std::string>& problems) {
  const TrajectoryInfo& info = reader.info();
  try {
    const std::size_t stride = std::max<std::size_t>(1, info.n_particles * static_cast<std::size_t>(info.dimension));
    const std::size_t block = std::max<std::size_t>(1, (std::size_t{1} << 22U) / stride);
    for (std::size_t first = 0; first < info.n_frames; first += block)
      (void)reader.read(first, std::min(block, info.n_frames - first), info.fields);
  } catch (const Error& e) {
    problems.push_back(e.what());
  }
}

}  // namespace

std::vector<std::string> validate_trajectory(const std::filesystem::path& path) {
  Validation v = validate_file(path);
  if (!v.foreign) v.problems.insert(v.problems.end(), v.differences.begin(), v.differences.end());
  return v.problems;
}

Validation validate_file(const std::filesystem::path& path) {
  Validation result;
  // Departures from the contract (problems only for granfd files: validate_trajectory).
  std::vector<std::string>& differences = result.differences;
  const std::string w = path.string();
  std::unique_ptr<TrajectoryReader> reader;
  try {
    ReaderOptions options;
    options.content_problems = &result.problems;  // every content problem, not just the first
    reader = open_trajectory(path, options);
  } catch (const Error& e) {
    result.problems.push_back(e.what());
    return result;
  }
  const TrajectoryInfo& info = reader->info();
  result.foreign = info.creator != "granfd";
  if (info.format != "H5MD") {
    differences.push_back(w + ": is a " + info.format + " file, not H5MD (granfd import converts it)");
    read_every_frame(*reader, result.problems);
    return result;
  }
  for (const auto& warning : info.warnings) differences.push_back(warning);

  hdf5::Handle file = hdf5::open_file(path);
  const hid_t f = file.id();
  if (info.format_version != "1.1")
    differences.push_back(w + ": H5MD version " + info.format_version + ", the contract is 1.1");
  if (info.creator.empty()) differences.push_back(w + ": /h5md/creator name is missing");
  if (!hdf5::is_group(f, "/h5md/modules/units")) differences.push_back(w + ": /h5md/modules/units is missing");
  if (info.particle_group != "/particles/all")
    differences.push_back(w + ": the particle group is " + info.particle_group + ", not /particles/all");
  const std::string g = info.particle_group;
  if (info.n_frames == 0)
    differences.push_back(w + ": holds no frame" +
                       (incompleteness(info).empty() ? "" : " (" + incompleteness(info) + ")"));
  else if (!info.has_time())
    differences.push_back(w + ": " + g + " has no time");
  if (!info.box.any_periodic()) differences.push_back(w + ": " + g + "/box is not periodic");
  if (!info.has_mass()) differences.push_back(w + ": " + g + "/mass is missing");
  if (!hdf5::is_dataset(f, g + "/species"))
    differences.push_back(w + ": " + g + "/species is missing or not fixed in time");
  if (!info.fields.contains(Field::position) && !info.fields.contains(Field::velocity))
    differences.push_back(w + ": " + g + " has neither position nor velocity");
  if (info.fields.contains(Field::position) && info.box.any_periodic() && !info.fields.contains(Field::image))
    differences.push_back(w + ": " + g + "/image is missing (positions are wrapped)");
  if (info.positions == PositionConvention::unwrapped)
    differences.push_back(w + ": positions are stored unwrapped; the contract stores them wrapped");
  for (const char* field : {"position", "image", "velocity"}) {
    const std::string value = g + "/" + field + "/value";
    if (!hdf5::is_dataset(f, value)) continue;
    auto ds = hdf5::open_dataset(f, value, w);
    hdf5::Handle type(H5Dget_type(ds.id()));
    const bool is_image = std::string(field) == "image";
    if (!is_image && (H5Tget_class(type.id()) != H5T_FLOAT || H5Tget_size(type.id()) != 8))
      differences.push_back(w + ": " + value + " is not float64");
    hdf5::Handle dcpl(H5Dget_create_plist(ds.id()));
    if (H5Pget_layout(dcpl.id()) != H5D_CHUNKED) differences.push_back(w + ": " + value + " is not chunked");
    for (const char* link : {"step", "time"}) {
      const std::string own = g + "/" + field + "/" + link;
      const std::string lead = g + "/" + (info.fields.contains(Field::position) ? "position" : "velocity") + "/" + link;
      if (hdf5::is_dataset(f, own) && hdf5::is_dataset(f, lead) && address_of(f, own) != address_of(f, lead))
        differences.push_back(w + ": " + own + " is not hard-linked to " + lead);
    }
  }
  if (!hdf5::is_group(f, "/parameters/granfd")) {
    differences.push_back(w + ": /parameters/granfd is missing (scene, seed, code version)");
  } else {
    auto params = hdf5::open_group(f, "/parameters/granfd", w);
    for (const char* attr : {"scene", "seed", "code_version"})
      if (!hdf5::has_attribute(params.id(), attr)) differences.push_back(w + ": /parameters/granfd has no " + attr);
  }
  if ((info.markers.has_drag || info.markers.has_kicks) && !hdf5::is_group(f, "/h5md/modules/granfd_perturbation"))
    differences.push_back(w + ": perturbation markers without /h5md/modules/granfd_perturbation");
  if ((info.markers.has_drag || info.markers.has_kicks) && info.markers.location != "/parameters/granfd/perturbation")
    differences.push_back(w + ": perturbation markers under " + info.markers.location +
                       ", not /parameters/granfd/perturbation (an older layout; granfd import rewrites it)");
  // Time-dependent box edges (a fixed edges dataset is H5MD too, but MDAnalysis cannot read it).
  if (info.box.any_periodic() && !hdf5::is_dataset(f, g + "/box/edges/value"))
    differences.push_back(w + ": " + g + "/box/edges is not a time-dependent element");
  read_every_frame(*reader, result.problems);
  return result;
}

}  // namespace granfd
