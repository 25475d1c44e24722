#pragma once
// A tournament tree over N slots, each holding one time, with eight-way matches: the earliest
// slot is at the root, and changing one slot's time re-plays only its path to the root,
// log₈ N matches of eight contiguous times (one cache line), with an early stop where the
// winner does not change. The event calendar of the event-driven MD keeps one event per
// particle in it (the particle's earliest), so the calendar never grows with stale events and
// its memory is fixed, about 8N·(1 + 1/7) bytes of times plus the winners' slots
// (one event per particle: Marín, Risso & Cordero, J. Comput. Phys. 109, 306 (1993); Isobe,
// Int. J. Mod. Phys. C 10, 1281 (1999)). Eight-way rather than two-way: 5 levels instead of 13
// at N = 5000 (bench_edmd).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace granfd {

class EventTree {
 public:
  struct Node {
    double time = INFINITY;
    std::uint32_t slot = 0;
  };
  static constexpr std::size_t ways = 8;  // match() is written out for eight

  explicit EventTree(std::size_t n = 0) { reset(n); }

  void reset(std::size_t n) {
    m_levels.clear();
    std::size_t width = std::max<std::size_t>(n, 1);
    // Level 0 holds the slots' times; level k + 1 the winners of eight-way matches of level k.
    for (;;) {
      Level level;
      const std::size_t padded = (width + ways - 1) / ways * ways;
      level.time.assign(padded, INFINITY);
      if (!m_levels.empty()) level.slot.assign(padded, 0);  // the leaves' slots are their places
      m_levels.push_back(std::move(level));
      if (width == 1) break;
      width = padded / ways;
    }
    rebuild();
  }

  /// The earliest slot and its time (time = ∞ when every slot is empty).
  [[nodiscard]] Node earliest() const {
    const Level& root = m_levels.back();
    return {root.time[0], root.slot.empty() ? 0U : root.slot[0]};  // one slot: the root is the leaf
  }
  [[nodiscard]] double time(std::size_t slot) const { return m_levels[0].time[slot]; }

  /// Sets one slot's time and re-plays its path to the root.
  void set(std::size_t slot, double time) {
    // Unchanged, nothing above changes: the common case of a kick between collisions when
    // kicks are much more frequent than collisions (∞ before and after: no event before the
    // disk's next kick).
    if (m_levels[0].time[slot] == time) return;
    m_levels[0].time[slot] = time;
    std::size_t k = slot;
    for (std::size_t l = 0; l + 1 < m_levels.size(); ++l) {
      const std::size_t group = k / ways;
      const Node winner = match(m_levels[l], group);
      Level& up = m_levels[l + 1];
      if (up.time[group] == winner.time && up.slot[group] == winner.slot) return;  // nothing above changes
      up.time[group] = winner.time;
      up.slot[group] = winner.slot;
      k = group;
    }
  }

  /// Asks the cache for the two lowest groups on a slot's path, which set() reads and writes
  /// (at N = 10⁶ the leaves alone are 8 MB).
  void prefetch(std::size_t slot) const {
    __builtin_prefetch(m_levels[0].time.data() + slot / ways * ways);
    if (m_levels.size() > 2) __builtin_prefetch(m_levels[1].time.data() + slot / (ways * ways) * ways);
  }

  /// Sets a slot's time without re-playing; call rebuild() after a batch of these.
  void set_without_replay(std::size_t slot, double time) { m_levels[0].time[slot] = time; }

  /// Re-plays the whole tree, O(N).
  void rebuild() {
    for (std::size_t l = 0; l + 1 < m_levels.size(); ++l) {
      Level& up = m_levels[l + 1];
      for (std::size_t g = 0; g < m_levels[l].time.size() / ways; ++g) {
        const Node winner = match(m_levels[l], g);
        up.time[g] = winner.time;
        up.slot[g] = winner.slot;
      }
    }
  }

  /// Subtracts `shift` from every time (a uniform shift keeps every match's winner).
  void shift(double shift) {
    for (auto& level : m_levels)
      for (double& t : level.time) t -= shift;
  }

 private:
  struct Level {
    std::vector<double> time;          // padded to a multiple of 8 with ∞
    std::vector<std::uint32_t> slot;   // the slot each entry stands for (empty for the leaves)
  };
  /// The earliest of entries [8g, 8g + 8) of a level (the first of equal times), without
  /// branches: which entry wins is a coin toss, and a branch per entry was the most
  /// mispredicted branch of the event-driven MD (valgrind --branch-sim).
  static Node match(const Level& level, std::size_t group) {
    const double* t = level.time.data() + group * ways;
    // Pairwise, so that the chain of dependent minima is three long, not seven.
    const double best_time = std::min(std::min(std::min(t[0], t[1]), std::min(t[2], t[3])),
                                      std::min(std::min(t[4], t[5]), std::min(t[6], t[7])));
    unsigned equal = 0;  // entries at the earliest time, as bits
    for (std::size_t k = 0; k < ways; ++k) equal |= static_cast<unsigned>(t[k] == best_time) << k;
    const std::size_t k = group * ways + static_cast<std::size_t>(std::countr_zero(equal));
    // A leaf stands for itself: no slot array to read (at N = 10⁶ another 4 MB and a cache miss
    // per replay). A padding leaf wins only when every time is ∞, and then any slot will do.
    return {best_time, level.slot.empty() ? static_cast<std::uint32_t>(k) : level.slot[k]};
  }
  std::vector<Level> m_levels;  // leaves first, the root last
};

}  // namespace granfd
