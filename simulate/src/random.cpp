#include "granfd/simulate/random.hpp"

namespace granfd {

namespace detail {

// Ziggurat tables for the standard normal (Marsaglia & Tsang 2000, 128 layers).
ZigguratTables::ZigguratTables() {
  const double m1 = 2147483648.0;
  double dn = 3.442619855899, tn = dn;
  const double vn = 9.91256303526217e-3;
  const double q = vn / std::exp(-0.5 * dn * dn);
  kn[0] = static_cast<std::uint32_t>((dn / q) * m1);
  kn[1] = 0;
  wn[0] = q / m1;
  wn[127] = dn / m1;
  fn[0] = 1.0;
  fn[127] = std::exp(-0.5 * dn * dn);
  for (int i = 126; i >= 1; --i) {
    dn = std::sqrt(-2.0 * std::log(vn / dn + std::exp(-0.5 * dn * dn)));
    kn[static_cast<std::size_t>(i + 1)] = static_cast<std::uint32_t>((dn / tn) * m1);
    tn = dn;
    fn[static_cast<std::size_t>(i)] = std::exp(-0.5 * dn * dn);
    wn[static_cast<std::size_t>(i)] = dn / m1;
  }
}

const ZigguratTables ziggurat;

}  // namespace detail

namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31U);
}

const detail::ZigguratTables& tables() { return detail::ziggurat; }

constexpr double tail_start = 3.442620;

}  // namespace

RandomStream::RandomStream(std::uint64_t seed, StreamPurpose purpose, std::uint64_t realization) {
  std::uint64_t x = seed;
  x = splitmix64(x) ^ (static_cast<std::uint64_t>(purpose) * 0xd1b54a32d192ed03ULL);
  x = splitmix64(x) ^ (realization * 0x8cb92ba72f3d8dd7ULL);
  for (auto& s : m_s) s = splitmix64(x);
}

void RandomStream::fill_normals(std::span<double> out) {
  if (!m_lanes_seeded) {
    std::uint64_t x = bits();
    for (auto& word : m_lanes)
      for (auto& lane : word) lane = splitmix64(x);
    m_lanes_seeded = true;
  }
  auto& s0 = m_lanes[0];
  auto& s1 = m_lanes[1];
  auto& s2 = m_lanes[2];
  auto& s3 = m_lanes[3];
  const auto& t = tables();
  std::size_t k = 0;
  std::uint64_t u[4];
  while (k < out.size()) {
    for (int l = 0; l < 4; ++l) {  // four xoshiro256++ steps side by side
      u[l] = rotl(s0[l] + s3[l], 23) + s0[l];
      const std::uint64_t tt = s1[l] << 17U;
      s2[l] ^= s0[l];
      s3[l] ^= s1[l];
      s1[l] ^= s2[l];
      s0[l] ^= s3[l];
      s2[l] ^= tt;
      s3[l] = rotl(s3[l], 45);
    }
    for (int l = 0; l < 4 && k < out.size(); ++l, ++k) {
      const auto hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(u[l]));
      const auto iz = static_cast<std::uint32_t>(u[l] >> 32U) & 127U;
      const auto magnitude = static_cast<std::uint32_t>(hz < 0 ? -static_cast<std::int64_t>(hz) : hz);
      out[k] = magnitude < t.kn[iz] ? static_cast<double>(hz) * t.wn[iz] : normal_tail_or_wedge(hz, iz);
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
    if (t.fn[iz] + uniform() * (t.fn[iz - 1] - t.fn[iz]) < std::exp(-0.5 * x * x)) return x;
    const std::uint64_t u = bits();
    hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(u));
    iz = static_cast<std::uint32_t>(u >> 32U) & 127U;
    const std::uint32_t magnitude =
        hz < 0 ? static_cast<std::uint32_t>(-static_cast<std::int64_t>(hz)) : static_cast<std::uint32_t>(hz);
    if (magnitude < t.kn[iz]) return static_cast<double>(hz) * t.wn[iz];
  }
}

}  // namespace granfd
