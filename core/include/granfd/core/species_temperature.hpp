#pragma once
// The partial temperature of each species in one frame, the one rule both the simulator (its
// /observables/temperature and run summary) and the analysis (T_s from velocities) follow:
//   T_s = Σ_r (A⁻¹)_sr T_r^raw,   T_r^raw = (1/(d N'_r)) Σ_{i∈r, kept} m_i |v_i − V|²,
// where V = Σ m_i v_i / Σ m_i over the particles that act (test particles are outside it and not
// shifted by it) — subtracted only when asked (the simulator's velocities already have V = 0 when
// it removes it) — A⁻¹ the 1/N correction of peculiar_temperature.hpp (when asked), and the kept
// particles of a species are those no drag pushes, unless a drag pushes all of them.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace granfd {

class SpeciesTemperature {
 public:
  /// species[i] ∈ [0, n_species) and mass[i] of each particle; test_species[s] ≠ 0 for a species
  /// of test particles (may be empty: none); `dragged`: the indices of the particles a drag
  /// pushes; `unbias`: A⁻¹, row-major S × S, or empty for none.
  SpeciesTemperature(std::vector<std::int32_t> species, std::vector<double> mass, std::size_t n_species,
                     std::size_t dimension, std::vector<int> test_species, std::span<const std::size_t> dragged,
                     bool relative_to_centre_of_mass, std::vector<double> unbias);

  /// T_s of one frame's velocities (N × d, row-major) into `temperature` (n_species values).
  void operator()(std::span<const double> velocity, std::span<double> temperature) const;

  /// N'_s, the particles of species s that enter its temperature.
  [[nodiscard]] std::size_t kept(std::size_t s) const { return m_kept[s]; }

 private:
  std::vector<std::int32_t> m_species;
  std::vector<double> m_mass;
  std::size_t m_n_species, m_dimension;
  std::vector<char> m_test;       // per species
  std::vector<char> m_left_out;   // per particle
  std::vector<std::size_t> m_kept;
  bool m_relative;
  std::vector<double> m_unbias;
  mutable std::vector<double> m_sum, m_raw;  // per call; a SpeciesTemperature serves one thread
};

}  // namespace granfd
