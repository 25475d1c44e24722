#include "granfd/simulate/random.hpp"

namespace granfd {

namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31U);
}

// Ziggurat tables for the standard normal (Marsaglia & Tsang 2000, 128 layers).
struct ZigguratTables {
  std::array<std::uint32_t, 128> kn{};
  std::array<double, 128> wn{};
  std::array<double, 128> fn{};
  ZigguratTables() {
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
};

const ZigguratTables g_tables;  // built at load time: no guard on the hot path
const ZigguratTables& tables() { return g_tables; }

constexpr double tail_start = 3.442620;

}  // namespace

RandomStream::RandomStream(std::uint64_t seed, StreamPurpose purpose, std::uint64_t realization) {
  std::uint64_t x = seed;
  x = splitmix64(x) ^ (static_cast<std::uint64_t>(purpose) * 0xd1b54a32d192ed03ULL);
  x = splitmix64(x) ^ (realization * 0x8cb92ba72f3d8dd7ULL);
  for (auto& s : m_s) s = splitmix64(x);
}

double RandomStream::normal() {
  // The layer index takes bits other than those of the value (Doornik 2005: Marsaglia & Tsang's
  // original reuses the low bits, correlating the two).
  const std::uint64_t u = bits();
  const auto hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(u));
  const auto iz = static_cast<std::uint32_t>(u >> 32U) & 127U;
  const auto& t = tables();
  const std::uint32_t magnitude = hz < 0 ? static_cast<std::uint32_t>(-static_cast<std::int64_t>(hz)) : static_cast<std::uint32_t>(hz);
  if (magnitude < t.kn[iz]) return static_cast<double>(hz) * t.wn[iz];
  return normal_tail_or_wedge(hz, iz);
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
    const std::uint32_t magnitude = hz < 0 ? static_cast<std::uint32_t>(-static_cast<std::int64_t>(hz)) : static_cast<std::uint32_t>(hz);
    if (magnitude < t.kn[iz]) return static_cast<double>(hz) * t.wn[iz];
  }
}

}  // namespace granfd
