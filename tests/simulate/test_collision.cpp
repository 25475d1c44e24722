// The collision rule: momentum conserved, energy lost as (1 − α²) m_red (σ̂·v_ij)²/2, elastic at α = 1,
// and the normal relative velocity reversed and scaled by α.
#include <gtest/gtest.h>

#include <cmath>

#include "granfd/simulate/collision.hpp"
#include "granfd/simulate/random.hpp"

namespace granfd {

TEST(Collision, ConservesMomentumAndLosesTheKineticTheoryEnergy) {
  RandomStream rng(7, StreamPurpose::collisions, 0);
  for (int trial = 0; trial < 10000; ++trial) {
    const int d = 2 + trial % 2;
    const auto du = static_cast<std::size_t>(d);
    double vi[3], vj[3], n[3], norm = 0.0;
    for (int a = 0; a < d; ++a) {
      vi[a] = rng.normal();
      vj[a] = rng.normal();
      n[a] = rng.normal();
      norm += n[a] * n[a];
    }
    for (int a = 0; a < d; ++a) n[a] /= std::sqrt(norm);
    double gn = 0.0;
    for (int a = 0; a < d; ++a) gn += n[a] * (vi[a] - vj[a]);
    if (gn < 0)
      for (int a = 0; a < d; ++a) n[a] = -n[a], gn = std::abs(gn);
    const double mi = 0.1 + 5 * rng.uniform(), mj = 0.1 + 5 * rng.uniform();
    const double alpha = trial % 7 == 0 ? 1.0 : rng.uniform();
    double p_before[3], e_before = 0.0;
    for (int a = 0; a < d; ++a) {
      p_before[a] = mi * vi[a] + mj * vj[a];
      e_before += 0.5 * (mi * vi[a] * vi[a] + mj * vj[a] * vj[a]);
    }
    const double loss = collide({vi, du}, {vj, du}, mi, mj, alpha, {n, du});
    double e_after = 0.0, gn_after = 0.0;
    for (int a = 0; a < d; ++a) {
      EXPECT_NEAR(mi * vi[a] + mj * vj[a], p_before[a], 1e-14 * (std::abs(p_before[a]) + mi + mj) * 10);
      e_after += 0.5 * (mi * vi[a] * vi[a] + mj * vj[a] * vj[a]);
      gn_after += n[a] * (vi[a] - vj[a]);
    }
    const double m_red = mi * mj / (mi + mj);
    EXPECT_NEAR(loss, 0.5 * (1 - alpha * alpha) * m_red * gn * gn, 1e-13 * (1 + e_before));
    EXPECT_NEAR(e_before - e_after, loss, 1e-12 * (1 + e_before));
    EXPECT_NEAR(gn_after, -alpha * gn, 1e-12 * (1 + gn));
    if (alpha == 1.0) {
      EXPECT_NEAR(e_after, e_before, 1e-12 * e_before);
    }
  }
}

TEST(Collision, FollowsThePaperRuleForParticleI) {
  // v_i' = v_i − m_j/(m_i+m_j)(1+α)(σ̂·v_ij)σ̂ with numbers worked by hand.
  double vi[2] = {1.0, 0.0}, vj[2] = {-1.0, 0.0};
  const double n[2] = {1.0, 0.0};
  collide({vi, 2}, {vj, 2}, 1.0, 3.0, 0.5, {n, 2});
  // σ̂·v_ij = 2; v_i' = 1 − (3/4)(1.5)(2) = −1.25; v_j' = −1 + (1/4)(1.5)(2) = −0.25
  EXPECT_DOUBLE_EQ(vi[0], -1.25);
  EXPECT_DOUBLE_EQ(vj[0], -0.25);
  EXPECT_DOUBLE_EQ(vi[1], 0.0);
}

}  // namespace granfd
