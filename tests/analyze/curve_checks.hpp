#pragma once
// A measured curve against its exact form, point by point, at 4 of its own error bars.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

#include "granfd/analyze/ensemble.hpp"

namespace granfd::test {

/// |curve(τ) − exact(τ)| ≤ 4σ at every `stride`-th lag with a finite error, and more than 3 such lags.
template <class F>
void expect_curve(const Curve& c, F exact, const char* what, std::size_t stride = 1) {
  std::size_t checked = 0;
  for (std::size_t k = 0; k < c.value.size(); k += stride) {
    if (!std::isfinite(c.error[k]) || c.error[k] == 0) continue;
    EXPECT_LE(std::abs(c.value[k] - exact(c.lag_time[k])), 4 * c.error[k])
        << what << " at τ = " << c.lag_time[k] << ": " << c.value[k] << " ± " << c.error[k] << " vs "
        << exact(c.lag_time[k]);
    ++checked;
  }
  EXPECT_GT(checked, 3U) << what;
}

}  // namespace granfd::test
