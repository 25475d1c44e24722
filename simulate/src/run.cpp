#include "granfd/simulate/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "granfd/core/error.hpp"
#include "granfd/formats/h5md_writer.hpp"
#include "granfd/formats/units.hpp"
#include "granfd/core/peculiar_temperature.hpp"
#include "granfd/core/species_temperature.hpp"
#include "granfd/simulate/driving.hpp"
#include "granfd/simulate/engines.hpp"
#include "granfd/simulate/protocol.hpp"
#include "granfd/simulate/random.hpp"

namespace granfd {


namespace {

// The run's parameters as the file stores them (/parameters/granfd/physics).
RunParameters run_parameters(const Scene& scene) {
  RunParameters physics;
  physics.method = scene.method_name();
  physics.dimension = scene.dimension;
  physics.number_density = scene.number_density();
  physics.packing_fraction = scene.packing_fraction();
  for (const auto& sp : scene.species)
    physics.diameter.push_back(sp.diameter), physics.coupled.push_back(sp.coupled ? 1 : 0),
        physics.test_particles.push_back(sp.test_particles ? 1 : 0), physics.count.push_back(sp.count),
        physics.mass.push_back(sp.mass);
  physics.alpha = scene.alpha;
  physics.thermostat = std::string(name_of(scene.thermostat.kind));
  physics.xi0_squared = scene.thermostat.xi0_squared;
  physics.zeta = scene.thermostat.zeta;
  physics.bath_temperature = scene.thermostat.temperature;
  physics.bath_gamma = scene.thermostat.gamma;
  return physics;
}

// The frames a production run writes: one at its start and one every output interval.
std::size_t planned_frames(const Scene& scene) {
  return static_cast<std::size_t>(steps_of(scene.production, scene.dt) / steps_of(scene.output_interval, scene.dt)) +
         1;
}

// What the writer writes: the particles (all, or the [output] particles' species, which are
// contiguous), the fields the measurements need, the observables, the provenance, the drag's
// tagged particles and whether kicks come.
H5mdWriterConfig writer_config(const Scene& scene, const ParticleState& state, std::size_t realization,
                               const DragProtocol& drag, const KickProtocol& kicks) {
  const std::size_t S = scene.species.size(), P = S * (S + 1) / 2;
  const auto d = static_cast<std::size_t>(scene.dimension);
  H5mdWriterConfig config;
  config.dimension = scene.dimension;
  config.box_edges.assign(d, scene.box);
  for (const auto& sp : scene.species) config.species_names.push_back(sp.name);
  if (scene.written_species.empty()) {
    config.n_particles = state.n;
    config.species = state.species;
    config.mass = state.mass;
  } else {
    config.system_particles = state.n;
    for (auto s : scene.written_species)
      for (std::size_t i = state.species_begin[s]; i < state.species_begin[s + 1]; ++i) {
        config.selection.push_back(i);
        config.species.push_back(state.species[i]);
        config.mass.push_back(state.mass[i]);
      }
    config.n_particles = config.selection.size();
  }
  config.fields = fields_needed(scene.measurements);
  config.deflate = scene.deflate;
  config.observables = {{"kinetic_energy", S, units::energy},
                        {"temperature", S, units::energy},
                        {"collisions", P, ""},
                        {"energy_balance", 2, units::energy}};
  config.scene_text = scene.text;
  config.seed = scene.seed;
  config.realization = realization;
  config.method = scene.method_name();
  config.thermostat = scene.thermostat_description();
  config.author = "granfd simulate";
  config.physics = run_parameters(scene);
  if (drag.enabled()) {
    config.drag = true;
    config.drag_force.assign(d, 0.0);
    config.drag_force[0] = drag.amplitude();
    // Indices into the particle group: with a selection, the tagged particle's place in it (the
    // scene refuses tags outside the written species).
    for (auto i : drag.tagged())
      config.drag_tagged.push_back(static_cast<std::int64_t>(
          config.selection.empty() ? i
                                   : static_cast<std::size_t>(
                                         std::lower_bound(config.selection.begin(), config.selection.end(), i) -
                                         config.selection.begin())));
  }
  config.kicks = kicks.enabled();
  config.planned_frames = planned_frames(scene);
  return config;
}

// The observables written every observables_interval: per species kinetic energy and temperature
// (with the centre-of-mass velocity removed, unbiased: raw kinetic temperatures are low by about
// 1/N), collisions per pair and the energy balance since production began; the temperatures
// are kept for the run summary's time averages. A species part of which is dragged has the
// temperature of the rest: the drift of the dragged ones would add m (μξ)²/d to theirs.
class ObservableRecorder {
 public:
  ObservableRecorder(const Scene& scene, const ParticleState& state, const EngineCounters& at_start,
                     const std::vector<std::size_t>& dragged)
      : m_species(scene.species.size()), m_at_start(at_start),
        m_temperature_of(species_of(state), state.mass, m_species, static_cast<std::size_t>(state.dimension),
                         test_species(scene), dragged, false, unbias(scene, state)),
        m_temperatures(m_species), m_kinetic(m_species), m_temperature(m_species),
        m_counts(m_species * (m_species + 1) / 2), m_balance(2) {}

  void record(H5mdWriter& writer, std::int64_t c, double t, const ParticleState& state, const EngineCounters& now) {
    const std::size_t S = m_species;
    for (std::size_t s = 0; s < S; ++s) m_kinetic[s] = state.kinetic_energy(s);
    m_temperature_of(state.velocity, m_temperature);
    for (std::size_t s = 0; s < S; ++s) m_temperatures[s].push_back(m_temperature[s]);
    for (std::size_t p = 0; p < m_counts.size(); ++p)
      m_counts[p] = static_cast<double>(now.collisions[p] - m_at_start.collisions[p]);
    m_balance[0] = now.energy_injected - m_at_start.energy_injected;
    m_balance[1] = now.energy_dissipated - m_at_start.energy_dissipated;
    writer.append_observable(0, c, t, m_kinetic);
    writer.append_observable(1, c, t, m_temperature);
    writer.append_observable(2, c, t, m_counts);
    writer.append_observable(3, c, t, m_balance);
  }

  /// Species s's temperatures, one per record.
  [[nodiscard]] const std::vector<double>& temperatures(std::size_t s) const { return m_temperatures[s]; }

 private:
  static std::vector<std::int32_t> species_of(const ParticleState& state) {
    std::vector<std::int32_t> species(state.n);
    for (std::size_t s = 0; s + 1 < state.species_begin.size(); ++s)
      for (std::size_t i = state.species_begin[s]; i < state.species_begin[s + 1]; ++i)
        species[i] = static_cast<std::int32_t>(s);
    return species;
  }
  static std::vector<int> test_species(const Scene& scene) {
    std::vector<int> test;
    for (const auto& sp : scene.species) test.push_back(sp.test_particles ? 1 : 0);
    return test;
  }
  // The velocities already have V = 0 when the run removes it; then the 1/N correction applies.
  static std::vector<double> unbias(const Scene& scene, const ParticleState& state) {
    if (!scene.thermostat.remove_com_velocity || state.n <= 1) return {};
    std::vector<std::size_t> counts;
    std::vector<double> masses;
    for (const auto& sp : scene.species) counts.push_back(sp.count), masses.push_back(sp.mass);
    return peculiar_temperature_correction(counts, masses, test_species(scene));
  }

  std::size_t m_species;
  EngineCounters m_at_start;
  SpeciesTemperature m_temperature_of;
  std::vector<std::vector<double>> m_temperatures;
  std::vector<double> m_kinetic, m_temperature, m_counts, m_balance;  // scratch of one record
};

// The summary of a run from its counters at the start and end of production.
RunSummary summarize(const Scene& scene, const Integrator& engine, const EngineCounters& at_start,
                     const ObservableRecorder& recorder, RunSummary summary, double wall_seconds) {
  const std::size_t S = scene.species.size(), P = S * (S + 1) / 2;
  const auto& end = engine.counters();
  summary.engine = engine.describe();
  summary.pair_collisions.resize(P);
  for (std::size_t p = 0; p < P; ++p) {
    summary.pair_collisions[p] = end.collisions[p] - at_start.collisions[p];
    summary.collisions += summary.pair_collisions[p];
  }
  std::uint64_t all_collisions = 0;
  for (auto n : end.collisions) all_collisions += n;
  summary.energy_injected = end.energy_injected - at_start.energy_injected;
  summary.energy_dissipated = end.energy_dissipated - at_start.energy_dissipated;
  summary.wall_seconds = wall_seconds;
  summary.collisions_per_second = wall_seconds > 0 ? static_cast<double>(all_collisions) / wall_seconds : 0.0;
  for (std::size_t s = 0; s < S; ++s) {
    SpeciesSummary sp;
    sp.name = scene.species[s].name;
    sp.count = scene.species[s].count;
    sp.mass = scene.species[s].mass;
    sp.temperature = time_average(recorder.temperatures(s)).mean;
    summary.species.push_back(sp);
  }
  return summary;
}

}  // namespace

std::uintmax_t planned_trajectory_bytes(const Scene& scene) {
  std::uintmax_t particles = 0;
  for (std::size_t s = 0; s < scene.species.size(); ++s)
    if (scene.written_species.empty() ||
        std::find(scene.written_species.begin(), scene.written_species.end(), s) != scene.written_species.end())
      particles += scene.species[s].count;
  const FieldSet fields = fields_needed(scene.measurements);
  std::uintmax_t per_value = 0;
  for (Field f : {Field::position, Field::velocity, Field::malliavin_weight})
    if (fields.contains(f)) per_value += sizeof(double);
  if (fields.contains(Field::image)) per_value += sizeof(std::int32_t);
  return static_cast<std::uintmax_t>(planned_frames(scene)) * particles * static_cast<std::uintmax_t>(scene.dimension) * per_value;
}

RunSummary run_realization(const Scene& scene, std::size_t realization, const std::filesystem::path& output,
                           const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  auto engine = make_integrator(scene, initial_state(scene, realization), realization);
  ParticleState& state = engine->state();
  const std::int64_t equilibration = steps_of(scene.equilibration, scene.dt);
  const std::int64_t production = steps_of(scene.production, scene.dt);
  const double total = static_cast<double>(equilibration + production);
  auto report = [&](std::int64_t done) {
    if (progress) progress(total > 0 ? static_cast<double>(done) / total : 1.0);
  };
  // Drag: the tagged particles are fixed for the run, chosen at random in each species.
  DragProtocol drag(scene, state, realization, production);
  KickProtocol kicks(scene, realization, production);
  const H5mdWriterConfig config = writer_config(scene, state, realization, drag, kicks);
  H5mdWriter writer(output, config);  // before equilibrating: a bad output path fails at once

  const std::int64_t chunk = std::max<std::int64_t>(1, (equilibration + production) / 200);
  for (std::int64_t done = 0; done < equilibration;) {
    const std::int64_t n = std::min(chunk, equilibration - done);
    engine->advance(n);
    done += n;
    report(done);
  }

  const std::int64_t output_every = steps_of(scene.output_interval, scene.dt);
  const std::int64_t observables_every = steps_of(scene.observables_interval, scene.dt);
  if (config.fields.contains(Field::malliavin_weight)) engine->driving().accumulate_malliavin_weights();
  const std::int64_t origin = state.step;  // production steps and times are counted from here
  const EngineCounters at_start = engine->counters();
  ObservableRecorder recorder(scene, state, at_start, drag.tagged());
  RunSummary summary;
  summary.output = output;
  summary.realization = realization;
  summary.fields = config.fields;
  for (std::int64_t c = 0;;) {
    const double t = static_cast<double>(c) * scene.dt;
    if (auto signs = drag.signs_at(c)) {
      engine->driving().drag_on(drag.tagged(), *signs, drag.amplitude());
      writer.drag_on(c, t, *signs);
    }
    if (c % output_every == 0 || kicks.due_at(c)) engine->settle_positions();
    if (auto kick = kicks.apply_at(c, t, state)) {
      engine->velocities_changed();
      writer.append_kick(*kick);
    }
    if (c % output_every == 0) {
      writer.append_frame(c, t, state.position, state.image, state.velocity, engine->driving().malliavin_weights());
      ++summary.frames;
    }
    if (c % observables_every == 0) recorder.record(writer, c, t, state, engine->counters());
    if (c == production) break;
    auto next_multiple = [&](std::int64_t every) { return (c / every + 1) * every; };
    const std::int64_t next = std::min({production, next_multiple(output_every), next_multiple(observables_every),
                                        drag.next_after(c), kicks.next_after(c)});
    engine->advance(next - c);
    c = next;
    report(equilibration + c);
    if (state.step != origin + c)
      throw StateError("engine advanced to step " + std::to_string(state.step) + ", expected " +
                       std::to_string(origin + c));
  }
  if (drag.enabled()) writer.drag_off(production, static_cast<double>(production) * scene.dt);
  writer.close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summarize(scene, *engine, at_start, recorder, std::move(summary), wall);
}

}  // namespace granfd
