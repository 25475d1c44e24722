// The tournament tree of the event-driven MD against a brute-force minimum.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "../../simulate/src/event_tree.hpp"

namespace granfd {

namespace {

std::size_t brute_force_earliest(const std::vector<double>& times) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < times.size(); ++k)
    if (times[k] < times[best]) best = k;
  return best;
}

}  // namespace

TEST(EventTree, EarliestSlotAfterRandomUpdatesEqualsBruteForce) {
  for (const std::size_t n : {1UL, 2UL, 7UL, 64UL, 1000UL}) {
    EventTree tree(n);
    std::vector<double> times(n, INFINITY);
    std::mt19937_64 rng(n);
    std::uniform_real_distribution<double> u(0.0, 100.0);
    for (int update = 0; update < 20000; ++update) {
      const std::size_t slot = rng() % n;
      // Ties and ∞ included: a popped event is often set to ∞, and equal times do occur.
      const double t = update % 7 == 0 ? INFINITY : update % 5 == 0 ? 50.0 : u(rng);
      times[slot] = t;
      tree.set(slot, t);
      const std::size_t expected = brute_force_earliest(times);
      ASSERT_EQ(tree.earliest().time, times[expected]) << "n = " << n << ", update " << update;
      ASSERT_EQ(times[tree.earliest().slot], times[expected]);
      ASSERT_EQ(tree.time(slot), t);
    }
  }
}

TEST(EventTree, BatchSetRebuildAndShiftKeepTheOrder) {
  const std::size_t n = 300;
  EventTree tree(n);
  std::vector<double> times(n);
  std::mt19937_64 rng(5);
  for (std::size_t k = 0; k < n; ++k) {
    times[k] = static_cast<double>(rng() % 100000) * 0.01;
    tree.set_without_replay(k, times[k]);
  }
  tree.rebuild();
  EXPECT_EQ(tree.earliest().time, times[brute_force_earliest(times)]);
  tree.shift(3.0);
  EXPECT_EQ(tree.earliest().time, times[brute_force_earliest(times)] - 3.0);
  EXPECT_EQ(tree.time(17), times[17] - 3.0);
}

}  // namespace granfd
