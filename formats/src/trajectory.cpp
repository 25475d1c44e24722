#include "granfd/formats/trajectory.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "granfd/core/error.hpp"
#include "granfd/formats/input_file.hpp"
#include "granfd/formats/protocol_file.hpp"
#include "hdf5.hpp"
#include "readers.hpp"

namespace granfd {

std::string FieldSet::names() const {
  std::string out;
  auto add = [&](Field f, const char* name) {
    if (!contains(f)) return;
    if (!out.empty()) out += ", ";
    out += name;
  };
  add(Field::position, "position");
  add(Field::image, "image");
  add(Field::velocity, "velocity");
  add(Field::malliavin_weight, "malliavin_weight");
  return out.empty() ? "none" : out;
}

std::size_t TrajectoryInfo::count(std::int32_t s) const {
  return static_cast<std::size_t>(std::count(species.begin(), species.end(), s));
}

std::size_t TrajectoryInfo::system_count(std::int32_t s) const {
  if (physics && s >= 0 && static_cast<std::size_t>(s) < physics->count.size())
    return physics->count[static_cast<std::size_t>(s)];
  return count(s);
}

bool TrajectoryInfo::holds_part_of_the_system() const {
  for (std::size_t s = 0; s < n_species(); ++s)
    if (system_count(static_cast<std::int32_t>(s)) != count(static_cast<std::int32_t>(s))) return true;
  return false;
}

double TrajectoryInfo::species_mass(std::int32_t s) const {
  double m = std::nan("");
  bool held = false;
  for (std::size_t i = 0; i < species.size() && !mass.empty(); ++i) {
    if (species[i] != s) continue;
    held = true;
    if (std::isnan(m))
      m = mass[i];
    else if (mass[i] != m)
      return std::nan("");
  }
  // A species the particle group does not hold ([output] particles): the run's own m_s.
  if (!held && physics && s >= 0 && static_cast<std::size_t>(s) < physics->mass.size())
    return physics->mass[static_cast<std::size_t>(s)];
  return m;
}

namespace {

// NaN and ±inf are the doubles whose exponent bits are all set. The 64-bit compare vectorises
// only with AVX2, hence a clone for it (dispatched at load time) beside the portable one; this
// pass runs over every value read and costs as much as the read itself when scalar.
__attribute__((target_clones("avx2", "default"))) bool any_non_finite(const double* values, std::size_t n) {
  constexpr std::uint64_t exponent = 0x7ff0000000000000ULL;
  std::uint64_t bad = 0;
  for (std::size_t k = 0; k < n; ++k)
    bad |= static_cast<std::uint64_t>((std::bit_cast<std::uint64_t>(values[k]) & exponent) == exponent);
  return bad != 0;
}

void require_finite(const std::vector<double>& values, const FrameBlock& b, const TrajectoryInfo& info,
                    const char* field) {
  if (!any_non_finite(values.data(), values.size())) return;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (std::isfinite(values[k])) continue;
    const std::size_t stride = b.frame_stride();
    const std::size_t frame = b.first_frame + k / stride;
    const std::size_t particle = (k % stride) / static_cast<std::size_t>(b.dimension);
    throw FormatError(info.path.string() + ": " + field + " of particle " + std::to_string(particle) + " at frame " +
                      std::to_string(frame) + " is " + number_text(values[k]));
  }
}

}  // namespace

std::size_t TrajectoryReader::preferred_block_frames() const {
  const std::size_t stride = std::max<std::size_t>(1, m_info.n_particles * static_cast<std::size_t>(m_info.dimension));
  return std::max<std::size_t>(1, (std::size_t{1} << 19U) / stride);  // about 4 MiB of doubles per field
}

FrameBlock TrajectoryReader::read(std::size_t first, std::size_t count, FieldSet fields, FrameBlock recycled) {
  return read_particles(first, count, fields, 0, m_info.n_particles, std::move(recycled));
}

void TrajectoryReader::read_frames(std::size_t first, std::size_t count, FieldSet fields, std::size_t first_particle,
                                   std::size_t n_particles, FrameBlock& out) {
  FrameBlock all;
  all.n_particles = m_info.n_particles;
  all.dimension = m_info.dimension;
  read_frames(first, count, fields, all);
  const auto d = static_cast<std::size_t>(m_info.dimension);
  const std::size_t full = m_info.n_particles * d, part = n_particles * d;
  auto slice = [&](const auto& from, auto& to) {
    to.resize(count * part);
    for (std::size_t t = 0; t < count; ++t)
      std::copy(from.begin() + static_cast<std::ptrdiff_t>(t * full + first_particle * d),
                from.begin() + static_cast<std::ptrdiff_t>(t * full + first_particle * d + part),
                to.begin() + static_cast<std::ptrdiff_t>(t * part));
  };
  if (fields.contains(Field::position)) slice(all.position, out.position);
  if (fields.contains(Field::image)) slice(all.image, out.image);
  if (fields.contains(Field::velocity)) slice(all.velocity, out.velocity);
  if (fields.contains(Field::malliavin_weight)) slice(all.malliavin_weight, out.malliavin_weight);
  out.box_edges = std::move(all.box_edges);
}

FrameBlock TrajectoryReader::read_particles(std::size_t first, std::size_t count, FieldSet fields,
                                            std::size_t first_particle, std::size_t n_particles, FrameBlock recycled) {
  if (first_particle > m_info.n_particles || n_particles > m_info.n_particles - first_particle)
    throw InputError(m_info.path.string() + ": particles [" + std::to_string(first_particle) + ", " +
                     std::to_string(first_particle + n_particles) +
                     ") are past N = " + std::to_string(m_info.n_particles));
  const auto missing = fields & (FieldSet(Field::position | Field::image | Field::velocity) | Field::malliavin_weight);
  for (Field f : {Field::position, Field::image, Field::velocity, Field::malliavin_weight}) {
    if (missing.contains(f) && !m_info.fields.contains(f))
      throw InputError(m_info.path.string() + ": has no " + FieldSet(f).names() +
                       " (fields present: " + m_info.fields.names() + ")");
  }
  if (first > m_info.n_frames || count > m_info.n_frames - first)
    throw InputError(m_info.path.string() + ": frames [" + std::to_string(first) + ", " +
                     std::to_string(first + count) + ") are past the end (" + std::to_string(m_info.n_frames) +
                     " frames)");
  FrameBlock b = std::move(recycled);
  b.first_frame = first;
  b.n_frames = count;
  b.n_particles = n_particles;
  b.dimension = m_info.dimension;
  b.fields = fields;
  b.step.assign(m_info.step.begin() + static_cast<std::ptrdiff_t>(first),
                m_info.step.begin() + static_cast<std::ptrdiff_t>(first + count));
  b.time.clear();
  if (m_info.has_time())
    b.time.assign(m_info.time.begin() + static_cast<std::ptrdiff_t>(first),
                  m_info.time.begin() + static_cast<std::ptrdiff_t>(first + count));
  // Fields not asked for are emptied (capacity kept), so a block never carries stale data.
  if (!fields.contains(Field::position)) b.position.clear();
  if (!fields.contains(Field::image)) b.image.clear();
  if (!fields.contains(Field::velocity)) b.velocity.clear();
  if (!fields.contains(Field::malliavin_weight)) b.malliavin_weight.clear();
  b.box_edges.clear();
  if (count > 0) {
    if (first_particle == 0 && n_particles == m_info.n_particles)
      read_frames(first, count, fields, b);
    else
      read_frames(first, count, fields, first_particle, n_particles, b);
  }
  if (fields.contains(Field::position)) require_finite(b.position, b, m_info, "position");
  if (fields.contains(Field::velocity)) require_finite(b.velocity, b, m_info, "velocity");
  if (fields.contains(Field::malliavin_weight))
    require_finite(b.malliavin_weight, b, m_info, "granfd_malliavin_weight");
  return b;
}

namespace detail {

void assign_species(TrajectoryInfo& info, const std::vector<std::string>& labels) {
  // Integer labels first, in numeric order ("2" before "10"), then the others lexically: a strict
  // order for any mix (a label too long for an int64 is not an integer here).
  auto integer = [](const std::string& s) -> std::optional<std::int64_t> {
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
    return v;
  };
  auto before = [&](const std::string& a, const std::string& b) {
    const auto x = integer(a), y = integer(b);
    if (x && y) return *x < *y;
    if (x.has_value() != y.has_value()) return x.has_value();
    return a < b;
  };
  std::vector<std::string> distinct(labels.begin(), labels.end());
  std::sort(distinct.begin(), distinct.end(), before);
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  info.species_names = distinct;
  info.species.resize(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i)
    info.species[i] = static_cast<std::int32_t>(std::lower_bound(distinct.begin(), distinct.end(), labels[i], before) -
                                                distinct.begin());
}

}  // namespace detail

namespace detail {

namespace {

// Content that would make an analysis divide by zero, index out of range or average garbage is
// refused here, once for every reader, naming the dataset and the value.
void check_content(const TrajectoryInfo& info, std::vector<std::string>* sink) {
  const std::string where = info.path.string();
  // One problem: thrown, or collected (validate) and the checks go on.
  auto problem = [sink](const std::string& message) {
    if (!sink) throw FormatError(message);
    if (sink->size() < 20) sink->push_back(message);
  };
  if (info.n_particles == 0) problem(where + ": holds 0 particles");
  if (info.species.size() != info.n_particles)
    problem(where + ": " + std::to_string(info.species.size()) + " species ids for " +
            std::to_string(info.n_particles) + " particles");
  // Each loop reports its first problem only.
  for (std::size_t i = 0; i < info.species.size(); ++i)
    if (info.species[i] < 0 || static_cast<std::size_t>(info.species[i]) >= info.species_names.size()) {
      problem(where + ": species id of particle " + std::to_string(i) + " is " + std::to_string(info.species[i]) +
              ", outside the " + std::to_string(info.species_names.size()) + " species the file names");
      break;
    }
  for (std::size_t t = 1; t < info.time.size(); ++t)
    if (!(info.time[t] > info.time[t - 1])) {
      problem(where + ": time does not increase at frame " + std::to_string(t) + " (" + number_text(info.time[t - 1]) +
              " then " + number_text(info.time[t]) + ")");
      break;
    }
  const auto& m = info.markers;
  if (m.has_drag) {
    const std::string w = where + ": " + m.location + "/drag";
    std::vector<char> seen(info.n_particles, 0);
    for (auto t : m.drag.tagged) {
      if (t < 0 || static_cast<std::size_t>(t) >= info.n_particles) {
        problem(w + "/tagged holds particle " + std::to_string(t) + ", outside [0, N)");
        break;
      }
      if (seen[static_cast<std::size_t>(t)]++ != 0) {
        problem(w + "/tagged holds particle " + std::to_string(t) + " twice");
        break;
      }
    }
    double norm = 0;
    for (double f : m.drag.force) norm += f * f;
    if (!std::isfinite(norm) || norm == 0)
      problem(w + "/force is " + (std::isfinite(norm) ? "zero" : "not finite") + "; the mobility divides by it");
    for (std::size_t k = 0; k < m.drag.segments.size(); ++k) {
      const auto& seg = m.drag.segments[k];
      if (seg.step_off >= 0 && seg.step_off < seg.step_on)
        problem(w + ": segment " + std::to_string(k) + " is switched off at step " + std::to_string(seg.step_off) +
                ", before it is switched on (" + std::to_string(seg.step_on) + ")");
      if (k > 0 && seg.step_on <= m.drag.segments[k - 1].step_on)
        problem(w + "/step_on does not increase at segment " + std::to_string(k));
      const auto g = std::find_if(seg.sign.begin(), seg.sign.end(), [](auto x) { return x != 1 && x != -1; });
      if (g != seg.sign.end()) problem(w + "/sign holds " + std::to_string(*g) + ", expected ±1");
    }
  }
  if (m.has_kicks) {
    const std::string w = where + ": " + m.location + "/kick";
    if (m.kick.kick_axis < 0 || m.kick.kick_axis >= info.dimension || m.kick.wave_axis < 0 ||
        m.kick.wave_axis >= info.dimension)
      problem(w + ": kick_axis " + std::to_string(m.kick.kick_axis) + " or wave_axis " +
              std::to_string(m.kick.wave_axis) + " is not an axis of d = " + std::to_string(info.dimension));
    for (std::size_t k = 0; k < m.kick.kicks.size(); ++k) {
      const auto& kick = m.kick.kicks[k];
      if (!std::isfinite(kick.amplitude) || kick.amplitude == 0)
        problem(w + "/amplitude of kick " + std::to_string(k) + " is " + number_text(kick.amplitude) +
                "; the response divides by it");
      if (kick.mode < 1) problem(w + "/mode of kick " + std::to_string(k) + " is " + std::to_string(kick.mode));
      const auto g = std::find_if(kick.sign.begin(), kick.sign.end(), [](auto x) { return x != 1 && x != -1; });
      if (g != kick.sign.end()) problem(w + ": kick_sign holds " + std::to_string(*g) + ", expected ±1");
    }
  }
  if (info.physics) {
    const auto& p = *info.physics;
    const std::string w = where + ": /parameters/granfd/physics";
    auto bad = [&](const std::string& what, double x) { problem(w + ": " + what + " is " + number_text(x)); };
    for (const auto& row : p.alpha)
      for (double a : row)
        if (!(a >= 0 && a <= 1)) bad("a restitution coefficient (must be in [0, 1])", a);
    for (double sigma : p.diameter)
      if (!(sigma >= 0) || !std::isfinite(sigma)) bad("a diameter", sigma);
    if (!(p.number_density > 0) || !std::isfinite(p.number_density)) bad("number_density", p.number_density);
    for (double x : {p.packing_fraction, p.xi0_squared, p.zeta, p.bath_temperature, p.bath_gamma})
      if (!(x >= 0) || !std::isfinite(x)) bad("a driving or density parameter", x);
    if (p.diameter.size() != info.species_names.size())
      problem(w + ": describes " + std::to_string(p.diameter.size()) + " species, the file has " +
              std::to_string(info.species_names.size()));
  }
}

}  // namespace

void apply_options(TrajectoryInfo& info, const ReaderOptions& options) {
  const std::string where = info.path.string();
  info.stored_dimension = info.dimension;
  check_content(info, options.content_problems);
  if (options.dt) {
    if (!(*options.dt > 0.0) || !std::isfinite(*options.dt))
      throw InputError(option_name("dt") + " " + number_text(*options.dt) + " is not positive");
    if (info.has_time()) {
      info.warnings.push_back(where + ": the file has time; " + option_name("dt") + " is not used");
    } else {
      info.time.resize(info.step.size());
      for (std::size_t t = 0; t < info.step.size(); ++t) info.time[t] = static_cast<double>(info.step[t]) * *options.dt;
      info.time_from_dt = true;
    }
  }
  if (!options.species_map.empty()) {
    std::vector<std::string> labels(info.species.size());
    for (const auto& [from, to] : options.species_map) {
      if (std::find(info.species_names.begin(), info.species_names.end(), from) == info.species_names.end())
        throw InputError(option_name("species-map") + ": " + where + " has no species '" + from + "'");
    }
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const auto& label = info.species_names[static_cast<std::size_t>(info.species[i])];
      auto it = options.species_map.find(label);
      labels[i] = it == options.species_map.end() ? label : it->second;
    }
    detail::assign_species(info, labels);
  }
  if (!options.masses.empty()) {
    if (info.has_mass())
      info.warnings.push_back(where + ": the file has masses; " + option_name("mass") + " overrides them");
    for (const auto& [label, m] : options.masses) {
      if (std::find(info.species_names.begin(), info.species_names.end(), label) == info.species_names.end())
        throw InputError(option_name("mass") + ": " + where + " has no species '" + label + "'");
      if (!(m > 0.0) || !std::isfinite(m))
        throw InputError(option_name("mass") + " " + label + "=" + number_text(m) + " is not positive");
    }
    std::vector<double> mass(info.n_particles, std::nan(""));
    for (std::size_t i = 0; i < info.n_particles; ++i) {
      const auto& label = info.species_names[static_cast<std::size_t>(info.species[i])];
      auto it = options.masses.find(label);
      if (it != options.masses.end())
        mass[i] = it->second;
      else if (info.has_mass())
        mass[i] = info.mass[i];
      else
        throw InputError(option_name("mass") + ": no mass given for species '" + label + "' of " + where);
    }
    info.mass = std::move(mass);
  }
  for (std::size_t i = 0; i < info.mass.size(); ++i)
    if (!(info.mass[i] > 0.0) || !std::isfinite(info.mass[i])) {
      const std::string message = where + ": mass of particle " + std::to_string(i) + " is " +
                                  number_text(info.mass[i]) + " (must be positive)";
      if (!options.content_problems) throw FormatError(message);
      options.content_problems->push_back(message);
      break;  // one line for the masses, not one per particle
    }
  for (std::size_t t = 1; t < info.step.size(); ++t)
    if (info.step[t] <= info.step[t - 1]) {
      const std::string message = where + ": step does not increase at frame " + std::to_string(t) + " (" +
                                  std::to_string(info.step[t - 1]) + " then " + std::to_string(info.step[t]) + ")";
      if (!options.content_problems) throw FormatError(message);
      options.content_problems->push_back(message);
      break;
    }
  for (double t : info.time)
    if (!std::isfinite(t)) throw FormatError(where + ": time holds " + number_text(t));
}

}  // namespace detail

std::string incompleteness(const TrajectoryInfo& info) {
  if (!info.complete || *info.complete) return {};
  return "incomplete: " + std::to_string(info.n_frames) +
         (info.planned_frames ? " of " + std::to_string(*info.planned_frames) : std::string()) +
         " frames (the writer did not close the file: the run was killed or stopped by an error; every frame "
         "it holds was flushed whole)";
}

FileFormat detect_format(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path.string() + ": cannot open for reading");
  char head[8] = {};
  in.read(head, sizeof head);
  const auto got = in.gcount();
  if (got == 0) throw FormatError(path.string() + ": is empty");
  static constexpr char hdf5_signature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  if (got == 8 && std::equal(head, head + 8, hdf5_signature)) return FileFormat::h5md;
  in.clear();
  in.seekg(0);
  // The first non-blank line decides, looked for in the first 64 KiB only (a file without line
  // ends is no text trajectory, and is not read whole to find out).
  std::string text(64 * 1024, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // a UTF-8 byte-order mark
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const auto start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos) continue;
    if (line.compare(start, 5, "ITEM:") == 0) return FileFormat::lammps_dump;
    const auto end = line.find_last_not_of(" \t\r");
    const std::string first = line.substr(start, end - start + 1);
    // (extended) XYZ: the first line is the atom count.
    if (std::all_of(first.begin(), first.end(), [](char c) { return c >= '0' && c <= '9'; })) return FileFormat::extxyz;
    break;
  }
  // HDF5 files may also start at a user-block offset (512, 1024, …).
  if (hdf5::is_hdf5(path)) return FileFormat::h5md;
  throw FormatError(path.string() + ": not a recognised trajectory (H5MD, LAMMPS dump or extended XYZ)");
}

std::unique_ptr<TrajectoryReader> open_trajectory(const std::filesystem::path& path, const ReaderOptions& options) {
  std::unique_ptr<TrajectoryReader> reader;
  if (auto arrays = registered_arrays(path)) {
    reader = detail::open_arrays(path, std::move(arrays), options);
  } else {
    if (const auto why = not_a_regular_file(path); !why.empty()) throw FormatError(why);
    const FileFormat format = options.format == FileFormat::automatic ? detect_format(path) : options.format;
    switch (format) {
      case FileFormat::h5md:
        if (!hdf5::is_hdf5(path)) throw FormatError(path.string() + ": not an HDF5 file");
        reader = detail::open_h5md(path, options);
        break;
      case FileFormat::lammps_dump:
        reader = detail::open_lammps_dump(path, options);
        break;
      case FileFormat::extxyz:
        reader = detail::open_extxyz(path, options);
        break;
      case FileFormat::automatic:
        break;
    }
  }
  reader = detail::select_axes(std::move(reader), options);
  if (!options.protocol.empty()) {
    TrajectoryInfo& info = detail::ReaderAccess::info(*reader);
    info.markers = read_protocol(options.protocol, info);
  }
  return reader;
}

}  // namespace granfd
