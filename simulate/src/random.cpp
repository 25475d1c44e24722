#include "granfd/simulate/random.hpp"

#include <algorithm>
#include <bit>

#include "cpu_features.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace granfd {

namespace detail {

// Ziggurat tables for the standard normal (Marsaglia & Tsang 2000): x_top = r, each layer of
// area v.
ZigguratTables::ZigguratTables() {
  constexpr std::size_t top = layers - 1;
  const double m1 = 2147483648.0;
  double dn = r, tn = dn;
  const double vn = v;
  const double q = vn / std::exp(-0.5 * dn * dn);
  kn[0] = std::floor((dn / q) * m1);
  kn[1] = 0;
  wn[0] = q / m1;
  wn[top] = dn / m1;
  fn[0] = 1.0;
  fn[top] = std::exp(-0.5 * dn * dn);
  for (std::size_t i = top - 1; i >= 1; --i) {
    dn = std::sqrt(-2.0 * std::log(vn / dn + std::exp(-0.5 * dn * dn)));
    kn[i + 1] = std::floor((dn / tn) * m1);
    tn = dn;
    fn[i] = std::exp(-0.5 * dn * dn);
    wn[i] = dn / m1;
  }
}

const ZigguratTables ziggurat;

bool wedge_accepts(const ZigguratTables& t, std::uint32_t iz, double ax, double y) {
  const double x_hi = t.wn[iz] * 0x1.0p31, x_lo = iz == 1 ? 0.0 : t.wn[iz - 1] * 0x1.0p31;
  const double f_hi = t.fn[iz], f_lo = t.fn[iz - 1];
  const double chord = f_lo + (f_hi - f_lo) * (ax - x_lo) / (x_hi - x_lo);
  const double tangent_lo = f_lo * (1.0 - x_lo * (ax - x_lo));
  if (x_hi <= 1.0) {
    if (y < chord) return true;
    if (y >= tangent_lo) return false;
  } else if (x_lo >= 1.0) {
    if (y >= chord) return false;
    if (y < std::max(tangent_lo, f_hi * (1.0 - x_hi * (ax - x_hi)))) return true;
  }
  return y < std::exp(-0.5 * ax * ax);
}

}  // namespace detail

namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31U);
}

const detail::ZigguratTables& tables() { return detail::ziggurat; }

constexpr double tail_start = detail::ZigguratTables::r;  // where the tail begins

}  // namespace

RandomStream::RandomStream(std::uint64_t seed, StreamPurpose purpose, std::uint64_t realization) {
  std::uint64_t x = seed;
  x = splitmix64(x) ^ (static_cast<std::uint64_t>(purpose) * 0xd1b54a32d192ed03ULL);
  x = splitmix64(x) ^ (realization * 0x8cb92ba72f3d8dd7ULL);
  for (auto& s : m_s) s = splitmix64(x);
}

void RandomStream::seed_lanes() {
  std::uint64_t x = bits();
  for (auto& word : m_lanes)
    for (auto& lane : word) lane = splitmix64(x);
  m_lanes_seeded = true;
}

// The eight sub-streams step together: lane l of group g gives out[8g + l]; the last group's
// unused lanes are drawn and dropped. Both paths compute exactly the same numbers.
struct Lanes {
  static void portable(RandomStream& r, std::span<std::uint64_t> out) {
    auto& [s0, s1, s2, s3] = r.m_lanes;
    std::uint64_t u[RandomStream::lanes];
    for (std::size_t k = 0; k < out.size(); k += RandomStream::lanes) {
      for (std::size_t l = 0; l < RandomStream::lanes; ++l) {
        u[l] = RandomStream::rotl(s0[l] + s3[l], 23) + s0[l];
        const std::uint64_t tt = s1[l] << 17U;
        s2[l] ^= s0[l];
        s3[l] ^= s1[l];
        s1[l] ^= s2[l];
        s0[l] ^= s3[l];
        s2[l] ^= tt;
        s3[l] = RandomStream::rotl(s3[l], 45);
      }
      std::copy_n(u, std::min(RandomStream::lanes, out.size() - k), out.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }

#if defined(__x86_64__) && defined(__GNUC__)
  // The eight lanes in one AVX-512 register (64-bit rotates are one instruction there).
  // GCC 12 warns inside its own AVX-512 headers (their _mm512_undefined_* placeholders).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  __attribute__((target("avx512f"))) static void avx512(RandomStream& r, std::span<std::uint64_t> out) {
    auto& lane = r.m_lanes;
    __m512i s0 = _mm512_loadu_si512(lane[0].data()), s1 = _mm512_loadu_si512(lane[1].data()),
            s2 = _mm512_loadu_si512(lane[2].data()), s3 = _mm512_loadu_si512(lane[3].data());
    for (std::size_t k = 0; k < out.size(); k += RandomStream::lanes) {
      const __m512i u = _mm512_add_epi64(_mm512_rol_epi64(_mm512_add_epi64(s0, s3), 23), s0);
      const __m512i tt = _mm512_slli_epi64(s1, 17);
      s2 = _mm512_xor_si512(s2, s0);
      s3 = _mm512_xor_si512(s3, s1);
      s1 = _mm512_xor_si512(s1, s2);
      s0 = _mm512_xor_si512(s0, s3);
      s2 = _mm512_xor_si512(s2, tt);
      s3 = _mm512_rol_epi64(s3, 45);
      const std::size_t left = out.size() - k;
      const auto valid = static_cast<__mmask8>(left >= RandomStream::lanes ? 0xFFU : (1U << left) - 1U);
      _mm512_mask_storeu_epi64(out.data() + k, valid, u);
    }
    _mm512_storeu_si512(lane[0].data(), s0), _mm512_storeu_si512(lane[1].data(), s1);
    _mm512_storeu_si512(lane[2].data(), s2), _mm512_storeu_si512(lane[3].data(), s3);
  }
#pragma GCC diagnostic pop
#else
  static void avx512(RandomStream& r, std::span<std::uint64_t> out) { portable(r, out); }
#endif
};

void RandomStream::fill_bits(std::span<std::uint64_t> out) {
  if (!m_lanes_seeded) seed_lanes();
  if (m_portable_only || !cpu::supports_avx512f())
    Lanes::portable(*this, out);
  else
    Lanes::avx512(*this, out);
}

void RandomStream::fill_normals(std::span<double> out) {
  // Through a buffer of draws in L1, a multiple of the lanes so that chunking changes nothing;
  // a draw off the ziggurat's fast path is finished at once, in index order, from the main stream.
  constexpr std::size_t chunk = 512;
  static_assert(chunk % lanes == 0);
  std::uint64_t draws[chunk];
  const auto& t = tables();
  constexpr auto mask = detail::ZigguratTables::layers - 1;
  for (std::size_t first = 0; first < out.size(); first += chunk) {
    const std::size_t n = std::min(chunk, out.size() - first);
    fill_bits({draws, n});
    double* o = out.data() + first;
    for (std::size_t k = 0; k < n; ++k) {
      const auto hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(draws[k]));
      const auto iz = static_cast<std::uint32_t>(draws[k] >> 32U) & mask;
      // hz as a double by its bits, 2⁵² + 2³¹ + hz exactly, minus 2⁵² + 2³¹: the cvtsi2sd a cast
      // compiles to merges into its register and chained every iteration to the previous one.
      // Its magnitude is compared as a double too (exactly, both are integers below 2³²).
      const double value = std::bit_cast<double>(0x4330000000000000ULL | (static_cast<std::uint32_t>(hz) ^ 0x80000000U)) -
                           (0x1.0p52 + 0x1.0p31);
      o[k] = std::abs(value) < t.kn[iz] ? value * t.wn[iz] : normal_tail_or_wedge(hz, iz);
    }
  }
}

double RandomStream::normal_tail_or_wedge(std::int32_t hz, std::uint32_t iz) {
  const auto& t = tables();
  for (;;) {
    double x = static_cast<double>(hz) * t.wn[iz];
    if (iz == 0) {  // the tail beyond r, by Marsaglia's method
      double y;
      do {
        x = -std::log(1.0 - uniform()) / tail_start;
        y = -std::log(1.0 - uniform());
      } while (y + y < x * x);
      return hz > 0 ? tail_start + x : -tail_start - x;
    }
    if (detail::wedge_accepts(t, iz, std::abs(x), t.fn[iz] + uniform() * (t.fn[iz - 1] - t.fn[iz]))) return x;
    const std::uint64_t u = bits();
    hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(u));
    iz = static_cast<std::uint32_t>(u >> 32U) & (detail::ZigguratTables::layers - 1);
    const auto value = static_cast<double>(hz);
    if (std::abs(value) < t.kn[iz]) return value * t.wn[iz];
  }
}

}  // namespace granfd
