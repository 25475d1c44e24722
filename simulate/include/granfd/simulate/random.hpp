#pragma once
// Random streams, one per purpose: the numbers a run draws depend on (seed, purpose, realization),
// never on the order in which other parts of the code draw theirs (HOOMD's habit). Generator:
// xoshiro256++ (Blackman & Vigna 2019), seeded through splitmix64; normals by the ziggurat of
// Marsaglia & Tsang, J. Stat. Softw. 5(8) (2000), 128 layers. Portable: the same seed gives the same
// numbers with every compiler and standard library (std::normal_distribution does not).
#include <array>
#include <cmath>
#include <cstdint>

namespace granfd {

/// What a stream is used for; each purpose has its own stream.
enum class StreamPurpose : std::uint64_t {
  initial_state = 1,
  thermostat = 2,
  collisions = 3,
  drag_signs = 4,
  kick_signs = 5,
};

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, StreamPurpose purpose, std::uint64_t realization);

  /// 64 uniformly random bits.
  std::uint64_t bits() {
    const std::uint64_t result = rotl(m_s[0] + m_s[3], 23) + m_s[0];
    const std::uint64_t t = m_s[1] << 17U;
    m_s[2] ^= m_s[0];
    m_s[3] ^= m_s[1];
    m_s[1] ^= m_s[2];
    m_s[0] ^= m_s[3];
    m_s[2] ^= t;
    m_s[3] = rotl(m_s[3], 45);
    return result;
  }
  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(bits() >> 11U) * 0x1.0p-53; }
  /// Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below 2⁻³² for n < 2³²).
  std::uint64_t below(std::uint64_t n) {
    return static_cast<std::uint64_t>((static_cast<unsigned __int128>(bits()) * n) >> 64U);
  }
  /// +1 or −1 with equal probability.
  int sign() { return (bits() >> 63U) != 0 ? 1 : -1; }
  /// Standard normal N(0, 1).
  double normal();

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  double normal_tail_or_wedge(std::int32_t hz, std::uint32_t iz);
  std::array<std::uint64_t, 4> m_s{};
};

}  // namespace granfd
