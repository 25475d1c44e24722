#include "granfd/simulate/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "granfd/formats/error.hpp"
#include "granfd/formats/h5md_writer.hpp"
#include "granfd/formats/units.hpp"
#include "granfd/formats/peculiar_temperature.hpp"
#include "granfd/simulate/driving.hpp"
#include "granfd/simulate/engines.hpp"
#include "granfd/simulate/protocol.hpp"
#include "granfd/simulate/random.hpp"

namespace granfd {


RunSummary run_realization(const Scene& scene, std::size_t realization, const std::filesystem::path& output,
                           const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  auto engine = make_integrator(scene, initial_state(scene, realization), realization);
  ParticleState& state = engine->state();
  const std::size_t S = scene.species.size();
  const std::size_t P = S * (S + 1) / 2;
  const auto d = static_cast<std::size_t>(scene.dimension);

  const std::int64_t equilibration = steps_of(scene.equilibration, scene.dt);
  const std::int64_t production = steps_of(scene.production, scene.dt);
  const double total = static_cast<double>(equilibration + production);
  auto report = [&](std::int64_t done) {
    if (progress) progress(total > 0 ? static_cast<double>(done) / total : 1.0);
  };
  H5mdWriterConfig config;
  config.dimension = scene.dimension;
  config.box_edges.assign(d, scene.box);
  for (const auto& sp : scene.species) config.species_names.push_back(sp.name);
  if (scene.written_species.empty()) {
    config.n_particles = state.n;
    config.species = state.species;
    config.mass = state.mass;
  } else {  // [output] particles: the written species' particles, which are contiguous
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
  RunParameters physics;
  physics.method = scene.method_name();
  physics.dimension = scene.dimension;
  physics.number_density = scene.number_density();
  physics.packing_fraction = scene.packing_fraction();
  for (const auto& sp : scene.species)
    physics.diameter.push_back(sp.diameter), physics.coupled.push_back(sp.coupled ? 1 : 0),
        physics.count.push_back(sp.count), physics.mass.push_back(sp.mass);
  physics.alpha = scene.alpha;
  physics.thermostat = std::string(name_of(scene.thermostat.kind));
  physics.xi0_squared = scene.thermostat.xi0_squared;
  physics.zeta = scene.thermostat.zeta;
  physics.bath_temperature = scene.thermostat.temperature;
  physics.bath_gamma = scene.thermostat.gamma;
  config.physics = physics;

  // Drag: the tagged particles are fixed for the run, chosen at random in each species.
  DragProtocol drag(scene, state, realization, production);
  KickProtocol kicks(scene, realization, production);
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
  config.planned_frames = static_cast<std::size_t>(production / steps_of(scene.output_interval, scene.dt)) + 1;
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
  std::vector<std::vector<double>> temperatures(S);
  // With the centre-of-mass velocity removed, raw kinetic temperatures are low by about 1/N.
  std::vector<double> unbias;
  if (scene.thermostat.remove_com_velocity && state.n > 1) {
    std::vector<std::size_t> counts;
    std::vector<double> masses;
    for (const auto& sp : scene.species) counts.push_back(sp.count), masses.push_back(sp.mass);
    unbias = peculiar_temperature_correction(counts, masses);
  }
  std::vector<double> kinetic(S), temperature(S), raw(S), counts(P), balance(2);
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
    if (c % observables_every == 0) {
      const EngineCounters& now = engine->counters();
      for (std::size_t s = 0; s < S; ++s) {
        kinetic[s] = state.kinetic_energy(s);
        raw[s] = state.temperature(s);
      }
      for (std::size_t s = 0; s < S; ++s) {
        temperature[s] = raw[s];
        if (!unbias.empty()) {
          temperature[s] = 0;
          for (std::size_t r = 0; r < S; ++r) temperature[s] += unbias[s * S + r] * raw[r];
        }
        temperatures[s].push_back(temperature[s]);
      }
      for (std::size_t p = 0; p < P; ++p) counts[p] = static_cast<double>(now.collisions[p] - at_start.collisions[p]);
      balance[0] = now.energy_injected - at_start.energy_injected;
      balance[1] = now.energy_dissipated - at_start.energy_dissipated;
      writer.append_observable(0, c, t, kinetic);
      writer.append_observable(1, c, t, temperature);
      writer.append_observable(2, c, t, counts);
      writer.append_observable(3, c, t, balance);
    }
    if (c == production) break;
    auto next_multiple = [&](std::int64_t every, std::int64_t offset) {
      if (every <= 0) return production;
      if (c < offset) return offset;
      return offset + ((c - offset) / every + 1) * every;
    };
    std::int64_t next = production;
    next = std::min(next, next_multiple(output_every, 0));
    next = std::min(next, next_multiple(observables_every, 0));
    next = std::min({next, drag.next_after(c), kicks.next_after(c)});
    engine->advance(next - c);
    c = next;
    report(equilibration + c);
    if (state.step != origin + c)
      throw StateError("engine advanced to step " + std::to_string(state.step) + ", expected " +
                       std::to_string(origin + c));
  }
  if (drag.enabled()) writer.drag_off(production, static_cast<double>(production) * scene.dt);
  writer.close();

  const auto& end = engine->counters();
  summary.engine = engine->describe();
  summary.pair_collisions.resize(P);
  for (std::size_t p = 0; p < P; ++p) {
    summary.pair_collisions[p] = end.collisions[p] - at_start.collisions[p];
    summary.collisions += summary.pair_collisions[p];
  }
  std::uint64_t all_collisions = 0;
  for (auto n : end.collisions) all_collisions += n;
  summary.energy_injected = end.energy_injected - at_start.energy_injected;
  summary.energy_dissipated = end.energy_dissipated - at_start.energy_dissipated;
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.collisions_per_second =
      summary.wall_seconds > 0 ? static_cast<double>(all_collisions) / summary.wall_seconds : 0.0;
  for (std::size_t s = 0; s < S; ++s) {
    SpeciesSummary sp;
    sp.name = scene.species[s].name;
    sp.count = scene.species[s].count;
    sp.mass = scene.species[s].mass;
    sp.temperature = blocking_mean(temperatures[s]).mean;
    summary.species.push_back(sp);
  }
  return summary;
}

}  // namespace granfd
