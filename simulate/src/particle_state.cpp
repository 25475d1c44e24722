#include "granfd/simulate/particle_state.hpp"

namespace granfd {

double ParticleState::kinetic_energy(std::size_t s) const {
  const auto d = static_cast<std::size_t>(dimension);
  double e = 0.0;
  for (std::size_t i = species_begin[s]; i < species_begin[s + 1]; ++i) {
    double v2 = 0.0;
    for (std::size_t a = 0; a < d; ++a) v2 += velocity[i * d + a] * velocity[i * d + a];
    e += 0.5 * mass[i] * v2;
  }
  return e;
}

double ParticleState::temperature(std::size_t s) const {
  const auto count = static_cast<double>(species_begin[s + 1] - species_begin[s]);
  return 2.0 * kinetic_energy(s) / (count * dimension);
}

void ParticleState::wrap(std::size_t i) {
  const auto d = static_cast<std::size_t>(dimension);
  for (std::size_t a = 0; a < d; ++a) {
    double& x = position[i * d + a];
    std::int32_t& crossings = image[i * d + a];
    while (x >= box) x -= box, ++crossings;
    while (x < 0.0) x += box, --crossings;
    if (x >= box) x = 0.0, ++crossings;  // x = −tiny + L rounded up to L
  }
}

}  // namespace granfd
