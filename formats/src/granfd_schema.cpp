// granfd's own part of an H5MD file, read and written side by side (granfd_schema.hpp).
#include "granfd_schema.hpp"

#include <algorithm>
#include <cmath>

#include "granfd/core/error.hpp"
#include "granfd/formats/schema.hpp"
#include "granfd/formats/units.hpp"
#include "hdf5.hpp"

namespace granfd::detail {

namespace {

// The reading state: the file's name for messages, the info being filled, the schema it states.
struct GranfdPart {
  const std::string& m_where;
  TrajectoryInfo& m_info;
  int m_schema = 0;  // /parameters/granfd schema_version; 0: not stated (schema 1 or 2, by layout)
  void read_schema_version(hid_t file);
  void read_granfd_parameters(hid_t file);  // /parameters/granfd: scene, method, provenance
  void read_run_parameters(hid_t file);     // /parameters/granfd/physics (RunParameters)
  void read_markers(hid_t file);
  void read_system_temperature(hid_t file);
};

void GranfdPart::read_schema_version(hid_t f) {
  if (!hdf5::is_group(f, "/parameters/granfd")) return;
  auto params = hdf5::open_group(f, "/parameters/granfd", m_where);
  if (!hdf5::has_attribute(params.id(), "schema_version")) return;
  const std::string w = m_where + ": /parameters/granfd";
  const auto v = hdf5::read_int_attribute(params.id(), "schema_version", w);
  if (v.size() != 1 || v[0] < 1) throw FormatError(w + " schema_version is not one positive integer");
  if (v[0] > granfd_schema_version)
    throw FormatError(w + " schema_version " + std::to_string(v[0]) + " is newer than this granfd reads (" +
                      std::to_string(granfd_schema_version) + "): a newer granfd wrote it");
  m_schema = static_cast<int>(v[0]);
}

void GranfdPart::read_granfd_parameters(hid_t f) {
  auto params = hdf5::open_group(f, "/parameters/granfd", m_where);
  const std::string w = m_where + ": /parameters/granfd";
  if (hdf5::has_attribute(params.id(), "scene"))
    m_info.scene_text = hdf5::read_string_attribute(params.id(), "scene", w);
  if (hdf5::has_attribute(params.id(), "method")) m_info.method = hdf5::read_string_attribute(params.id(), "method", w);
  if (hdf5::is_dataset(params.id(), "complete")) {
    const auto shape = hdf5::shape(hdf5::open_dataset(params.id(), "complete", w).id());
    if (shape.size() != 1)
      throw FormatError(w + "/complete is not a one-dimensional dataset (rank " + std::to_string(shape.size()) + ")");
    m_info.complete = shape[0] > 0;
  }
  if (hdf5::is_dataset(params.id(), "planned_frames")) {
    const auto planned = hdf5::read_dataset<std::int64_t>(params.id(), "planned_frames", w);
    if (planned.size() != 1 || planned[0] < 0) throw FormatError(w + "/planned_frames is not one non-negative count");
    m_info.planned_frames = static_cast<std::size_t>(planned[0]);
  }
  if (hdf5::has_attribute(params.id(), "system_dimension")) {
    const auto d = hdf5::read_int_attribute(params.id(), "system_dimension", w).at(0);
    if (d < 1 || d >= m_info.dimension)
      throw FormatError(w + ": system_dimension is " + std::to_string(d) + " for " + std::to_string(m_info.dimension) +
                        " stored axes");
    m_info.system_dimension = static_cast<int>(d);
  }
  if (hdf5::has_attribute(params.id(), "run_id")) m_info.run_id = hdf5::read_string_attribute(params.id(), "run_id", w);
  if (hdf5::has_attribute(params.id(), "realization")) {
    const auto text = hdf5::read_string_attribute(params.id(), "realization", w);
    try {
      std::size_t used = 0;
      // stoull takes "-1" as 2^64 − 1: digits only.
      if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) throw std::invalid_argument(text);
      m_info.realization = std::stoull(text, &used);
      if (used != text.size()) throw std::invalid_argument(text);
    } catch (const std::exception&) {
      throw FormatError(w + ": realization '" + text + "' is not an unsigned integer");
    }
  }
  if (hdf5::has_attribute(params.id(), "seed")) {
    const auto text = hdf5::read_string_attribute(params.id(), "seed", w);
    try {
      if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) throw std::invalid_argument(text);
      m_info.seed = std::stoull(text);
    } catch (const std::exception&) {
      throw FormatError(w + ": seed '" + text + "' is not an unsigned integer");
    }
  }
}

void GranfdPart::read_run_parameters(hid_t f) {
  const std::string physics_group = "/parameters/granfd/physics";
  const std::string w = m_where + ": " + physics_group;
  auto g = hdf5::open_group(f, physics_group, m_where);
  RunParameters p;
  p.method = hdf5::read_string_attribute(g.id(), "method", w);
  p.thermostat = hdf5::read_string_attribute(g.id(), "thermostat", w);
  if (m_schema >= 3) {
    auto one = [&](const char* name) {
      const auto v = hdf5::read_double_attribute(g.id(), name, w);
      if (v.size() != 1) throw FormatError(w + " " + name + " is not one number");
      return v[0];
    };
    const auto d = hdf5::read_int_attribute(g.id(), "dimension", w);
    if (d.size() != 1) throw FormatError(w + " dimension is not one integer");
    p.dimension = static_cast<int>(d[0]);
    p.number_density = one("number_density"), p.packing_fraction = one("packing_fraction");
    p.xi0_squared = one("xi0_squared"), p.zeta = one("zeta");
    p.bath_temperature = one("bath_temperature"), p.bath_gamma = one("bath_gamma");
  } else {  // schema 2: seven positional numbers
    const auto scalars = hdf5::read_dataset<double>(g.id(), "scalars", w);
    if (scalars.size() != 7)
      throw FormatError(w + "/scalars has " + std::to_string(scalars.size()) + " values, expected 7");
    p.dimension = static_cast<int>(scalars[0]);
    p.number_density = scalars[1], p.packing_fraction = scalars[2], p.xi0_squared = scalars[3], p.zeta = scalars[4];
    p.bath_temperature = scalars[5], p.bath_gamma = scalars[6];
  }
  p.diameter = hdf5::read_dataset<double>(g.id(), "diameter", w);
  const auto coupled = hdf5::read_dataset<std::int32_t>(g.id(), "coupled", w);
  p.coupled.assign(coupled.begin(), coupled.end());
  const auto alpha = hdf5::read_dataset<double>(g.id(), "restitution", w);
  const std::size_t S = p.diameter.size();
  if (alpha.size() != S * S || p.coupled.size() != S)
    throw FormatError(w + ": restitution, coupled and diameter do not describe the same species");
  for (std::size_t r = 0; r < S; ++r)
    p.alpha.emplace_back(alpha.begin() + static_cast<std::ptrdiff_t>(r * S),
                         alpha.begin() + static_cast<std::ptrdiff_t>((r + 1) * S));
  p.test_particles.assign(S, 0);
  if (hdf5::is_dataset(g.id(), "test_particles")) {
    const auto test = hdf5::read_dataset<std::int32_t>(g.id(), "test_particles", w);
    if (test.size() != S)
      throw FormatError(w + "/test_particles has " + std::to_string(test.size()) + " values for " + std::to_string(S) +
                        " species");
    p.test_particles.assign(test.begin(), test.end());
  }
  if (hdf5::is_dataset(g.id(), "count")) {
    const auto count = hdf5::read_dataset<std::int64_t>(g.id(), "count", w);
    if (count.size() != S)
      throw FormatError(w + "/count has " + std::to_string(count.size()) + " values for " + std::to_string(S) +
                        " species");
    for (std::size_t s = 0; s < S; ++s) {
      const auto in_file = m_info.count(static_cast<std::int32_t>(s));
      if (count[s] < 0 || static_cast<std::size_t>(count[s]) < in_file)
        throw FormatError(w + "/count says " + std::to_string(count[s]) + " particles of species " + std::to_string(s) +
                          ", the particle group holds " + std::to_string(in_file));
      p.count.push_back(static_cast<std::size_t>(count[s]));
    }
  }
  if (hdf5::is_dataset(g.id(), "mass")) {
    p.mass = hdf5::read_dataset<double>(g.id(), "mass", w);
    if (p.mass.size() != S)
      throw FormatError(w + "/mass has " + std::to_string(p.mass.size()) + " values for " + std::to_string(S) +
                        " species");
    for (double m : p.mass)
      if (!(m > 0) || !std::isfinite(m)) throw FormatError(w + "/mass holds " + number_text(m) + ", not a mass");
  }
  m_info.physics = std::move(p);
}

void GranfdPart::read_system_temperature(hid_t file) {
  const std::string base = "/observables/temperature";
  const std::string w = m_where + ": " + base;
  if (!hdf5::is_group(file, base))
    throw FormatError(w + " is missing: the particle group holds part of the system, whose temperatures it needs");
  auto value_ds = hdf5::open_dataset(file, base + "/value", m_where);
  const auto shape = hdf5::shape(value_ds.id());
  const std::size_t S = m_info.n_species();
  if (shape.size() != 2 || shape[1] != S)
    throw FormatError(w + "/value is not [K][" + std::to_string(S) + "] (one temperature per species)");
  auto time = hdf5::read_dataset<double>(file, base + "/time", m_where);
  auto value = hdf5::read_all<double>(value_ds.id(), w + "/value");
  const std::size_t K = std::min(time.size(), value.size() / S);  // a killed run: the common prefix
  time.resize(K), value.resize(K * S);
  for (std::size_t k = 0; k < K; ++k) {
    if (!std::isfinite(time[k]) || (k > 0 && !(time[k] > time[k - 1])))
      throw FormatError(w + "/time does not increase at sample " + std::to_string(k));
    for (std::size_t s = 0; s < S; ++s)
      if (!std::isfinite(value[k * S + s]) || value[k * S + s] < 0)
        throw FormatError(w + "/value holds " + number_text(value[k * S + s]) + " at sample " + std::to_string(k));
  }
  m_info.system_temperature_time = std::move(time);
  m_info.system_temperature = std::move(value);
}

void GranfdPart::read_markers(hid_t file) {
  // Under /parameters/granfd from schema 2 on; schema 1 (files that state no version and have
  // none there) keeps them under /observables (formats/schema.hpp).
  const bool schema_1 = m_schema == 0 && !hdf5::is_group(file, "/parameters/granfd/perturbation");
  const std::string markers = schema_1 ? "/observables/perturbation" : "/parameters/granfd/perturbation";
  m_info.markers.location = markers;
  const std::string drag = markers + "/drag";
  if (hdf5::is_group(file, drag)) {
    const std::string w = m_where + ": " + drag;
    auto& m = m_info.markers;
    m.has_drag = true;
    m.drag.tagged = hdf5::read_dataset<std::int64_t>(file, drag + "/tagged", m_where);
    m.drag.force = hdf5::read_dataset<double>(file, drag + "/force", m_where);
    for (auto t : m.drag.tagged)
      if (t < 0 || static_cast<std::size_t>(t) >= m_info.n_particles)
        throw FormatError(w + "/tagged holds particle " + std::to_string(t) + ", outside [0, N)");
    if (m.drag.force.size() != static_cast<std::size_t>(m_info.dimension))
      throw FormatError(w + "/force has " + std::to_string(m.drag.force.size()) +
                        " components for d = " + std::to_string(m_info.dimension));
    auto step_on = hdf5::read_dataset<std::int64_t>(file, drag + "/step_on", m_where);
    auto time_on = hdf5::read_dataset<double>(file, drag + "/time_on", m_where);
    auto step_off = hdf5::read_dataset<std::int64_t>(file, drag + "/step_off", m_where);
    auto time_off = hdf5::read_dataset<double>(file, drag + "/time_off", m_where);
    auto sign_ds = hdf5::open_dataset(file, drag + "/sign", m_where);
    auto sign = hdf5::read_all<std::int8_t>(sign_ds.id(), w + "/sign");
    const auto shape = hdf5::shape(sign_ds.id());
    const std::size_t segments = step_on.size();
    const std::size_t width = shape.size() == 2 ? shape[1] : 0;
    if (time_on.size() < segments || step_off.size() < segments || time_off.size() < segments ||
        (shape.empty() ? 0 : shape[0]) < segments || width < m.drag.tagged.size())
      throw FormatError(w + ": step_on, time_on, step_off, time_off and sign differ in length");
    for (std::size_t s = 0; s < segments; ++s) {
      DragSegment seg{step_on[s], time_on[s], step_off[s], time_off[s], {}};
      seg.sign.assign(sign.begin() + static_cast<std::ptrdiff_t>(s * width),
                      sign.begin() + static_cast<std::ptrdiff_t>(s * width + m.drag.tagged.size()));
      for (auto g : seg.sign)
        if (g != 1 && g != -1) throw FormatError(w + "/sign holds " + std::to_string(g) + ", expected ±1");
      m.drag.segments.push_back(std::move(seg));
    }
  }
  const std::string kick = markers + "/kick";
  if (hdf5::is_group(file, kick)) {
    const std::string w = m_where + ": " + kick;
    auto& m = m_info.markers;
    m.has_kicks = true;
    auto amp_group = hdf5::open_group(file, kick + "/amplitude", m_where);
    if (hdf5::has_attribute(amp_group.id(), "kick_axis"))
      m.kick.kick_axis = static_cast<int>(hdf5::read_int_attribute(amp_group.id(), "kick_axis", w).at(0));
    if (hdf5::has_attribute(amp_group.id(), "wave_axis"))
      m.kick.wave_axis = static_cast<int>(hdf5::read_int_attribute(amp_group.id(), "wave_axis", w).at(0));
    auto steps = hdf5::read_dataset<std::int64_t>(file, kick + "/amplitude/step", m_where);
    auto times = hdf5::read_dataset<double>(file, kick + "/amplitude/time", m_where);
    auto amps = hdf5::read_dataset<double>(file, kick + "/amplitude/value", m_where);
    auto modes = hdf5::read_dataset<std::int32_t>(file, kick + "/mode/value", m_where);
    const std::string sign_path = m_info.particle_group + "/kick_sign/value";
    auto sign_ds = hdf5::open_dataset(file, sign_path, m_where);
    const auto shape = hdf5::shape(sign_ds.id());
    auto signs = hdf5::read_all<std::int8_t>(sign_ds.id(), m_where + ": " + sign_path);
    const std::size_t K = steps.size();
    const std::size_t N = m_info.n_particles;
    if (times.size() < K || amps.size() < K || modes.size() < K || shape.size() != 2 || shape[0] < K || shape[1] != N)
      throw FormatError(w + ": amplitude, mode and kick_sign differ in length");
    for (std::size_t k = 0; k < K; ++k) {
      Kick kk{steps[k], times[k], amps[k], modes[k], {}};
      kk.sign.assign(signs.begin() + static_cast<std::ptrdiff_t>(k * N),
                     signs.begin() + static_cast<std::ptrdiff_t>((k + 1) * N));
      m.kick.kicks.push_back(std::move(kk));
    }
  }
}

}  // namespace

void read_granfd_part(hid_t f, const std::string& where, TrajectoryInfo& info) {
  GranfdPart part{where, info};
  part.read_schema_version(f);
  part.read_markers(f);
  if (hdf5::is_group(f, "/parameters/granfd")) part.read_granfd_parameters(f);
  if (hdf5::is_group(f, "/parameters/granfd/physics")) part.read_run_parameters(f);
  if (info.holds_part_of_the_system()) part.read_system_temperature(f);
}

void write_run_parameters(hid_t f, const RunParameters& p, const std::string& where) {
  auto g = hdf5::create_group(f, "/parameters/granfd/physics", where);
  hdf5::write_string_attribute(g.id(), "method", p.method, where);
  hdf5::write_string_attribute(g.id(), "thermostat", p.thermostat, where);
  const auto S = static_cast<hsize_t>(p.diameter.size());
  std::vector<double> alpha;
  for (const auto& row : p.alpha) alpha.insert(alpha.end(), row.begin(), row.end());
  std::vector<std::int32_t> coupled(p.coupled.begin(), p.coupled.end());
  hdf5::write_int_attribute(g.id(), "dimension", {p.dimension}, true, where);
  for (const auto& [name, value] : {std::pair{"number_density", p.number_density},
                                    {"packing_fraction", p.packing_fraction},
                                    {"xi0_squared", p.xi0_squared},
                                    {"zeta", p.zeta},
                                    {"bath_temperature", p.bath_temperature},
                                    {"bath_gamma", p.bath_gamma}})
    hdf5::write_double_attribute(g.id(), name, value, where);
  auto diameter =
      hdf5::write_fixed(g.id(), "diameter", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {S}, p.diameter.data(), where);
  hdf5::write_unit(diameter.id(), units::length, where);
  if (!p.count.empty()) {
    const std::vector<std::int64_t> count(p.count.begin(), p.count.end());
    hdf5::write_fixed(g.id(), "count", H5T_NATIVE_INT64, H5T_STD_I64LE, {S}, count.data(), where);
  }
  if (!p.mass.empty()) {
    auto species_mass = hdf5::write_fixed(g.id(), "mass", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {S}, p.mass.data(), where);
    hdf5::write_unit(species_mass.id(), units::mass, where);
  }
  hdf5::write_fixed(g.id(), "coupled", H5T_NATIVE_INT32, H5T_STD_I32LE, {S}, coupled.data(), where);
  std::vector<std::int32_t> test_particles(p.test_particles.begin(), p.test_particles.end());
  test_particles.resize(S, 0);
  hdf5::write_fixed(g.id(), "test_particles", H5T_NATIVE_INT32, H5T_STD_I32LE, {S}, test_particles.data(), where);
  hdf5::write_fixed(g.id(), "restitution", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {S, S}, alpha.data(), where);
}

}  // namespace granfd::detail
