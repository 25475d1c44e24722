#pragma once
// A complete binary tournament tree over N slots, each holding one time: the earliest slot is
// at the root, and changing one slot's time re-plays only its path to the root, O(log N), with
// an early stop where the winner does not change. The event calendar of the event-driven MD
// keeps one event per particle in it (the particle's earliest), so the calendar never grows
// with stale events and its memory is fixed: 2P nodes of 16 bytes, P the power of two ≥ N
// (Marín, Risso & Cordero, J. Comput. Phys. 109, 306 (1993); Isobe, Int. J. Mod. Phys. C 10,
// 1281 (1999)).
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

  explicit EventTree(std::size_t n = 0) { reset(n); }

  void reset(std::size_t n) {
    m_leaves = std::bit_ceil(std::max<std::size_t>(n, 1));
    m_nodes.assign(2 * m_leaves, Node{});
    for (std::size_t k = 0; k < m_leaves; ++k) m_nodes[m_leaves + k].slot = static_cast<std::uint32_t>(k);
    rebuild();
  }

  /// The earliest slot and its time (time = ∞ when every slot is empty).
  [[nodiscard]] const Node& earliest() const { return m_nodes[1]; }
  [[nodiscard]] double time(std::size_t slot) const { return m_nodes[m_leaves + slot].time; }

  /// Sets one slot's time and re-plays its path to the root, each match a select without a
  /// branch, stopping where the winner does not change (measured with bench_edmd: both faster
  /// than a branch per match, and than always re-playing to the root).
  void set(std::size_t slot, double time) {
    std::size_t k = m_leaves + slot;
    m_nodes[k].time = time;
    while (k > 1) {
      k >>= 1U;
      const std::size_t left = 2 * k;
      const Node winner = m_nodes[left + (m_nodes[left + 1].time < m_nodes[left].time ? 1 : 0)];
      if (winner.slot == m_nodes[k].slot && winner.time == m_nodes[k].time) return;  // nothing above changes
      m_nodes[k] = winner;
    }
  }

  /// Sets a slot's time without re-playing; call rebuild() after a batch of these.
  void set_without_replay(std::size_t slot, double time) { m_nodes[m_leaves + slot].time = time; }

  /// Re-plays the whole tree, O(P).
  void rebuild() {
    for (std::size_t k = m_leaves - 1; k >= 1; --k) {
      const Node& a = m_nodes[2 * k];
      const Node& b = m_nodes[2 * k + 1];
      m_nodes[k] = b.time < a.time ? b : a;
    }
  }

  /// Subtracts `shift` from every time (a uniform shift keeps every match's winner).
  void shift(double shift) {
    for (auto& node : m_nodes) node.time -= shift;
  }

 private:
  std::size_t m_leaves = 1;  // P
  std::vector<Node> m_nodes;  // [1, 2P): node k has children 2k and 2k + 1; leaves at P + slot
};

}  // namespace granfd
