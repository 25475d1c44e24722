#pragma once
// The state an engine advances: N particles in a periodic box of side L, stored by species
// (species s occupies the rows [species_begin[s], species_begin[s+1])). Positions are wrapped
// into [0, L) with image counts, so unwrapped r = position + L · image keeps full precision
// however far a particle travels.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace granfd {

struct ParticleState {
  int dimension = 2;                       ///< d
  std::size_t n = 0;                       ///< N
  double box = 0.0;                        ///< L
  std::vector<double> position;            ///< [N][d], in [0, L)
  std::vector<std::int32_t> image;         ///< [N][d]
  std::vector<double> velocity;            ///< [N][d]
  std::vector<std::int32_t> species;       ///< s_i
  std::vector<double> mass;                ///< m_i
  std::vector<std::size_t> species_begin;  ///< [S + 1]
  double time = 0.0;                       ///< t
  std::int64_t step = 0;                   ///< time steps since the start of the run

  [[nodiscard]] std::size_t n_species() const { return species_begin.size() - 1; }
  [[nodiscard]] std::span<double> v(std::size_t i) {
    return {velocity.data() + i * static_cast<std::size_t>(dimension), static_cast<std::size_t>(dimension)};
  }
  /// Σ_i m_i v_i²/2 over species s.
  [[nodiscard]] double kinetic_energy(std::size_t s) const;
  /// T_s = m_s ⟨v²⟩ / d over species s.
  [[nodiscard]] double temperature(std::size_t s) const;
  /// Wraps particle i back into [0, L), counting images.
  void wrap(std::size_t i);
};

}  // namespace granfd
