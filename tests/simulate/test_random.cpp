// The random streams: reproducibility, the normals' distribution, the wedge squeeze against
// the exact test, and the vector path of the batched draws against the portable one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../../simulate/src/cpu_features.hpp"
#include "granfd/simulate/random.hpp"

namespace granfd {

TEST(Random, NormalMomentsAndReproducibility) {
  RandomStream a(1, StreamPurpose::thermostat, 0), b(1, StreamPurpose::thermostat, 0),
      c(1, StreamPurpose::thermostat, 1);
  const int n = 2000000;
  double m1 = 0, m2 = 0, m4 = 0;
  bool same = true, differs = false;
  for (int k = 0; k < n; ++k) {
    const double x = a.normal();
    const double y = b.normal();
    same = same && x == y;
    differs = differs || x != c.normal();
    m1 += x, m2 += x * x, m4 += x * x * x * x;
  }
  m1 /= n, m2 /= n, m4 /= n;
  EXPECT_TRUE(same);
  EXPECT_TRUE(differs);
  // Standard errors of the sample moments of N(0,1): 1/√n, √2/√n, √96/√n.
  EXPECT_NEAR(m1, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(m2, 1.0, 4.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m4, 3.0, 4.0 * std::sqrt(96.0 / n));
  double u = 0;
  for (int k = 0; k < n; ++k) u += a.uniform();
  EXPECT_NEAR(u / n, 0.5, 4.0 * std::sqrt(1.0 / 12.0 / n));
}

TEST(Random, BatchedDrawsAreTheSameOnTheVectorAndThePortablePath) {
  if (!cpu::supports_avx512f()) GTEST_SKIP() << "no AVX-512 here: the vector path is not taken";
  RandomStream vector(11, StreamPurpose::collisions, 2), portable(11, StreamPurpose::collisions, 2);
  portable.use_portable_path_only();
  // Sizes that are and are not multiples of the eight lanes, bits and normals interleaved.
  for (const std::size_t n : {1, 7, 8, 13, 1000, 4099}) {
    std::vector<std::uint64_t> a(n), b(n);
    vector.fill_bits(a);
    portable.fill_bits(b);
    EXPECT_EQ(a, b) << "fill_bits of " << n;
    std::vector<double> x(n), y(n);
    vector.fill_normals(x);
    portable.fill_normals(y);
    EXPECT_EQ(x, y) << "fill_normals of " << n;
  }
}

// The squeeze of the ziggurat's wedges decides every point as the exact test y < e^{−x²/2}
// does, in every layer, the ends of the wedge included (where chord, tangent and curve meet).
TEST(Random, WedgeSqueezeDecidesAsTheExactTest) {
  const auto& t = detail::ziggurat;
  RandomStream r(3, StreamPurpose::collisions, 0);
  std::size_t points = 0, differ = 0;
  for (std::uint32_t iz = 1; iz < detail::ZigguratTables::layers; ++iz) {
    const double x_hi = t.wn[iz] * 0x1.0p31, x_lo = iz == 1 ? 0.0 : t.wn[iz - 1] * 0x1.0p31;
    for (int k = 0; k < 20000; ++k) {
      // Uniform over the wedge's box, and a tenth of the points at its ends.
      const double ax = k % 10 == 0 ? (k % 20 == 0 ? x_lo : x_hi) : x_lo + r.uniform() * (x_hi - x_lo);
      const double y = t.fn[iz] + r.uniform() * (t.fn[iz - 1] - t.fn[iz]);
      differ += detail::wedge_accepts(t, iz, ax, y) != (y < std::exp(-0.5 * ax * ax)) ? 1 : 0;
      ++points;
    }
  }
  EXPECT_EQ(differ, 0U) << "of " << points << " points";
}

TEST(Random, BatchedNormalsFollowTheNormalDistribution) {
  // χ² of the counts in 40 bins of width 0.2 over [−4, 4) and the two tails beyond, against the
  // exact probabilities, and the fraction beyond the ziggurat's base layer r (the tail
  // algorithm) against erfc(r/√2).
  RandomStream rng(5, StreamPurpose::thermostat, 0);
  const std::size_t n = 4000000;
  std::vector<double> x(n);
  rng.fill_normals(x);
  const int bins = 40;
  std::vector<double> count(bins + 2, 0.0);
  double beyond_r = 0;
  const double r = detail::ZigguratTables::r;
  for (const double v : x) {
    const int b = v < -4.0 ? 0 : v >= 4.0 ? bins + 1 : 1 + std::min(bins - 1, static_cast<int>((v + 4.0) / 0.2));
    count[static_cast<std::size_t>(b)] += 1;
    if (std::abs(v) > r) beyond_r += 1;
  }
  auto cdf = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  double chi2 = 0;
  for (int b = 0; b < bins + 2; ++b) {
    const double lo = b == 0 ? -INFINITY : -4.0 + 0.2 * (b - 1), hi = b == bins + 1 ? INFINITY : -4.0 + 0.2 * b;
    const double expected = static_cast<double>(n) * (cdf(hi) - cdf(lo));
    chi2 += (count[static_cast<std::size_t>(b)] - expected) * (count[static_cast<std::size_t>(b)] - expected) / expected;
  }
  // The χ² quantile at p = 10⁻⁴ for 41 degrees of freedom (Wilson–Hilferty).
  const double k = bins + 1, z = 3.719;
  const double bound = k * std::pow(1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k)), 3.0);
  EXPECT_LT(chi2, bound);
  const double p = std::erfc(r / std::sqrt(2.0));
  EXPECT_NEAR(beyond_r, static_cast<double>(n) * p, 4.0 * std::sqrt(static_cast<double>(n) * p * (1 - p)));
}

}  // namespace granfd
