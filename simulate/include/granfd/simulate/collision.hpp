#pragma once
// The one collision rule of granfd: inelastic hard spheres (Barrat, Loreto & Puglisi, Eq. (1)),
//   v_i' = v_i − m_j/(m_i+m_j) (1+α_ij) (σ̂·v_ij) σ̂,   v_j' = v_j + m_i/(m_i+m_j) (1+α_ij) (σ̂·v_ij) σ̂,
// with v_ij = v_i − v_j and σ̂ the unit vector from i to j; the pair approaches when σ̂·v_ij > 0.
// Total momentum is conserved exactly (up to rounding); the kinetic energy lost is
//   ΔE = (1 − α²) m_red (σ̂·v_ij)² / 2,   m_red = m_i m_j / (m_i + m_j).
#include <span>

namespace granfd {

/// Applies the collision to v_i and v_j (d components each) along σ̂ = n/|n|, given n and its
/// squared length n² (so that a caller holding an unnormalised direction needs no square root),
/// and returns ΔE ≥ 0.
inline double collide_along(std::span<double> vi, std::span<double> vj, double mi, double mj, double alpha,
                            std::span<const double> n, double n2) {
  double g_n = 0.0;  // n·v_ij = |n| σ̂·v_ij
  for (std::size_t a = 0; a < vi.size(); ++a) g_n += n[a] * (vi[a] - vj[a]);
  const double inverse_total = 1.0 / (mi + mj);  // hoisted by the compiler when the masses are fixed
  const double g_n_over_n2 = g_n / n2;             // σ̂·v_ij / |n|: the one division
  const double p = (1.0 + alpha) * g_n_over_n2 * inverse_total;  // momentum transfer / (m_i m_j |n|)
  for (std::size_t a = 0; a < vi.size(); ++a) {
    vi[a] -= mj * p * n[a];
    vj[a] += mi * p * n[a];
  }
  return 0.5 * (1.0 - alpha * alpha) * mi * mj * inverse_total * g_n_over_n2 * g_n;
}

/// Applies the collision to v_i and v_j (d components each) along the unit vector σ̂ and
/// returns ΔE ≥ 0 (bit for bit collide_along with n² = 1).
inline double collide(std::span<double> vi, std::span<double> vj, double mi, double mj, double alpha,
                      std::span<const double> sigma_hat) {
  return collide_along(vi, vj, mi, mj, alpha, sigma_hat, 1.0);
}

}  // namespace granfd
