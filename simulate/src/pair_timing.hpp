#pragma once
// When disk p first meets one of its candidate partners: the inner loop of EDMD's prediction,
// on the disks' records (disk.hpp), in two implementations of the same arithmetic in the same
// order, so with the same result to the bit: four candidates per AVX2 instruction, and the
// portable one (test_pair_timing.cpp compares them).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "disk.hpp"

namespace granfd {

struct EarliestCollision {
  double time = INFINITY;  ///< ∞: none before the first of the two disks' next kicks
  std::size_t k = 0;       ///< its position in the candidate list
};

/// The earliest collision of disk p (of `disks`, positions advanced lazily to `now`) with
/// candidates[0, n) (n a multiple of four, padded with p, which never meets itself) in a periodic
/// square box of side `box`; the first of equal times. A collision after either disk's next kick
/// is not reported (the kick re-predicts); a pair overlapping by round-off and approaching
/// collides at `now`.
[[nodiscard]] EarliestCollision earliest_collision_portable(const Disk* disks, std::size_t p,
                                                            const std::uint32_t* candidates, std::size_t n,
                                                            double now, double box);
/// The same with AVX2; the portable one where the compiler cannot target AVX2. Call it only on
/// a processor that has AVX2 (cpu::supports_avx2()).
[[nodiscard]] EarliestCollision earliest_collision_avx2(const Disk* disks, std::size_t p,
                                                        const std::uint32_t* candidates, std::size_t n, double now,
                                                        double box);

}  // namespace granfd
