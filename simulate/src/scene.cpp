#include "granfd/simulate/scene.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <toml.hpp>

#include "granfd/core/error.hpp"
#include "granfd/core/method_traits.hpp"
#include "granfd/core/memory_budget.hpp"
#include "granfd/formats/input_file.hpp"
#include "granfd/formats/toml_table.hpp"

namespace granfd {

namespace {

double ball_volume(int d, double radius) {
  return d == 2 ? std::numbers::pi * radius * radius : 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

// A duration that must be a whole number of time steps.
void require_multiple_of_dt(const TomlTable& t, const std::string& key, double value, double dt) {
  const double steps = value / dt;
  if (std::abs(steps - std::round(steps)) > 1e-9 * std::max(1.0, steps))
    throw t.error(key, "= " + number_text(value) + " is not a multiple of dt = " + number_text(dt));
  // A positive duration of no step (1e-300) would divide by zero steps in the run.
  if (value > 0 && std::round(steps) < 1)
    throw t.error(key, "= " + number_text(value) + " is shorter than one step (dt = " + number_text(dt) + ")");
}

}  // namespace

std::size_t Scene::n_particles() const {
  std::size_t n = 0;
  for (const auto& s : species) n += s.count;
  return n;
}
double Scene::volume() const { return std::pow(box, dimension); }
double Scene::number_density() const {
  std::size_t n = 0;
  for (const auto& s : species) n += s.test_particles ? 0 : s.count;
  return static_cast<double>(n) / volume();
}
double Scene::packing_fraction() const {
  double v = 0.0;
  for (const auto& s : species)
    if (!s.test_particles) v += static_cast<double>(s.count) * ball_volume(dimension, 0.5 * s.diameter);
  return v / volume();
}
const char* Scene::method_name() const { return name_of(method).data(); }
std::string Scene::thermostat_description() const {
  const auto& t = thermostat;
  std::string com = t.remove_com_velocity ? ", centre-of-mass velocity removed" : "";
  switch (t.kind) {
    case ThermostatKind::none:
      return "none";
    case ThermostatKind::white_noise:
      return "white noise, xi0^2 = " + number_text(t.xi0_squared) + ", zeta = " + number_text(t.zeta) + com;
    case ThermostatKind::heat_bath:
      return "heat bath, T_b = " + number_text(t.temperature) + ", gamma = " + number_text(t.gamma) + com;
  }
  return "";
}

namespace {

}  // namespace

namespace {

// [[species]]: name, count, mass, diameter, coupled, test_particles.
void parse_species(TomlTable& top, Scene& s, const std::string& name) {
  if (!top.has("species")) throw InputError(name + ": [[species]] is missing");
  const auto& list = top.get("species");
  if (!list.is_array() || list.as_array().empty())
    throw InputError(name + ": species must be an array of tables [[species]]");
  std::set<std::string> names;
  for (std::size_t k = 0; k < list.as_array().size(); ++k) {
    TomlTable t(list.as_array()[k], name, "species." + std::to_string(k));  // from 0, as --set counts
    SpeciesSpec sp;
    sp.name = t.string("name", std::nullopt);
    if (sp.name.empty() || sp.name.find_first_of(" -=,") != std::string::npos)
      throw t.error("name", "= \"" + sp.name + "\" must be non-empty without spaces, '-', '=' or ','");
    if (!names.insert(sp.name).second) throw t.error("name", "= \"" + sp.name + "\" is used twice");
    sp.count = static_cast<std::size_t>(t.integer("count", std::nullopt, 1, 100000000));
    sp.mass = t.number("mass", std::nullopt, 0.0, 1e12, true);
    sp.diameter = t.number("diameter", 1.0, 0.0, 1e6);
    sp.coupled = t.boolean("coupled", true);
    sp.test_particles = t.boolean("test_particles", false);
    t.refuse_unknown();
    s.species.push_back(sp);
  }
  if (std::all_of(s.species.begin(), s.species.end(), [](const SpeciesSpec& sp) { return sp.test_particles; }))
    throw InputError(name +
                     ": every species has test_particles = true: test particles need a species that is not, "
                     "to collide with");
}

// [restitution]: "A-B" keys, or "AB" when that concatenation is unambiguous; `all` fills the rest.
void parse_restitution(TomlTable& top, Scene& s, const std::string& name) {
  const std::size_t S = s.species.size();
  s.alpha.assign(S, std::vector<double>(S, -1.0));
  if (auto r = top.table("restitution")) {
    std::optional<double> all;
    if (r->has("all")) all = r->number("all", std::nullopt, 0.0, 1.0);
    std::map<std::string, std::pair<std::size_t, std::size_t>> keys;
    for (std::size_t a = 0; a < S; ++a)
      for (std::size_t b = 0; b < S; ++b) {
        keys[s.species[a].name + "-" + s.species[b].name] = {a, b};
        keys.emplace(s.species[a].name + s.species[b].name, std::pair{a, b});
      }
    for (const auto& [key, pair] : keys) {
      if (!r->has(key)) continue;
      const double value = r->number(key, std::nullopt, 0.0, 1.0);
      const auto [a, b] = pair;
      if (s.alpha[a][b] >= 0.0 && s.alpha[a][b] != value)
        throw r->error(key, "= " + number_text(value) + " contradicts the value already given for this pair");
      s.alpha[a][b] = s.alpha[b][a] = value;
    }
    for (std::size_t a = 0; a < S; ++a)
      for (std::size_t b = a; b < S; ++b)
        if (s.alpha[a][b] < 0.0) {
          if (!all) throw r->error(s.species[a].name + "-" + s.species[b].name, "is missing (or give all = α)");
          s.alpha[a][b] = s.alpha[b][a] = *all;
        }
    r->refuse_unknown();
  } else {
    throw InputError(name + ": [restitution] is missing");
  }
}

// [box]: exactly one of side, packing_fraction, number_density; the cells of dsmc-cells.
void parse_box(TomlTable& top, Scene& s, const std::string& name) {
  auto box = top.table("box");
  if (!box) throw InputError(name + ": [box] is missing");
  const int given = static_cast<int>(box->has("side")) + static_cast<int>(box->has("packing_fraction")) +
                    static_cast<int>(box->has("number_density"));
  if (given != 1) throw InputError(name + ": [box] needs exactly one of side, packing_fraction, number_density");
  // The state of every particle must fit the memory budget: checked here, not met by "out of
  // memory" mid-run (20 species of 10⁸ passed --check). About 256 bytes a particle: its state, the
  // engine's record and cells, and a frame of output buffers.
  double all = 0.0;
  for (const auto& sp : s.species) all += static_cast<double>(sp.count);
  if (constexpr double per_particle = 256.0; all * per_particle > static_cast<double>(memory_budget()))
    throw InputError(name + ": [[species]] counts add up to " + short_number(all) + " particles, about " +
                     byte_text(all * per_particle) + " of state, over the memory budget of " +
                     byte_text(static_cast<double>(memory_budget())) + " (--max-memory)");
  // The density and φ are those of the particles that act: test particles are at infinite dilution.
  double N = 0.0, particle_volume = 0.0;
  for (const auto& sp : s.species)
    if (!sp.test_particles) {
      N += static_cast<double>(sp.count);
      particle_volume += static_cast<double>(sp.count) * ball_volume(s.dimension, 0.5 * sp.diameter);
    }
  if (box->has("side")) {
    s.box = box->number("side", std::nullopt, 0.0, 1e9, true);
  } else if (box->has("number_density")) {
    const double n = box->number("number_density", std::nullopt, 0.0, 1e6, true);
    s.box = std::pow(N / n, 1.0 / s.dimension);
  } else {
    const double phi_max = traits_of(s.method).max_packing_fraction;
    const double phi = box->number("packing_fraction", std::nullopt, 0.0, phi_max, true);  // given: exact limit
    if (particle_volume == 0.0) throw box->error("packing_fraction", "needs species with non-zero diameter");
    s.box = std::pow(particle_volume / phi, 1.0 / s.dimension);
  }
  // A density or φ that is positive but tiny (5e-324) makes a box the engines cannot grid.
  if (!(s.box <= 1e9))
    throw box->error(box->has("number_density") ? "number_density" : "packing_fraction",
                     "makes a box side of " + number_text(s.box) + " (at most 1e9, as for side)");
  if (box->has("cell_size") && !traits_of(s.method).has_cells)
    throw box->error("cell_size", "is for dsmc-cells only (method " + std::string(s.method_name()) + " has no cells)");
  s.cell_size = box->number("cell_size", 0.0, 0.0, s.box);
  if (s.cell_size > 0) {
    // Cells that hold on average under 1/8 of a particle collide almost nowhere.
    const double cells = std::pow(s.box / s.cell_size, s.dimension);
    if (cells > 8.0 * N)
      throw box->error("cell_size", "= " + number_text(s.cell_size) + " makes " + short_number(cells) + " cells for " +
                                        std::to_string(s.n_particles()) + " particles (at most 8 cells per particle)");
  }
  if (box->has("avoid_repeat_collisions") && !traits_of(s.method).has_cells)
    throw box->error("avoid_repeat_collisions", "is for dsmc-cells only (method " + std::string(s.method_name()) +
                                                    " has no cells)");
  s.avoid_repeat_collisions = box->boolean("avoid_repeat_collisions", false);
  box->refuse_unknown();
  // The limits with a relative tolerance of 1e-12: φ = 0.5 given is 0.5 after L = (V/φ)^{1/d}.
  const MethodTraits& traits = traits_of(s.method);
  const double phi_limit = traits.max_packing_fraction;
  if (s.packing_fraction() > phi_limit * (1 + 1e-12))
    throw InputError(name + ": [box] packing fraction " + number_text(s.packing_fraction()) + " is above " +
                     number_text(phi_limit) + " for " + std::string(s.method_name()) +
                     std::string(traits.packing_reason));
}

// [thermostat]: white noise, heat bath or none.
void parse_thermostat(TomlTable& top, Scene& s, const std::string& name) {
  std::vector<std::string> thermostat_choices;
  for (const auto& [kind, label] : thermostat_names) thermostat_choices.emplace_back(label);
  auto th = top.table("thermostat");
  if (!th) throw InputError(name + ": [thermostat] is missing");
  s.thermostat.kind = *kind_named(th->string("kind", std::nullopt, thermostat_choices), thermostat_names);
  if (s.thermostat.kind == ThermostatKind::white_noise) {
    s.thermostat.xi0_squared = th->number("xi0_squared", std::nullopt, 0.0, 1e12, true);
    s.thermostat.zeta = th->number("zeta", 0.0, 0.0, 1e12);
  } else if (s.thermostat.kind == ThermostatKind::heat_bath) {
    s.thermostat.temperature = th->number("temperature", std::nullopt, 0.0, 1e12, true);
    s.thermostat.gamma = th->number("gamma", std::nullopt, 0.0, 1e12, true);
  }
  // Pure white noise makes the total momentum random-walk; removing it is the default there.
  const bool pure_noise = s.thermostat.kind == ThermostatKind::white_noise && s.thermostat.zeta == 0.0;
  s.thermostat.remove_com_velocity = th->boolean("remove_com_velocity", pure_noise);
  th->refuse_unknown();
}

// [time]: dt, equilibration, production.
void parse_time(TomlTable& top, Scene& s, const std::string& name) {
  auto time = top.table("time");
  if (!time) throw InputError(name + ": [time] is missing");
  s.dt = time->number("dt", std::nullopt, 0.0, 1e6, true);
  s.equilibration = time->number("equilibration", 0.0, 0.0, 1e12);
  s.production = time->number("production", std::nullopt, 0.0, 1e12, true);
  require_multiple_of_dt(*time, "equilibration", s.equilibration, s.dt);
  require_multiple_of_dt(*time, "production", s.production, s.dt);
  if ((s.equilibration + s.production) / s.dt > 1e15)
    throw time->error("dt", "= " + number_text(s.dt) + " makes " +
                                short_number((s.equilibration + s.production) / s.dt) + " steps (at most 10^15)");
  time->refuse_unknown();
}

// [output]: frame and observables intervals, compression, the species written.
void parse_output(TomlTable& top, Scene& s) {
  if (auto out = top.table("output")) {
    s.output_interval = out->number("interval", s.dt, s.dt, s.production);
    s.observables_interval = out->number("observables_interval", s.output_interval, s.dt, s.production);
    require_multiple_of_dt(*out, "interval", s.output_interval, s.dt);
    require_multiple_of_dt(*out, "observables_interval", s.observables_interval, s.dt);
    const std::string compression = out->string("compression", "none", {"none", "deflate"});
    const double level = out->number("compression_level", 1.0, 1.0, 9.0);
    if (level != std::round(level)) throw out->error("compression_level", "= " + number_text(level) + " is not an integer");
    if (compression == "none" && out->has("compression_level"))
      throw out->error("compression_level", "is set but compression is \"none\"");
    s.deflate = compression == "deflate" ? static_cast<int>(level) : 0;
    if (out->has("particles")) {
      const auto& written = out->get("particles");
      if (!written.is_array() || written.as_array().empty())
        throw out->error("particles", "must be a non-empty array of species names");
      std::vector<bool> chosen(s.species.size(), false);
      for (const auto& item : written.as_array()) {
        const std::string label = item.is_string() ? std::string(item.as_string()) : toml::format(item);
        std::size_t k = 0;
        while (k < s.species.size() && s.species[k].name != label) ++k;
        if (k == s.species.size()) throw out->error("particles", "names \"" + label + "\", which is not a species");
        if (chosen[k]) throw out->error("particles", "names \"" + label + "\" twice");
        chosen[k] = true;
      }
      for (std::size_t k = 0; k < chosen.size(); ++k)
        if (chosen[k]) s.written_species.push_back(k);
      if (s.written_species.size() == s.species.size()) s.written_species.clear();  // all of them
    }
    out->refuse_unknown();
  } else {
    s.output_interval = s.observables_interval = std::max(s.dt, s.production / 1000.0);
    s.output_interval = s.observables_interval = s.dt * std::round(s.output_interval / s.dt);
  }
}

// measurements = [...]: what the run writes fields for.
void parse_measurements(TomlTable& top, Scene& s, const std::string& name) {
  if (top.has("measurements")) {
    const auto& m = top.get("measurements");
    if (!m.is_array()) throw InputError(name + ": measurements must be an array of strings");
    for (const auto& item : m.as_array()) {
      const std::string w = item.is_string() ? std::string(item.as_string()) : toml::format(item);
      if (w == "temperature")
        s.measurements.temperature = true;
      else if (w == "msd")
        s.measurements.msd = true;
      else if (w == "mobility")
        s.measurements.mobility = true;
      else if (w == "response")
        s.measurements.response = true;
      else if (w == "zero-field-mobility")
        s.measurements.zero_field_mobility = true;
      else
        throw InputError(name + ": measurements has \"" + w +
                         "\", not one of temperature, msd, mobility, zero-field-mobility, response");
    }
  } else {
    s.measurements.temperature = true;
  }
}

// [perturbation.drag] and [perturbation.kick].
void parse_perturbations(TomlTable& top, Scene& s) {
  const std::size_t S = s.species.size();
  if (auto p = top.table("perturbation")) {
    if (auto d = p->table("drag")) {
      s.drag.enabled = true;
      s.drag.amplitude = d->number("amplitude", std::nullopt, 0.0, 1e6, true);
      s.drag.segment = d->number("segment", 0.0, 0.0, s.production);
      if (s.drag.segment > 0.0) require_multiple_of_dt(*d, "segment", s.drag.segment, s.dt);
      if (!d->has("tagged")) throw d->error("tagged", "is missing (a count per species, or one count for all)");
      const auto& tagged = d->get("tagged");
      if (tagged.is_integer()) {
        if (tagged.as_integer() < 0) throw d->error("tagged", "= " + toml::format(tagged) + " is not a count");
        s.drag.tagged.assign(S, static_cast<std::size_t>(tagged.as_integer()));
      } else if (tagged.is_array() && tagged.as_array().size() == S) {
        for (const auto& x : tagged.as_array()) {
          if (!x.is_integer() || x.as_integer() < 0)
            throw d->error("tagged", "holds " + toml::format(x) + ", not a count");
          s.drag.tagged.push_back(static_cast<std::size_t>(x.as_integer()));
        }
      } else {
        throw d->error("tagged", "= " + toml::format(tagged) + " is neither a count nor one count per species");
      }
      std::size_t any = 0;
      for (const auto n : s.drag.tagged) any += n;
      if (any == 0) throw d->error("tagged", "tags no particle: a drag needs at least one");
      for (std::size_t k = 0; k < S; ++k)
        if (s.drag.tagged[k] > s.species[k].count)
          throw d->error("tagged", "asks " + std::to_string(s.drag.tagged[k]) + " particles of species " +
                                       s.species[k].name + ", which has " + std::to_string(s.species[k].count));
      d->refuse_unknown();
    }
    if (auto k = p->table("kick")) {
      s.kick.enabled = true;
      s.kick.amplitude = k->number("amplitude", std::nullopt, 0.0, 1e6, true);
      s.kick.mode = static_cast<int>(k->integer("mode", 1, 1, 1000000));
      s.kick.interval = k->number("interval", std::nullopt, s.dt, s.production);
      require_multiple_of_dt(*k, "interval", s.kick.interval, s.dt);
      k->refuse_unknown();
    }
    p->refuse_unknown();
  }
}

// [edmd]: the TC model, the collapse guard, the overlap checks.
void parse_edmd(TomlTable& top, Scene& s, const std::string& name) {
  if (auto md = top.table("edmd")) {
    if (s.method != Method::edmd)
      throw InputError(name + ": [edmd] is given but method is \"" + s.method_name() + "\"");
    s.edmd.tc = md->number("tc", 0.0, 0.0, 1e6);
    s.edmd.max_collision_rate = md->number("max_collision_rate", 0.0, 0.0, 1e18);
    s.edmd.check_interval = md->number("check_interval", 0.0, 0.0, 1e12);
    md->refuse_unknown();
  }
}

// What the sections imply together: a measurement needs its perturbation, and so on.
void check_consistency(const Scene& s, const std::string& name) {
  if (!traits_of(s.method).point_particles)
    for (const auto& sp : s.species) {
      if (!(sp.diameter > 0.0))
        throw InputError(name + ": species " + sp.name + " has diameter 0, which " + s.method_name() + " cannot simulate");
      if (sp.test_particles)
        throw InputError(name + ": species " + sp.name +
                         " has test_particles = true, which " + s.method_name() +
                         " cannot simulate (its contacts are geometric: use "
                         "dsmc-homogeneous or dsmc-cells)");
    }
  if (s.measurements.mobility && !s.drag.enabled)
    throw InputError(name + ": measurements has \"mobility\" but [perturbation.drag] is missing");
  if (s.measurements.zero_field_mobility) {
    bool driven = false;
    for (const auto& sp : s.species) driven = driven || sp.coupled;
    if (s.thermostat.kind == ThermostatKind::none || !driven)
      throw InputError(name +
                       ": measurements has \"zero-field-mobility\", which weighs the thermostat's noise, but no "
                       "species is coupled to a thermostat");
  }
  if (s.measurements.response && !s.kick.enabled)
    throw InputError(name + ": measurements has \"response\" but [perturbation.kick] is missing");
  if (!s.written_species.empty()) {
    std::vector<bool> written(s.species.size(), false);
    for (auto k : s.written_species) written[k] = true;
    if (s.kick.enabled)
      throw InputError(name + ": [output] particles writes part of the system, and the kicks' response needs every "
                              "particle (write them all, or drop [perturbation.kick])");
    for (std::size_t k = 0; s.drag.enabled && k < s.species.size(); ++k)
      if (!written[k] && s.drag.tagged[k] > 0)
        throw InputError(name + ": [perturbation.drag] tags " + std::to_string(s.drag.tagged[k]) +
                         " particles of species " + s.species[k].name +
                         ", which [output] particles does not write (tag 0 of it, or write it)");
  }
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& name) {
  const toml::value root = parse_toml_text(text, name);
  Scene s;
  s.text = text;
  TomlTable top(root, name, "");
  std::vector<std::string> method_choices;
  for (const auto& [kind, label] : method_names) method_choices.emplace_back(label);
  s.method = *kind_named(top.string("method", std::nullopt, method_choices), method_names);
  s.dimension = static_cast<int>(top.integer("dimension", 2, 2, traits_of(s.method).max_dimension));
  s.seed = static_cast<std::uint64_t>(top.integer("seed", std::nullopt, 0, INT64_MAX));
  s.realizations = static_cast<std::size_t>(top.integer("realizations", 1, 1, 1000000));
  s.initial_temperature = top.number("initial_temperature", 1.0, 0.0, 1e12, true);
  if (top.has("initial_state")) {
    s.initial_state = top.string("initial_state", std::nullopt);
    // Relative to the scene file's folder.
    if (s.initial_state.is_relative() && name.find('/') != std::string::npos)
      s.initial_state = std::filesystem::path(name).parent_path() / s.initial_state;
  }

  parse_species(top, s, name);
  parse_restitution(top, s, name);
  parse_box(top, s, name);
  parse_thermostat(top, s, name);
  parse_time(top, s, name);
  parse_output(top, s);
  parse_measurements(top, s, name);
  parse_perturbations(top, s);
  parse_edmd(top, s, name);
  check_consistency(s, name);
  top.refuse_unknown();
  return s;
}

namespace {

// One "dotted.key=value" onto the parsed scene: tables by name (created when missing), arrays of
// tables ([[species]]) by index.
void apply_override(toml::value& root, const std::string& assignment, const std::string& name) {
  const auto eq = assignment.find('=');
  const std::string usage = "--set '" + assignment + "' is not KEY=VALUE (e.g. time.dt=0.1, species.1.mass=5.0)";
  if (eq == std::string::npos || eq == 0 || eq + 1 == assignment.size()) throw InputError(usage);
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  toml::value value;
  try {
    std::istringstream in("v = " + text);
    value = toml::find(toml::parse(in, "--set"), "v");
  } catch (const std::exception&) {
    throw InputError("--set " + key + ": '" + text + "' is not a TOML value (strings need quotes: name=\"A\")");
  }
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  toml::value* at = &root;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::string& part = parts[k];
    if (part.empty()) throw InputError(usage);
    const bool last = k + 1 == parts.size();
    if (at->is_array()) {
      std::size_t index = 0;
      const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), index);
      if (ec != std::errc() || ptr != part.data() + part.size() || index >= at->as_array().size())
        throw InputError("--set " + key + ": '" + part + "' is not an index of the " +
                         std::to_string(at->as_array().size()) + " entries there in " + name);
      at = &at->as_array()[index];
    } else if (at->is_table()) {
      auto& table = at->as_table();
      if (!last && table.find(part) == table.end()) table[part] = toml::table{};
      at = &table[part];
    } else {
      throw InputError("--set " + key + ": " + part + " is inside a value, not a table, in " + name);
    }
    if (last) *at = value;
  }
}

}  // namespace

Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  if (const auto why = not_a_regular_file(path); !why.empty()) throw InputError(why);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the scene file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (!overrides.empty()) {
    toml::value root = parse_toml_text(text, path.string());
    std::string header = "# " + path.filename().string() + " with";
    for (const auto& o : overrides) {
      apply_override(root, o, path.string());
      header += " --set " + o;
    }
    text = header + "\n" + toml::format(root);
  }
  Scene s = parse_scene(text, path.string());
  s.source = path;
  return s;
}

FieldSet fields_needed(const Measurements& m) {
  FieldSet f;
  if (m.temperature) f |= Field::velocity;
  if (m.msd || m.mobility) f |= Field::position | Field::image;
  if (m.response) f |= Field::position | Field::velocity;
  if (m.zero_field_mobility) f |= Field::position | Field::image | Field::malliavin_weight;
  return f.empty() ? FieldSet(Field::velocity) : f;
}

bool positions_needed(const Scene& scene) {
  return scene.method != Method::dsmc_homogeneous || fields_needed(scene.measurements).contains(Field::position) ||
         scene.kick.enabled;
}

}  // namespace granfd
