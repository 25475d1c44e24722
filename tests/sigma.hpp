#pragma once
// The one tolerance the validation tests use: an estimate within k of its own standard errors of
// the exact value (STYLE: tolerances from the error bar, never tuned).
#include <gtest/gtest.h>

#include <cmath>

/// |estimate − exact| ≤ k σ, for anything with .value and .error (granfd::Estimate).
#define EXPECT_WITHIN_SIGMA(estimate, exact, k)                           \
  EXPECT_LE(std::abs((estimate).value - (exact)), (k) * (estimate).error) \
      << "estimate " << (estimate).value << " ± " << (estimate).error << ", exact " << (exact)
