#pragma once
// Partial temperatures from velocities relative to the centre of mass, without the 1/N bias.
// Subtracting the centre-of-mass velocity V (or a simulation that removes it) takes d degrees of
// freedom shared by all species: for Gaussian velocities
//   E[(1/dN_s) Σ_{i∈s} m_i |v_i − V|²] = Σ_r A_sr T_r,
//   A_sr = δ_sr (1 − 2 m_s/M) + m_s N_r m_r / M²,   M = Σ_r N_r m_r,
// so T = A⁻¹ · (the raw estimates), unbiased for any N (the raw ones are low by about 1/N). Used by
// the analysis (peculiar velocities) and by the simulator's run summary (runs that remove V).
#include <cstddef>
#include <vector>

namespace granfd {

/// A⁻¹ above, row-major S × S, from N_s and m_s (Eigen's full-pivot LU); StateError when A is
/// singular (a single particle). Species with test_particles[s] ≠ 0 are outside V (their
/// velocities are neither part of it nor shifted by it): their rows and columns are the identity.
[[nodiscard]] std::vector<double> peculiar_temperature_correction(const std::vector<std::size_t>& counts,
                                                                  const std::vector<double>& masses,
                                                                  const std::vector<int>& test_particles = {});

}  // namespace granfd
