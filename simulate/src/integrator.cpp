#include "granfd/simulate/integrator.hpp"

#include <cmath>

#include "dsmc.hpp"
#include "edmd.hpp"
#include "granfd/formats/error.hpp"
#include "granfd/simulate/driving.hpp"
#include "granfd/simulate/random.hpp"

namespace granfd {

Integrator::~Integrator() = default;

Integrator::Integrator(ParticleState state, std::unique_ptr<Driving> driving)
    : m_state(std::move(state)), m_driving(std::move(driving)) {}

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
    case Method::dsmc_homogeneous: return std::make_unique<Dsmc>(scene, std::move(initial), realization, false);
    case Method::dsmc_cells: return std::make_unique<Dsmc>(scene, std::move(initial), realization, true);
    case Method::edmd: return std::make_unique<Edmd>(scene, std::move(initial), realization);
  }
  throw InputError(scene.source.string() + ": unknown method");
}

}  // namespace granfd
