#pragma once
// A measured number and its standard error, and the blocking estimator of the error of a mean of
// correlated samples (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)), with the automatic
// choice of block size of Lee, Needs, Foulkes & Drummond, Phys. Rev. B 83, 245116 (2011):
// the smallest block size B = 2^k with B³ > 2 n (SE_k / SE_0)⁴. Both the simulator (its run
// summary) and the analysis use it, so it lives in the base layer.
#include <cstddef>
#include <span>
#include <string>

namespace granfd {

struct Estimate {
  double value = 0.0;
  double error = 0.0;  ///< one standard error
};

struct BlockingResult {
  Estimate mean;
  std::size_t block_size = 1;  ///< samples per block at the chosen level
  std::size_t blocks = 0;      ///< number of blocks at that level
  bool plateau = false;        ///< false: too few samples to reach the criterion; the error is a lower bound
};

/// Mean of a time series with its blocking standard error. Needs ≥ 2 samples (else error = NaN).
[[nodiscard]] BlockingResult blocking_mean(std::span<const double> samples);

/// "1.2345 ± 0.0012" with the error to 2 significant digits and the value to the same decimal.
[[nodiscard]] std::string format_estimate(const Estimate& e);

}  // namespace granfd
