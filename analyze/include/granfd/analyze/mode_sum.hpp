#pragma once
// What the measured collective modes add to a species' diffusion, with no free parameter. A
// particle is advected by the momentum field u(r) = (1/M) Σ_k j(k) e^{−ik·r} (M the total mass);
// a transverse mode k decays at ν k² and the particle's phase e^{ik·Δr} at D_s k², so modes above
// equipartition add to the per-axis velocity autocorrelation, and its integral, D_s:
//   ΔD_s = (Σ_j m_j T_j) / (d M²) · Σ_{k ≠ 0} (S_⊥(k) − 1) / ((ν(k) + D_s) k²),
// the sum over the box's wave vectors k = 2πn/L (±, every direction; one transverse polarisation
// per dimension beyond the first is what S_⊥ averages). μ_s, a linear response, does not see the
// modes' excess, so the Einstein ratio is predicted above 1 by ΔD_s/(T_s μ_s).
// S_⊥ and ν are measured at n = 1…n_max along the axes (current_spectra.cpp, `--modes`; 4 by
// default); between, (S_⊥ − 1) n² and ν are interpolated linearly in |n| (for S_⊥ − 1 ∝ 1/k², the
// noise-driven shear modes, the first is constant); vectors with |n| > n_max are left out (for
// S_⊥ − 1 ∝ 1/k² in d = 2 and n_max = 4, 3 % of the sum). Longitudinal (sound) modes are not
// included.
#include <vector>

#include "granfd/core/estimate.hpp"

namespace granfd {

struct ModeSumInput {
  int dimension = 0;                     ///< d ≥ 2
  double box = 0;                        ///< L (a square or cubic box; the mean edge otherwise)
  std::vector<Estimate> transverse;      ///< S_⊥ at n = 1, 2, …
  std::vector<Estimate> viscosity;       ///< ν at n = 1, 2, …
  double momentum_variance = 0;          ///< Σ_j m_j T_j (per axis)
  double total_mass = 0;                 ///< M = Σ_j m_j
};

/// ΔD_s/(T_s μ_s) for a species of diffusion D, temperature T and mobility μ: the predicted
/// T_Einstein/T − 1, with its error propagated from S_⊥, ν, D, T and μ as independent.
[[nodiscard]] Estimate mode_sum_excess(const ModeSumInput& in, const Estimate& D, const Estimate& T,
                                       const Estimate& mu);

}  // namespace granfd
