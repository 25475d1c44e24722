#include "granfd/analyze/mode_sum.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "granfd/analyze/report.hpp"

namespace granfd {

namespace {

// Linear interpolation of values at n = 1, 2, … to a real |n| in [1, size].
double at(const std::vector<double>& y, double n) {
  const double x = std::clamp(n, 1.0, static_cast<double>(y.size())) - 1.0;
  const auto i = std::min(static_cast<std::size_t>(x), y.size() - 1);
  if (i + 1 >= y.size()) return y.back();
  const double f = x - static_cast<double>(i);
  return (1 - f) * y[i] + f * y[i + 1];
}

}  // namespace

Estimate mode_sum_excess(const ModeSumInput& in, const Estimate& D, const Estimate& T, const Estimate& mu) {
  const std::size_t n_max = in.transverse.size();
  if (n_max == 0 || in.viscosity.size() != n_max || in.dimension < 2 || !(in.box > 0) || !(in.total_mass > 0))
    return Estimate(std::nan(""), std::nan(""));
  // The lattice vectors 0 < |n| ≤ n_max counted once, by their |n|² (an integer).
  const int r = static_cast<int>(n_max), d = in.dimension;
  std::vector<double> vectors_of(static_cast<std::size_t>(r * r) + 1, 0.0);  // [|n|²]
  std::vector<int> n(static_cast<std::size_t>(d), -r);
  for (;;) {
    int n2 = 0;
    for (int c : n) n2 += c * c;
    if (n2 > 0 && n2 <= r * r) vectors_of[static_cast<std::size_t>(n2)] += 1;
    std::size_t a = 0;
    while (a < n.size() && ++n[a] > r) n[a++] = -r;
    if (a == n.size()) break;
  }
  std::vector<std::pair<double, double>> shells;  // (|n|, how many vectors)
  for (std::size_t n2 = 1; n2 < vectors_of.size(); ++n2)
    if (vectors_of[n2] > 0) shells.emplace_back(std::sqrt(static_cast<double>(n2)), vectors_of[n2]);
  // x = [S_⊥(1…n_max), ν(1…n_max), D, T, μ]
  std::vector<Estimate> x(in.transverse);
  x.insert(x.end(), in.viscosity.begin(), in.viscosity.end());
  x.push_back(D), x.push_back(T), x.push_back(mu);
  const double k1 = 2 * std::numbers::pi / in.box;
  auto excess = [&](const std::vector<double>& v) {
    std::vector<double> g(n_max), nu(n_max);
    for (std::size_t m = 0; m < n_max; ++m) {
      const double nm = static_cast<double>(m + 1);
      g[m] = (v[m] - 1) * nm * nm, nu[m] = v[n_max + m];
    }
    const double Ds = v[2 * n_max], Ts = v[2 * n_max + 1], mus = v[2 * n_max + 2];
    double sum = 0;
    for (const auto& [length, count] : shells) {
      const double k2 = k1 * k1 * length * length;
      sum += count * at(g, length) / (length * length) / ((at(nu, length) + Ds) * k2);
    }
    const double dD = in.momentum_variance / (in.dimension * in.total_mass * in.total_mass) * sum;
    return dD / (Ts * mus);
  };
  Estimate e = propagate(x, excess);
  e.replicates.clear();
  return e;
}

}  // namespace granfd
