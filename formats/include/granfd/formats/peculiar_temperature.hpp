#pragma once
// Partial temperatures from velocities relative to the centre of mass, without the 1/N bias.
// Subtracting the centre-of-mass velocity V (or a simulation that removes it) takes d degrees of
// freedom shared by all species: for Gaussian velocities
//   E[(1/dN_s) Σ_{i∈s} m_i |v_i − V|²] = Σ_r A_sr T_r,
//   A_sr = δ_sr (1 − 2 m_s/M) + m_s N_r m_r / M²,   M = Σ_r N_r m_r,
// so T = A⁻¹ · (the raw estimates), unbiased for any N (the raw ones are low by about 1/N). Used by
// the analysis (peculiar velocities) and by the simulator's run summary (runs that remove V).
#include <cstddef>
#include <optional>
#include <vector>

namespace granfd {

/// The inverse of an n × n matrix (row-major) by Gauss–Jordan with partial pivoting; nullopt
/// when singular. For the small systems of granfd (species, not particles).
[[nodiscard]] std::optional<std::vector<double>> invert_small_matrix(std::vector<double> a, std::size_t n);

/// A⁻¹ above, row-major S × S, from N_s and m_s.
[[nodiscard]] std::vector<double> peculiar_temperature_correction(const std::vector<std::size_t>& counts,
                                                                  const std::vector<double>& masses);

}  // namespace granfd
