// The ensemble as an archive (record mode: what a partial analysis keeps) and back (replay mode:
// an ensemble of partials, whose files are known by what the analyses took from them).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "granfd/analyze/ensemble.hpp"
#include "granfd/core/error.hpp"
#include "granfd/version.hpp"
#include "products.hpp"

namespace granfd {

namespace {

constexpr double schema_version = 1;
constexpr std::array<Field, 4> every_field = {Field::position, Field::image, Field::velocity, Field::malliavin_weight};

std::vector<double> numbers_of(const std::vector<std::size_t>& v) { return {v.begin(), v.end()}; }

// The options the products depend on, as text: partials merge only when theirs are equal.
std::string product_options(const AnalysisOptions& o) {
  std::ostringstream t;
  t.precision(17);
  auto opt = [&](const char* name, const std::optional<double>& x) {
    t << name << " = ";
    if (x)
      t << *x;
    else
      t << "none";
    t << '\n';
  };
  opt("window_begin", o.window_begin), opt("window_end", o.window_end), opt("max_lag", o.max_lag);
  opt("fit_begin", o.fit_begin), opt("fit_end", o.fit_end), opt("dt", o.reader.dt);
  t << "direct = " << o.direct << "\nunwrap = " << static_cast<int>(o.unwrap)
    << "\nmobility = " << static_cast<int>(o.mobility) << "\ncontrol_variate = " << o.response_control_variate
    << "\nformat = " << static_cast<int>(o.reader.format) << "\ngroup = " << o.reader.particle_group << '\n';
  for (const auto& [label, m] : o.reader.masses) t << "mass " << label << " = " << m << '\n';
  for (const auto& [from, to] : o.reader.species_map) t << "species " << from << " = " << to << '\n';
  return t.str();
}

void put_optional(Archive& a, const std::string& key, const std::optional<double>& x) {
  if (x) a.numbers[key] = {*x};
}
std::optional<double> get_optional(const Archive& a, const std::string& key, const std::string& where) {
  if (!a.has(key)) return std::nullopt;
  return a.number(key, where);
}

void put_physics(Archive& a, const std::string& key, const RunParameters& p) {
  a.texts[key + "/method"] = p.method, a.texts[key + "/thermostat"] = p.thermostat;
  a.numbers[key + "/scalars"] = {static_cast<double>(p.dimension), p.number_density, p.packing_fraction,
                                 p.xi0_squared, p.zeta, p.bath_temperature, p.bath_gamma};
  a.numbers[key + "/diameter"] = p.diameter;
  a.numbers[key + "/count"] = numbers_of(p.count);
  a.numbers[key + "/mass"] = p.mass;
  a.numbers[key + "/coupled"] = {p.coupled.begin(), p.coupled.end()};
  a.numbers[key + "/test_particles"] = {p.test_particles.begin(), p.test_particles.end()};
  std::vector<double> alpha;
  for (const auto& row : p.alpha) alpha.insert(alpha.end(), row.begin(), row.end());
  a.numbers[key + "/restitution"] = alpha;
}

RunParameters get_physics(const Archive& a, const std::string& key, const std::string& where) {
  RunParameters p;
  p.method = a.text(key + "/method", where), p.thermostat = a.text(key + "/thermostat", where);
  const auto& s = a.number_array(key + "/scalars", where);
  if (s.size() != 7) throw FormatError(where + ": " + key + "/scalars has " + std::to_string(s.size()) + " values");
  p.dimension = static_cast<int>(s[0]), p.number_density = s[1], p.packing_fraction = s[2], p.xi0_squared = s[3];
  p.zeta = s[4], p.bath_temperature = s[5], p.bath_gamma = s[6];
  p.diameter = a.number_array(key + "/diameter", where);
  for (double c : a.number_array(key + "/count", where)) p.count.push_back(static_cast<std::size_t>(c));
  p.mass = a.number_array(key + "/mass", where);
  for (double c : a.number_array(key + "/coupled", where)) p.coupled.push_back(static_cast<int>(c));
  for (double c : a.number_array(key + "/test_particles", where)) p.test_particles.push_back(static_cast<int>(c));
  const auto& alpha = a.number_array(key + "/restitution", where);
  const std::size_t S = p.diameter.size();
  if (alpha.size() != S * S) throw FormatError(where + ": " + key + "/restitution is not S × S");
  if (p.test_particles.size() != S) throw FormatError(where + ": " + key + "/test_particles is not one per species");
  for (std::size_t r = 0; r < S; ++r)
    p.alpha.emplace_back(alpha.begin() + static_cast<std::ptrdiff_t>(r * S),
                         alpha.begin() + static_cast<std::ptrdiff_t>((r + 1) * S));
  return p;
}

// A file known only by what a partial analysis kept: its info, no frames.
class ArchivedFile final : public TrajectoryReader {
 public:
  explicit ArchivedFile(TrajectoryInfo info) { m_info = std::move(info); }

 private:
  using TrajectoryReader::read_frames;
  void read_frames(std::size_t, std::size_t, FieldSet, FrameBlock&) override {
    throw StateError(m_info.path.string() + ": known from a partial analysis only; its frames are not at hand");
  }
};

}  // namespace

std::string Ensemble::product_key(std::size_t k, const std::string& name) {
  char index[16];
  std::snprintf(index, sizeof index, "%06zu", k);
  return std::string("file/") + index + "/" + name;
}

std::string Ensemble::product_source(std::size_t k) const {
  return m_sources.empty() ? info(k).path.string() : m_sources.at(k);
}

Archive Ensemble::partial_archive() const {
  if (m_mode != ProductMode::record) throw StateError("partial_archive: the ensemble does not record its products");
  Archive a = m_products;
  a.numbers["schema_version"] = {schema_version};
  a.texts["granfd_version"] = code_version;
  a.texts["options/text"] = product_options(m_options);
  put_optional(a, "options/fit_begin", m_options.fit_begin);
  put_optional(a, "options/fit_end", m_options.fit_end);
  put_optional(a, "options/max_lag", m_options.max_lag);
  a.numbers["options/direct"] = {m_options.direct ? 1.0 : 0.0};
  a.numbers["options/mobility"] = {static_cast<double>(m_options.mobility)};
  a.numbers["options/control_variate"] = {m_options.response_control_variate ? 1.0 : 0.0};
  detail::put_lines(a, "ensemble/species_names", m_names);
  a.numbers["ensemble/dimension"] = {static_cast<double>(m_dimension)};
  a.numbers["ensemble/counts"] = numbers_of(m_counts);
  a.numbers["ensemble/system_counts"] = numbers_of(m_system_counts);
  a.numbers["ensemble/masses"] = m_masses;
  a.numbers["files"] = {static_cast<double>(size())};
  for (std::size_t k = 0; k < size(); ++k) {
    const auto& info = this->info(k);
    const auto [first, last] = m_frames[k];
    auto key = [k](const std::string& name) { return product_key(k, "info/" + name); };
    a.texts[key("path")] = info.path.string();
    a.texts[key("creator")] = info.creator;
    a.texts[key("run_id")] = info.run_id;
    a.texts[key("digest")] = m_digests.at(k);
    std::vector<double> fields;
    for (Field f : every_field) fields.push_back(info.fields.contains(f) ? 1.0 : 0.0);
    a.numbers[key("fields")] = fields;
    a.numbers[key("n_particles")] = {static_cast<double>(info.n_particles)};
    a.numbers[key("box/edges")] = info.box.edges;
    a.numbers[key("box/periodic")] = {info.box.periodic.begin(), info.box.periodic.end()};
    a.numbers[key("time")] = {info.time.begin() + static_cast<std::ptrdiff_t>(first),
                              info.time.begin() + static_cast<std::ptrdiff_t>(last)};
    detail::put_lines(a, key("notes"), m_file_notes.at(k));
    if (info.physics) put_physics(a, key("physics"), *info.physics);
  }
  return a;
}

namespace {

// A partial is checked like a trajectory before anything in it is used: no infinity anywhere;
// its description of the files (counts, options, times, boxes) finite — a mass may be NaN
// (unknown) — while a product may hold NaN for "no value" (a block of origins with no pair: a
// single tracer's MSD); each count a whole number in its range, "files" equal to the files it
// holds, times increasing, box edges positive. Refusals name the partial and the key (exit 3).
void validate_partial(const Archive& a, const std::string& w) {
  for (const auto& [key, values] : a.numbers) {
    const bool mass = key.ends_with("masses") || key.ends_with("/mass");
    const bool product = key.starts_with("file/") && key.find("/info/") == std::string::npos;
    for (double x : values)
      if (std::isinf(x) || (std::isnan(x) && !mass && !product))
        throw FormatError(w + ": " + key + " holds " + number_text(x) + " (must be finite)");
  }
  const auto whole = [&](const std::string& key, double lo, double hi) {
    for (double x : a.number_array(key, w))
      if (x != std::floor(x) || x < lo || x > hi)
        throw FormatError(w + ": " + key + " = " + number_text(x) + " is not a whole number in [" + number_text(lo) +
                          ", " + number_text(hi) + "]");
  };
  whole("files", 1, 1e6);
  whole("ensemble/dimension", 1, 3);
  whole("ensemble/counts", 0, 1e12);
  whole("ensemble/system_counts", 0, 1e12);
  whole("options/mobility", 0, static_cast<double>(MobilityMethod::zero_field));
  const auto n = static_cast<std::size_t>(a.number("files", w));
  std::set<std::string> held;  // the files' prefixes "file/000003/"
  const auto hold = [&](const std::string& key) {
    if (key.starts_with("file/")) held.insert(key.substr(0, key.find('/', 5) + 1));
  };
  for (const auto& entry : a.numbers) hold(entry.first);
  for (const auto& entry : a.texts) hold(entry.first);
  if (held.size() != n)
    throw FormatError(w + ": files = " + std::to_string(n) + ", but it holds " + std::to_string(held.size()) +
                      " files' products");
  for (std::size_t k = 0; k < n; ++k) {
    const std::string file = Ensemble::product_key(k, "");
    if (!held.count(file)) throw FormatError(w + ": files = " + std::to_string(n) + ", but it holds no " + file);
    whole(file + "info/n_particles", 1, 1e12);
    const auto& time = a.number_array(file + "info/time", w);
    for (std::size_t t = 1; t < time.size(); ++t)
      if (!(time[t] > time[t - 1]))
        throw FormatError(w + ": " + file + "info/time is not increasing at frame " + std::to_string(t) + " (" +
                          number_text(time[t - 1]) + ", then " + number_text(time[t]) + ")");
    for (double edge : a.number_array(file + "info/box/edges", w))
      if (!(edge > 0))
        throw FormatError(w + ": " + file + "info/box/edges holds " + number_text(edge) + " (must be positive)");
  }
}

}  // namespace

Ensemble::Ensemble(const std::vector<Archive>& partials, const std::vector<std::string>& where)
    : m_mode(ProductMode::replay) {
  if (partials.empty()) throw InputError("merge: no partial");
  const Archive& head = partials.front();
  const std::string& first = where.front();
  m_names = detail::get_lines(head, "ensemble/species_names", first);
  m_dimension = static_cast<int>(head.number("ensemble/dimension", first));
  for (double c : head.number_array("ensemble/counts", first)) m_counts.push_back(static_cast<std::size_t>(c));
  for (double c : head.number_array("ensemble/system_counts", first))
    m_system_counts.push_back(static_cast<std::size_t>(c));
  m_masses = head.number_array("ensemble/masses", first);
  m_options.fit_begin = get_optional(head, "options/fit_begin", first);
  m_options.fit_end = get_optional(head, "options/fit_end", first);
  m_options.max_lag = get_optional(head, "options/max_lag", first);
  m_options.direct = head.number("options/direct", first) != 0;
  m_options.mobility = static_cast<MobilityMethod>(static_cast<int>(head.number("options/mobility", first)));
  m_options.response_control_variate = head.number("options/control_variate", first) != 0;
  const std::string options = head.text("options/text", first);
  std::size_t file = 0;
  for (std::size_t p = 0; p < partials.size(); ++p) {
    const Archive& a = partials[p];
    const std::string& w = where[p];
    validate_partial(a, w);
    if (a.number("schema_version", w) != schema_version)
      throw FormatError(w + ": a partial of schema " + number_text(a.number("schema_version", w)) + ", this granfd reads " +
                        number_text(schema_version));
    if (a.text("options/text", w) != options)
      throw InputError(w + ": its analysis options differ from " + first + "'s (" + a.text("options/text", w) + " against " +
                       options + "): partials merge only when made with the same options");
    if (detail::get_lines(a, "ensemble/species_names", w) != m_names ||
        a.number_array("ensemble/counts", w) != numbers_of(m_counts) ||
        a.number_array("ensemble/system_counts", w) != numbers_of(m_system_counts) ||
        static_cast<int>(a.number("ensemble/dimension", w)) != m_dimension)
      throw FormatError(w + ": its species, counts or dimension differ from " + first + "'s; not one ensemble");
    const auto& masses = a.number_array("ensemble/masses", w);
    if (masses.size() != m_masses.size()) throw FormatError(w + ": ensemble/masses is not one mass per species");
    for (std::size_t s = 0; s < m_masses.size(); ++s)
      if (!(std::isnan(masses[s]) && std::isnan(m_masses[s])) && masses[s] != m_masses[s])
        throw FormatError(w + ": species " + m_names[s] + " has mass " + number_text(masses[s]) + ", " + first + " " +
                          number_text(m_masses[s]));
    for (const auto& [key, why] : a.texts)  // the first partial to skip an observable says why
      if (key.starts_with("skipped/") && !m_products.texts.count(key)) m_products.texts[key] = why;
    const auto n = static_cast<std::size_t>(a.number("files", w));
    for (std::size_t k = 0; k < n; ++k, ++file) {
      const Archive own = a.under(product_key(k, ""));
      m_products.add(own, product_key(file, ""));
      TrajectoryInfo info;
      info.path = own.text("info/path", w);
      info.format = "partial analysis (" + w + ")";
      info.creator = own.text("info/creator", w);
      info.run_id = own.text("info/run_id", w);
      info.n_particles = static_cast<std::size_t>(own.number("info/n_particles", w));
      info.dimension = m_dimension;
      info.species_names = m_names;
      const auto& fields = own.number_array("info/fields", w);
      for (std::size_t f = 0; f < every_field.size() && f < fields.size(); ++f)
        if (fields[f] != 0) info.fields |= every_field[f];
      info.box.dimension = m_dimension;
      info.box.edges = own.number_array("info/box/edges", w);
      for (double x : own.number_array("info/box/periodic", w)) info.box.periodic.push_back(x != 0);
      info.time = own.number_array("info/time", w);
      info.n_frames = info.time.size();
      if (own.has("info/physics/method")) info.physics = get_physics(own, "info/physics", w);
      m_file_notes.push_back(detail::get_lines(own, "info/notes", w));
      m_notes.insert(m_notes.end(), m_file_notes.back().begin(), m_file_notes.back().end());
      const std::string digest = own.text("info/digest", w);
      for (std::size_t j = 0; j < m_readers.size(); ++j) {
        const auto& other = m_readers[j]->info();
        const std::string both = info.path.string() + " and " + other.path.string();
        if ((!info.run_id.empty() && info.run_id == other.run_id) || digest == m_digests[j])
          throw FormatError(both + " (in the partials) are the same realization: one realization twice is not an "
                                   "ensemble");
      }
      m_digests.push_back(digest);
      m_sources.push_back(w + ", its file " + std::to_string(k) + " (" + info.path.string() + "), file " +
                          std::to_string(file) + " of the merge");
      if (info.n_frames < 2) throw FormatError(w + ": " + info.path.string() + " has fewer than 2 frames in the window");
      m_frames.emplace_back(0, info.n_frames);
      m_readers.push_back(std::make_unique<ArchivedFile>(std::move(info)));
    }
  }
  if (m_readers.size() < 2)
    throw InputError(first + ": the partials hold " + std::to_string(m_readers.size()) +
                     " file: an ensemble needs two or more (analyze one file directly: its error bars come from "
                     "blocks of its origins)");
  compute_spacing();
  compute_fractions();
}

}  // namespace granfd
