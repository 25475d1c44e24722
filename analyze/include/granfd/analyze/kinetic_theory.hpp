#pragma once
// Stationary partial temperatures of a driven granular mixture from the Enskog–Boltzmann equation
// in the Gaussian approximation (Barrat & Trizac, Gran. Matter 4, 57 (2002); Pagnani, Marconi &
// Puglisi, Phys. Rev. E 66, 051304 (2002) for ζ ≠ 0), d = 2. For each species s the energy the
// driving injects balances what collisions take:
//   driving, per particle:  white noise  (d/2)(m_s ξ0² − 2ζ T_s/m_s);  heat bath  d γ (T_b − T_s)/m_s;
//                           uncoupled species 0
//   collisions with r:      n_r χ σ_rs 4√(π/2) τ^{3/2} (1 + α_rs) m_s μ_r [½ μ_r (α_rs − 1) − (T_s − T_r)/(M τ)]
//                           with μ_r = m_r/(m_s + m_r), M = m_s + m_r, τ = T_s/m_s + T_r/m_r
// (the mean energy change of an s particle per unit time between Maxwellians at T_s, T_r);
// r runs over the species that are not test particles (no one feels those: scene.hpp).
// χ is the pair correlation at contact: 1 for DSMC (molecular chaos), Henderson's
// (1 − 7φ/16)/(1 − φ)² for MD. Solved by Newton's method.
#include <optional>
#include <vector>

#include "granfd/formats/run_parameters.hpp"

namespace granfd {

struct KineticTheoryInput {
  std::vector<double> number_density;  ///< n_s
  std::vector<double> mass;            ///< m_s
  RunParameters physics;
};

/// T_s in the Gaussian approximation; nullopt when it does not apply (d ≠ 2, no driving, no
/// collisions) or Newton does not converge.
[[nodiscard]] std::optional<std::vector<double>> gaussian_temperatures(const KineticTheoryInput& input);

}  // namespace granfd
