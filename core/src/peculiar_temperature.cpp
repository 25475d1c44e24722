#include "granfd/core/peculiar_temperature.hpp"

#include <Eigen/LU>
#include <cmath>

#include "granfd/core/error.hpp"

namespace granfd {

std::vector<double> peculiar_temperature_correction(const std::vector<std::size_t>& all_counts,
                                                    const std::vector<double>& masses,
                                                    const std::vector<int>& test_particles) {
  const std::size_t S = all_counts.size();
  auto outside = [&](std::size_t s) { return s < test_particles.size() && test_particles[s] != 0; };
  std::vector<std::size_t> counts = all_counts;  // of the centre of mass
  for (std::size_t s = 0; s < S; ++s)
    if (outside(s)) counts[s] = 0;
  double M = 0;
  for (std::size_t r = 0; r < S; ++r) M += static_cast<double>(counts[r]) * masses[r];
  const auto n = static_cast<Eigen::Index>(S);
  Eigen::MatrixXd A(n, n);
  for (Eigen::Index s = 0; s < n; ++s)
    for (Eigen::Index r = 0; r < n; ++r) {
      const auto us = static_cast<std::size_t>(s), ur = static_cast<std::size_t>(r);
      A(s, r) = outside(us) ? (s == r ? 1.0 : 0.0)
                            : (s == r ? 1.0 - 2.0 * masses[us] / M : 0.0) +
                                  masses[us] * static_cast<double>(counts[ur]) * masses[ur] / (M * M);
    }
  // A is strictly diagonally dominant for N ≥ 2 particles, hence invertible; a lone particle has
  // no peculiar velocity at all.
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (!lu.isInvertible())
    throw StateError("peculiar temperature: a system of one particle has no temperature relative to its centre of mass");
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> inverse = lu.inverse();
  return {inverse.data(), inverse.data() + inverse.size()};
}

}  // namespace granfd
