#include "granfd/simulate/engines.hpp"

#include <cmath>

#include "dsmc.hpp"
#include "edmd.hpp"
#include "granfd/formats/error.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/unwrap.hpp"
#include "granfd/simulate/driving.hpp"
#include "granfd/simulate/random.hpp"

namespace granfd {

ParticleState initial_state(const Scene& scene, std::uint64_t realization) {
  ParticleState st;
  st.dimension = scene.dimension;
  st.n = scene.n_particles();
  st.box = scene.box;
  const auto d = static_cast<std::size_t>(scene.dimension);
  st.position.resize(st.n * d);
  st.image.assign(st.n * d, 0);
  st.velocity.resize(st.n * d);
  st.species_begin.push_back(0);
  for (std::size_t s = 0; s < scene.species.size(); ++s) {
    for (std::size_t k = 0; k < scene.species[s].count; ++k) {
      st.species.push_back(static_cast<std::int32_t>(s));
      st.mass.push_back(scene.species[s].mass);
    }
    st.species_begin.push_back(st.species.size());
  }
  RandomStream rng(scene.seed, StreamPurpose::initial_state, realization);
  for (double& x : st.position) x = rng.uniform() * scene.box;
  bool velocities_given = false;
  if (!scene.initial_state.empty()) {
    // The last frame of a trajectory: same N, d, box and species layout, positions (and
    // velocities, when it has them).
    auto reader = open_trajectory(scene.initial_state);
    const auto& info = reader->info();
    const std::string where = scene.initial_state.string();
    if (info.n_particles != st.n || info.dimension != scene.dimension)
      throw InputError(where + ": initial_state has N = " + std::to_string(info.n_particles) +
                       ", d = " + std::to_string(info.dimension) + "; the scene has N = " + std::to_string(st.n) +
                       ", d = " + std::to_string(scene.dimension));
    if (!info.fields.contains(Field::position)) throw InputError(where + ": initial_state has no positions");
    for (std::size_t a = 0; a < d; ++a)
      if (info.box.edges.size() != d || std::abs(info.box.edges[a] - scene.box) > 1e-9 * scene.box)
        throw InputError(where + ": initial_state's box differs from the scene's side " + number_text(scene.box));
    for (std::size_t i = 0; i < st.n; ++i)
      if (info.species_names[static_cast<std::size_t>(info.species[i])] !=
          scene.species[static_cast<std::size_t>(st.species[i])].name)
        throw InputError(where + ": particle " + std::to_string(i) + " is of species " +
                         info.species_names[static_cast<std::size_t>(info.species[i])] + " in initial_state, " +
                         scene.species[static_cast<std::size_t>(st.species[i])].name + " in the scene");
    FieldSet fields = Field::position;
    if (info.fields.contains(Field::velocity)) fields |= Field::velocity;
    const auto frame = reader->read(info.n_frames - 1, 1, fields);
    for (std::size_t k = 0; k < st.position.size(); ++k) {
      const auto folded = fold_into_box(frame.position[k], scene.box);
      st.position[k] = folded.x;
    }
    if (fields.contains(Field::velocity)) {
      st.velocity = frame.velocity;
      velocities_given = true;
    }
  }
  if (velocities_given) return st;
  double momentum[3] = {0, 0, 0}, total_mass = 0.0;
  for (std::size_t i = 0; i < st.n; ++i) {
    const double sd = std::sqrt(scene.initial_temperature / st.mass[i]);
    for (std::size_t a = 0; a < d; ++a) {
      st.velocity[i * d + a] = sd * rng.normal();
      momentum[a] += st.mass[i] * st.velocity[i * d + a];
    }
    total_mass += st.mass[i];
  }
  if (st.n > 1)
    for (std::size_t i = 0; i < st.n; ++i)
      for (std::size_t a = 0; a < d; ++a) st.velocity[i * d + a] -= momentum[a] / total_mass;
  return st;
}

std::unique_ptr<Integrator> make_integrator(const Scene& scene, ParticleState initial, std::uint64_t realization) {
  switch (scene.method) {
    case Method::dsmc_homogeneous:
      return std::make_unique<Dsmc>(scene, std::move(initial), realization, false);
    case Method::dsmc_cells:
      return std::make_unique<Dsmc>(scene, std::move(initial), realization, true);
    case Method::edmd:
      return std::make_unique<Edmd>(scene, std::move(initial), realization);
  }
  throw InputError(scene.source.string() + ": unknown method");
}

}  // namespace granfd
