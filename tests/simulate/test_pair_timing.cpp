// EDMD's pair timing: the exact meeting time of two disks, and its two implementations (AVX2 and
// portable) giving the same answer to the bit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "../../simulate/src/cpu_features.hpp"
#include "../../simulate/src/pair_timing.hpp"

namespace granfd {

namespace {

Disk disk(double x, double y, double vx, double vy, double t = 0.0, double kick = INFINITY) {
  return Disk{x, y, vx, vy, t, kick, 0.5, 0, 0, 0};
}

}  // namespace

TEST(PairTiming, HeadOnDisksMeetWhenTheirGapCloses) {
  // σ = 1, closing at 2 along x in a box of 10: centres 5 apart meet at t = (5 − 1)/2 = 2;
  // across the periodic wall, at x = 8 and x = 1 (3 apart through the wall), at t = (3 − 1)/2 = 1.
  struct Case {
    double x_a, x_b, t;
  };
  for (const Case c : {Case{1.0, 6.0, 2.0}, Case{8.0, 1.0, 1.0}}) {
    std::vector<Disk> d = {disk(c.x_a, 5.0, 1.0, 0.0), disk(c.x_b, 5.0, -1.0, 0.0)};
    const std::uint32_t candidates[4] = {1, 0, 0, 0};
    const auto e = earliest_collision_portable(d.data(), 0, candidates, 4, 0.0, 10.0);
    EXPECT_NEAR(e.time, c.t, 1e-12) << "x_a = " << c.x_a;
    EXPECT_EQ(e.k, 0U);
  }
}

TEST(PairTiming, NoCollisionWhenRecedingOrAfterAKick) {
  std::vector<Disk> d = {disk(1.0, 5.0, -1.0, 0.0), disk(3.0, 5.0, 1.0, 0.0)};
  const std::uint32_t candidates[4] = {1, 0, 0, 0};
  EXPECT_EQ(earliest_collision_portable(d.data(), 0, candidates, 4, 0.0, 20.0).time, INFINITY);
  // Approaching, meeting at t = 0.5, but the partner's next kick is at 0.25: not reported.
  d = {disk(1.0, 5.0, 1.0, 0.0), disk(3.0, 5.0, -1.0, 0.0, 0.0, 0.25)};
  EXPECT_EQ(earliest_collision_portable(d.data(), 0, candidates, 4, 0.0, 20.0).time, INFINITY);
  d[1].kick_time = 0.75;
  EXPECT_NEAR(earliest_collision_portable(d.data(), 0, candidates, 4, 0.0, 20.0).time, 0.5, 1e-12);
}

TEST(PairTiming, Avx2AndPortableAgreeToTheBit) {
  if (!cpu::supports_avx2()) GTEST_SKIP() << "no AVX2 on this processor";
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(0.0, 12.0), vel(-1.0, 1.0), local(-0.3, 0.0), kick(0.0, 3.0);
  std::size_t found = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<Disk> d(16);
    for (auto& x : d) {
      x = disk(pos(rng), pos(rng), vel(rng), vel(rng), local(rng), trial % 3 == 0 ? INFINITY : kick(rng));
      x.radius = trial % 2 ? 0.5 : 0.3 + 0.2 * std::abs(vel(rng));
    }
    // Candidates of disk 0: a few others, in any order, padded with 0 to a multiple of four.
    std::vector<std::uint32_t> candidates;
    for (std::uint32_t q = 1; q < 16; ++q)
      if (rng() % 3 == 0) candidates.push_back(q);
    while (candidates.size() % 4 != 0 || candidates.empty()) candidates.push_back(0);
    const auto a = earliest_collision_portable(d.data(), 0, candidates.data(), candidates.size(), 0.1, 12.0);
    const auto b = earliest_collision_avx2(d.data(), 0, candidates.data(), candidates.size(), 0.1, 12.0);
    EXPECT_EQ(a.time, b.time) << "trial " << trial;
    if (std::isfinite(a.time)) {
      EXPECT_EQ(a.k, b.k) << "trial " << trial;
      ++found;
    }
  }
  EXPECT_GT(found, 200U);  // the case with a collision was exercised, not only "none"
}

}  // namespace granfd
