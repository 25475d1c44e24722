#pragma once
// A measured number and its standard error, and the error of the time average of a correlated
// series from its integrated autocorrelation time with Sokal's automatic window (Madras & Sokal,
// J. Stat. Phys. 50, 109 (1988); Wolff, Comput. Phys. Commun. 156, 143 (2004)):
//   SE² = C(0) · 2τ_int / n,   τ_int = ½ + Σ_{t=1}^{W} ρ(t),   W the first lag with W ≥ 6 τ_int(W),
// widened by the Student-t quantile of ν = n/(2W + 1) degrees of freedom. Both the simulator (its
// run summary) and the analysis use it, so it lives in the base layer.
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

struct TimeAverage {
  Estimate mean;               ///< error widened by the t quantile of ν; samples = ⌊ν⌋ + 1
  double tau_int = 0.5;        ///< integrated autocorrelation time, in samples
  std::size_t window = 0;      ///< Sokal's window W, in samples
  std::size_t block_size = 1;  ///< samples averaged in pairs before the sum (a long τ_int: see below)
  double degrees_of_freedom = 0;  ///< ν = n/(2W + 1), the independent windows the error rests on
  bool resolved = false;       ///< the window closed within the series and blocking agrees with it
};

/// Mean of a time series with its standard error from τ_int. Needs ≥ 2 samples (else NaN).
/// The sum runs over at most 64 lags: a series whose window does not close by then is averaged
/// in pairs (its τ_int halves in the new samples, the variance of its mean is unchanged) and
/// summed again, so the cost stays O(n) and the block stays far below τ_int. Three checks, each a
/// warning: a window that never closes (the series is shorter than ≈ 12 τ_int: the error is a
/// lower bound), a series of fewer than 15 τ_int (its τ_int is underestimated: the error may be
/// too small), and the blocking error (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989))
/// at blocks ≥ 2W with ≥ 16 blocks above it by more than three of its own standard deviations
/// (correlations slower than the window: the error is too small).
[[nodiscard]] TimeAverage time_average(std::span<const double> samples);

/// "1.2345 ± 0.0012" with the error to 2 significant digits and the value to the same decimal.
[[nodiscard]] std::string format_estimate(const Estimate& e);

}  // namespace granfd
