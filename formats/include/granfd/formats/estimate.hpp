#pragma once
// A measured number and its standard error, and the blocking estimator of the error of a mean of
// correlated samples (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)), with the automatic
// choice of block size of Lee, Needs, Foulkes & Drummond, Phys. Rev. B 83, 245116 (2011):
// the smallest block size B = 2^k with B³ > 2 n (SE_k / SE_0)⁴. Both the simulator (its run
// summary) and the analysis use it, so it lives in the base layer.
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace granfd {

/// A number, its error bar and how far it can be trusted.
struct Estimate {
  Estimate() = default;
  Estimate(double value_, double error_, std::size_t samples_ = 0, std::string warning_ = {})
      : value(value_), error(error_), samples(samples_), warning(std::move(warning_)) {}
  double value = 0.0;
  double error = 0.0;       ///< one standard error (Student-t widened for few samples, see below)
  std::size_t samples = 0;  ///< independent samples behind the error (0: not from samples)
  std::string warning;      ///< empty when the number can be trusted, else why it cannot
  /// Its leave-one-out values θ_k over independent samples (a jackknife: files, or the origin
  /// blocks of one file), and which samples those are (`replicate_of`, e.g. "files:20"):
  /// numbers jackknifed over the same samples are combined sample by sample (propagate(), in
  /// analyze/report.hpp), so that their correlation enters the error. Empty when not from one.
  std::vector<double> replicates;
  std::string replicate_of;
};

/// The factor that turns the standard error of a mean of n independent samples into the
/// half-width of its 68.27 % interval: the Student-t quantile t_{n−1}(0.8413) (1.84 for n = 2,
/// 1.08 for n = 8, 1.01 for n = 50, → 1). Error bars from few samples are widened by it, so that
/// "value ± error" covers the truth as often as one Gaussian standard error would. NaN for n < 2.
[[nodiscard]] double student_t_factor(std::size_t samples);

/// The Student-t quantile t_{n−1}(p) of n samples (NaN for n < 2).
[[nodiscard]] double student_t_quantile(std::size_t samples, double p);

/// Mean ± widened standard error of independent samples (NaN error and a warning for fewer than 2).
/// With `over` (which samples these are, e.g. "files"), the leave-one-out means are kept as its
/// replicates, of set "over:n".
[[nodiscard]] Estimate sample_mean(std::span<const double> samples, const std::string& over = {});

/// The jackknife standard error of a statistic from its n leave-one-out values θ_k:
/// √((n−1)/n · Σ (θ_k − θ̄)²), not widened (NaN for n < 2).
[[nodiscard]] double jackknife_error(std::span<const double> leave_one_out);

/// Joins a warning onto an estimate's own ("; " between reasons).
void add_warning(Estimate& e, const std::string& why);

struct BlockingResult {
  Estimate mean;               ///< error widened by student_t_factor(blocks); samples = blocks
  std::size_t block_size = 1;  ///< samples per block at the chosen level
  std::size_t blocks = 0;      ///< number of blocks at that level
  bool plateau = false;        ///< false: too few samples to reach the criterion; the error is a lower bound
};

/// Mean of a time series with its blocking standard error. Needs ≥ 2 samples (else error = NaN).
/// Without a plateau the estimate carries a warning (its error is a lower bound).
[[nodiscard]] BlockingResult blocking_mean(std::span<const double> samples);

/// "1.2345 ± 0.0012" with the error to 2 significant digits and the value to the same decimal.
[[nodiscard]] std::string format_estimate(const Estimate& e);

}  // namespace granfd
