#include "granfd/formats/peculiar_temperature.hpp"

#include <cmath>
#include <utility>

#include "granfd/formats/error.hpp"

namespace granfd {

std::optional<std::vector<double>> invert_small_matrix(std::vector<double> a, std::size_t n) {
  std::vector<double> inverse(n * n, 0.0);
  for (std::size_t s = 0; s < n; ++s) inverse[s * n + s] = 1.0;
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r * n + c]) > std::abs(a[pivot * n + c])) pivot = r;
    if (a[pivot * n + c] == 0.0) return std::nullopt;
    for (std::size_t k = 0; k < n; ++k) std::swap(a[c * n + k], a[pivot * n + k]), std::swap(inverse[c * n + k], inverse[pivot * n + k]);
    const double p = a[c * n + c];
    for (std::size_t k = 0; k < n; ++k) a[c * n + k] /= p, inverse[c * n + k] /= p;
    for (std::size_t r = 0; r < n; ++r) {
      if (r == c) continue;
      const double f = a[r * n + c];
      for (std::size_t k = 0; k < n; ++k) a[r * n + k] -= f * a[c * n + k], inverse[r * n + k] -= f * inverse[c * n + k];
    }
  }
  return inverse;
}

std::vector<double> peculiar_temperature_correction(const std::vector<std::size_t>& counts, const std::vector<double>& masses) {
  const std::size_t S = counts.size();
  double M = 0;
  for (std::size_t r = 0; r < S; ++r) M += static_cast<double>(counts[r]) * masses[r];
  std::vector<double> A(S * S);
  for (std::size_t s = 0; s < S; ++s)
    for (std::size_t r = 0; r < S; ++r)
      A[s * S + r] = (s == r ? 1.0 - 2.0 * masses[s] / M : 0.0) + masses[s] * static_cast<double>(counts[r]) * masses[r] / (M * M);
  auto inverse = invert_small_matrix(std::move(A), S);
  // A is strictly diagonally dominant for N ≥ 2 particles, hence invertible; a lone particle has
  // no peculiar velocity at all.
  if (!inverse) throw StateError("peculiar temperature: a system of one particle has no temperature relative to its centre of mass");
  return *inverse;
}

}  // namespace granfd
