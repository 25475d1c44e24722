#pragma once
// The one collision rule of granfd: inelastic hard spheres (Barrat, Loreto & Puglisi, Eq. (1)),
//   v_i' = v_i − m_j/(m_i+m_j) (1+α_ij) (σ̂·v_ij) σ̂,   v_j' = v_j + m_i/(m_i+m_j) (1+α_ij) (σ̂·v_ij) σ̂,
// with v_ij = v_i − v_j and σ̂ the unit vector from i to j; the pair approaches when σ̂·v_ij > 0.
// Total momentum is conserved exactly (up to rounding); the kinetic energy lost is
//   ΔE = (1 − α²) m_red (σ̂·v_ij)² / 2,   m_red = m_i m_j / (m_i + m_j).
#include <span>

namespace granfd {

/// Applies the collision to v_i and v_j (d components each) and returns ΔE ≥ 0.
inline double collide(std::span<double> vi, std::span<double> vj, double mi, double mj, double alpha,
                      std::span<const double> sigma_hat) {
  double g_n = 0.0;  // σ̂·v_ij
  for (std::size_t a = 0; a < vi.size(); ++a) g_n += sigma_hat[a] * (vi[a] - vj[a]);
  const double inverse_total = 1.0 / (mi + mj);
  const double p = (1.0 + alpha) * g_n * inverse_total;  // momentum transfer / (m_i m_j)
  for (std::size_t a = 0; a < vi.size(); ++a) {
    vi[a] -= mj * p * sigma_hat[a];
    vj[a] += mi * p * sigma_hat[a];
  }
  return 0.5 * (1.0 - alpha * alpha) * mi * mj * inverse_total * g_n * g_n;
}

}  // namespace granfd
