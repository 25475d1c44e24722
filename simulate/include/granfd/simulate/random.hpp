#pragma once
// Random streams, one per purpose: the numbers a run draws depend on (seed, purpose, realization),
// never on the order in which other parts of the code draw theirs (HOOMD's habit). Generator:
// xoshiro256++ (Blackman & Vigna 2019), seeded through splitmix64; normals by the ziggurat of
// Marsaglia & Tsang, J. Stat. Softw. 5(8) (2000), 512 layers. Portable: the same seed gives the same
// numbers with every compiler and standard library (std::normal_distribution does not).
#include <array>
#include <cmath>
#include <cstdint>
#include <span>

namespace granfd {

namespace detail {
/// Ziggurat tables (random.cpp), built at load time. 512 layers rather than Marsaglia & Tsang's
/// 128: the slow path (wedge or tail, a mispredicted branch and often an exp) is taken by 0.8 %
/// of the draws instead of 2.8 % (all of the top layer's among them).
struct ZigguratTables {
  static constexpr std::uint32_t layers = 512;
  /// x of the base layer's edge, where the tail begins, and the area of every layer: r solved
  /// (bisection in double precision) so that the 512 layers of equal area v = r f(r) + ∫_r^∞ f
  /// close at the top, f(x) = e^{−x²/2}; the top layer's area is then v to 2·10⁻¹².
  static constexpr double r = 3.852046150368391;
  static constexpr double v = 2.456766351541357e-3;
  std::array<double, layers> kn{};  // 2³¹ x_{i−1}/x_i, rounded down: an integer, compared as a double
  std::array<double, layers> wn{};
  std::array<double, layers> fn{};
  ZigguratTables();
};
extern const ZigguratTables ziggurat;
/// Whether the point (|x|, y) of the wedge of layer iz ≥ 1 (|x| in [x_{iz−1}, x_{iz}], y in
/// [f(x_{iz}), f(x_{iz−1})]) lies below f(x) = e^{−x²/2}. Most points are told without the exp
/// by a squeeze: f is concave for |x| < 1, where the chord lies below it and the tangent at
/// x_{iz−1} above, and convex beyond, where the chord lies above it and the tangents below (the
/// exp was half of the slow path's time, bench_dsmc).
bool wedge_accepts(const ZigguratTables& t, std::uint32_t iz, double ax, double y);
}  // namespace detail

/// What a stream is used for; each purpose has its own stream.
enum class StreamPurpose : std::uint64_t {
  initial_state = 1,
  thermostat = 2,
  collisions = 3,
  drag_signs = 4,
  kick_signs = 5,
  position_noise = 6,  ///< the free flight's N2 (thermostat: its N1 and the EDMD kicks)
  placement = 7,       ///< EDMD's non-overlapping initial positions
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
  double uniform() { return uniform(bits()); }
  /// The same from 64 given random bits (draws made in a batch by fill_bits).
  static double uniform(std::uint64_t random_bits) { return static_cast<double>(random_bits >> 11U) * 0x1.0p-53; }
  /// Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below n·2⁻⁶⁴).
  std::uint64_t below(std::uint64_t n) { return below(bits(), n); }
  /// The same from 64 given random bits (draws made in a batch by fill_bits).
  static std::uint64_t below(std::uint64_t random_bits, std::uint64_t n) {
    __extension__ using u128 = unsigned __int128;  // GCC and Clang; the high half of a 64×64 product
    return static_cast<std::uint64_t>((static_cast<u128>(random_bits) * n) >> 64U);
  }
  /// +1 or −1 with equal probability.
  int sign() { return (bits() >> 63U) != 0 ? 1 : -1; }
  /// Fills `out` with 64-bit draws from eight interleaved sub-streams (seeded from this one),
  /// stepped together, in one AVX-512 register where the processor has it: several times the
  /// rate of bits() in a loop. Portable: the same stream state gives the same numbers on every
  /// processor (the vector path computes exactly what the portable one does).
  void fill_bits(std::span<std::uint64_t> out);
  /// Fills `out` with standard normals by the ziggurat, from fill_bits' draws (one each).
  void fill_normals(std::span<double> out);
  /// Never take the vector path (tests compare the two).
  void use_portable_path_only() { m_portable_only = true; }

  /// Standard normal N(0, 1). The fast path (99.2 % of draws) is inline: one 64-bit draw, the
  /// layer index from other bits than the value (Doornik 2005: the original reuses them).
  double normal() {
    const std::uint64_t u = bits();
    const auto hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(u));
    const auto iz = static_cast<std::uint32_t>(u >> 32U) & (detail::ZigguratTables::layers - 1);
    const auto value = static_cast<double>(hz);
    if (std::abs(value) < detail::ziggurat.kn[iz]) return value * detail::ziggurat.wn[iz];
    return normal_tail_or_wedge(hz, iz);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static constexpr std::size_t lanes = 8;
  std::array<std::array<std::uint64_t, lanes>, 4> m_lanes{};  // fill_bits' sub-streams, [state word][lane]
  bool m_lanes_seeded = false;
  bool m_portable_only = false;
  void seed_lanes();
  friend struct Lanes;
  double normal_tail_or_wedge(std::int32_t hz, std::uint32_t iz);
  std::array<std::uint64_t, 4> m_s{};
};

}  // namespace granfd
