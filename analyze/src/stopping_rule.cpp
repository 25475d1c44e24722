#include "granfd/analyze/stopping_rule.hpp"

#include <algorithm>
#include <cmath>

#include "granfd/core/estimate.hpp"

namespace granfd {

std::size_t next_batch_size(std::size_t done, double shortfall, std::size_t width) {
  width = std::max<std::size_t>(width, 1);
  const double factor = std::clamp(shortfall, 1.0, 2.0);
  auto needed = static_cast<std::size_t>(std::ceil(static_cast<double>(done) * (factor - 1)));
  needed = std::max(needed, width);
  return (needed + width - 1) / width * width;
}

}  // namespace granfd

namespace granfd {

double judged_error(double error, std::size_t realizations, const std::optional<Look>& previous) {
  if (!previous || previous->realizations < 2 || realizations < 2 || !std::isfinite(previous->error)) return error;
  const double then = static_cast<double>(previous->realizations), now = static_cast<double>(realizations);
  const double predicted = previous->error * std::sqrt(then / now) * student_t_factor(realizations) /
                           student_t_factor(previous->realizations);
  return std::max(error, predicted);
}

}  // namespace granfd
