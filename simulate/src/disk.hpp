#pragma once
// EDMD's per-disk record (one cache line each, the hot data of events and scans) and the
// nearest periodic image of a separation.
#include <cstdint>

namespace granfd {

struct alignas(64) Disk {
  double x, y;              // position at the local time t (may be off the box by round-off)
  double vx, vy;            // velocity
  double t;                 // local time
  double kick_time;         // time of the next thermostat kick (∞: not driven)
  double radius;            // σ_s / 2 of its species
  std::uint32_t count;      // velocity changes so far: a partner's stored count tells a stale event
  std::uint16_t cx, cy;     // cell
};
static_assert(sizeof(Disk) == 64);

/// Nearest periodic image of a separation that is within one box length L (neighbour cells):
/// two selects instead of nearbyint, which is a libm call without -ffast-math; branch-free, so
/// the pair scan vectorises with it.
inline double nearest(double r, double L) {
  r = r > 0.5 * L ? r - L : r;
  return r < -0.5 * L ? r + L : r;
}

}  // namespace granfd
