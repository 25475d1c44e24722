#include "granfd/core/estimate.hpp"

#include <boost/accumulators/accumulators.hpp>
#include <boost/accumulators/statistics/count.hpp>
#include <boost/accumulators/statistics/mean.hpp>
#include <boost/accumulators/statistics/stats.hpp>
#include <boost/accumulators/statistics/variance.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

namespace granfd {

namespace {

namespace acc = boost::accumulators;

// Streaming mean and variance (Boost.Accumulators; Welford's update, one pass, stable where the
// samples differ little against their mean, as leave-one-out estimates do).
struct MeanVariance {
  acc::accumulator_set<double, acc::stats<acc::tag::count, acc::tag::mean, acc::tag::variance>> set;
  void add(double x) { set(x); }
  [[nodiscard]] std::size_t n() const { return acc::count(set); }
  [[nodiscard]] double mean() const { return acc::mean(set); }
  /// The unbiased sample variance, Σ(x − x̄)²/(n − 1).
  [[nodiscard]] double sample_variance() const {
    const auto k = static_cast<double>(n());
    return acc::variance(set) * k / (k - 1);
  }
};

}  // namespace

namespace {

// t_ν(0.8413): the half-width of a 68.27 % interval in standard errors, for ν (possibly
// fractional) degrees of freedom.
double one_sigma_t(double degrees_of_freedom) {
  const boost::math::students_t t(degrees_of_freedom);
  return boost::math::quantile(t, 0.5 + 0.5 * std::erf(1.0 / std::sqrt(2.0)));
}

}  // namespace

double student_t_quantile(std::size_t samples, double p) {
  if (samples < 2) return std::nan("");
  const boost::math::students_t t(static_cast<double>(samples - 1));
  return boost::math::quantile(t, p);
}

double student_t_factor(std::size_t samples) {
  return samples < 2 ? std::nan("") : one_sigma_t(static_cast<double>(samples - 1));
}

Estimate sample_mean(std::span<const double> samples, const std::string& over) {
  Estimate e{std::nan(""), std::nan(""), samples.size(), {}};
  if (samples.empty()) {
    e.warning = "no sample";
    return e;
  }
  MeanVariance stats;
  for (double x : samples) stats.add(x);
  e.value = stats.mean();
  if (samples.size() < 2) {
    e.warning = "one sample: no error bar";
    return e;
  }
  e.error = student_t_factor(samples.size()) * std::sqrt(stats.sample_variance() / static_cast<double>(samples.size()));
  if (!over.empty()) {
    const double n = static_cast<double>(samples.size()), sum = e.value * n;
    for (double x : samples) e.replicates.push_back((sum - x) / (n - 1));
    e.replicate_of = over + ":" + std::to_string(samples.size());
  }
  return e;
}

double jackknife_error(std::span<const double> leave_one_out) {
  const std::size_t n = leave_one_out.size();
  if (n < 2) return std::nan("");
  MeanVariance stats;
  for (double x : leave_one_out) stats.add(x);
  // Σ(x − x̄)² (n − 1)/n = sample variance · (n − 1)²/n.
  const auto k = static_cast<double>(n);
  return std::sqrt(stats.sample_variance() * (k - 1) * (k - 1) / k);
}

void add_warning(Estimate& e, const std::string& why) {
  if (why.empty() || e.warning.find(why) != std::string::npos) return;
  e.warning += (e.warning.empty() ? "" : "; ") + why;
}

namespace {

// The standard error of the mean at each blocking level k (blocks of 2^k samples), and the
// number of blocks there. Two passes over each level, not MeanVariance: the sums vectorise,
// Welford's update (a division per sample) does not, and these series are long.
void blocking_levels(std::span<const double> samples, std::vector<double>& se, std::vector<std::size_t>& counts) {
  std::vector<double> level(samples.begin(), samples.end());
  while (level.size() >= 2) {
    double m = 0.0, m2 = 0.0;
    for (double x : level) m += x;
    m /= static_cast<double>(level.size());
    for (double x : level) m2 += (x - m) * (x - m);
    se.push_back(std::sqrt(m2 / static_cast<double>(level.size() - 1) / static_cast<double>(level.size())));
    counts.push_back(level.size());
    std::vector<double> next(level.size() / 2);
    for (std::size_t k = 0; k < next.size(); ++k) next[k] = 0.5 * (level[2 * k] + level[2 * k + 1]);
    level.swap(next);
  }
}

}  // namespace

TimeAverage time_average(std::span<const double> samples) {
  TimeAverage r;
  const std::size_t n = samples.size();
  if (n == 0) {
    r.mean = {std::nan(""), std::nan(""), 0, "no sample"};
    return r;
  }
  double sum = 0.0;
  for (double x : samples) sum += x;
  r.mean.value = sum / static_cast<double>(n);
  if (n < 2) {
    r.mean.error = std::nan("");
    r.mean.samples = n;
    r.mean.warning = "one sample: no error bar";
    return r;
  }
  // Madras & Sokal's c = 6: the window's truncation bias e^{−6} for an exponential decay, against
  // a noise in τ_int growing as √(W/n).
  constexpr double c = 6.0;
  constexpr std::size_t max_lag = 64;
  std::vector<double> level(samples.begin(), samples.end()), y;
  double variance = 0.0, tau = 0.5;
  std::size_t window = 0;
  bool closed = false;
  for (;;) {
    const std::size_t m = level.size();
    const double mean = std::accumulate(level.begin(), level.end(), 0.0) / static_cast<double>(m);
    y.resize(m);
    for (std::size_t i = 0; i < m; ++i) y[i] = level[i] - mean;
    variance = std::inner_product(y.begin(), y.end(), y.begin(), 0.0) / static_cast<double>(m);
    tau = 0.5;
    window = 0;
    const std::size_t lags = std::min(max_lag, m - 1);
    for (std::size_t t = 1; t <= lags && variance > 0.0; ++t) {
      tau += std::inner_product(y.begin(), y.end() - static_cast<std::ptrdiff_t>(t), y.begin() + static_cast<std::ptrdiff_t>(t), 0.0) /
             (static_cast<double>(m) * variance);
      window = t;
      if (static_cast<double>(t) >= c * tau) {
        closed = true;
        break;
      }
    }
    if (variance <= 0.0) closed = true, window = 0, tau = 0.5;
    if (closed || m < 32) break;
    std::vector<double> next(m / 2);
    for (std::size_t k = 0; k < next.size(); ++k) next[k] = 0.5 * (level[2 * k] + level[2 * k + 1]);
    level.swap(next);
    r.block_size *= 2;
  }
  const auto m = static_cast<double>(level.size());
  tau = std::max(tau, 0.5);  // a negative sum: anticorrelated or pure noise; never below white noise
  const double se = std::sqrt(variance * 2.0 * tau / m);
  r.tau_int = tau * static_cast<double>(r.block_size);
  r.window = window * r.block_size;
  r.degrees_of_freedom = std::max(1.0, m / (2.0 * static_cast<double>(window) + 1.0));
  r.mean.samples = static_cast<std::size_t>(r.degrees_of_freedom) + 1;
  r.mean.error = se * one_sigma_t(r.degrees_of_freedom);
  r.resolved = closed;
  if (!closed)
    add_warning(r.mean, "the autocorrelation window did not close in " + std::to_string(n) +
                            " samples (shorter than about 12 correlation times): the error is a lower bound");
  // A short series underestimates its own τ_int (the mean it subtracts absorbs the slow part):
  // measured on AR(1) series, the error covers 65 % at n = 20 τ_int, 60 % at 10, 41 % at 2.5.
  constexpr double min_span = 15.0;
  const double span = static_cast<double>(n) / r.tau_int;
  if (closed && span < min_span) {
    r.resolved = false;
    char text[256];
    std::snprintf(text, sizeof text,
                  "the series spans only %.3g integrated autocorrelation times (tau_int = %.3g of %zu samples; "
                  "fewer than %g): too short to know its own error, which may be too small",
                  span, r.tau_int, n, min_span);
    add_warning(r.mean, text);
  }
  std::vector<double> block_se;
  std::vector<std::size_t> counts;
  blocking_levels(samples, block_se, counts);
  for (std::size_t k = 0; r.resolved && k < block_se.size(); ++k) {
    const std::size_t B = std::size_t{1} << k;
    if (B < 2 * std::max<std::size_t>(r.window, 1) || counts[k] < 16) continue;
    if (block_se[k] > se * (1.0 + 3.0 / std::sqrt(2.0 * static_cast<double>(counts[k] - 1)))) {
      r.resolved = false;
      char text[96];
      std::snprintf(text, sizeof text, "%.3g against %.3g", block_se[k], se);
      add_warning(r.mean, "blocks of " + std::to_string(B) + " samples give a larger error (" + text +
                              "): correlations slower than the window, the error is too small");
      break;
    }
  }
  return r;
}

std::string format_estimate(const Estimate& e) {
  char buffer[64];
  if (!std::isfinite(e.error) || e.error <= 0.0) {
    std::snprintf(buffer, sizeof buffer, "%.6g ± %s", e.value, std::isfinite(e.error) ? "0" : "?");
    return buffer;
  }
  const int decimals = std::max(0, 1 - static_cast<int>(std::floor(std::log10(e.error))));
  std::snprintf(buffer, sizeof buffer, "%.*f ± %.*f", decimals, e.value, decimals, e.error);
  return buffer;
}

}  // namespace granfd
