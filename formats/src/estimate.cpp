#include "granfd/formats/estimate.hpp"

#include <boost/accumulators/accumulators.hpp>
#include <boost/accumulators/statistics/count.hpp>
#include <boost/accumulators/statistics/mean.hpp>
#include <boost/accumulators/statistics/stats.hpp>
#include <boost/accumulators/statistics/variance.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <cstdio>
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

double student_t_quantile(std::size_t samples, double p) {
  if (samples < 2) return std::nan("");
  const boost::math::students_t t(static_cast<double>(samples - 1));
  return boost::math::quantile(t, p);
}

double student_t_factor(std::size_t samples) {
  return student_t_quantile(samples, 0.5 + 0.5 * std::erf(1.0 / std::sqrt(2.0)));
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

BlockingResult blocking_mean(std::span<const double> samples) {
  BlockingResult r;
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
  std::vector<double> level(samples.begin(), samples.end());
  std::vector<double> se;  // standard error of the mean at each blocking level
  std::vector<std::size_t> counts;
  // Two passes over each level, not MeanVariance: the sums vectorise, Welford's update (a
  // division per sample) does not, and these series are long (measured: docs/performance.md).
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
  if (se.empty()) return r;  // not reached: n ≥ 2 gives one level
  const double se0 = se.front();
  std::size_t chosen = se.size() - 1;
  r.plateau = false;
  for (std::size_t k = 0; k < se.size(); ++k) {
    const double B = std::ldexp(1.0, static_cast<int>(k));
    const double ratio = se0 > 0.0 ? se[k] / se0 : 1.0;
    if (B * B * B > 2.0 * static_cast<double>(n) * ratio * ratio * ratio * ratio) {
      chosen = k;
      r.plateau = counts[k] >= 4;
      break;
    }
  }
  r.block_size = std::size_t{1} << chosen;
  r.blocks = counts[chosen];
  r.mean.error = se[chosen] * student_t_factor(r.blocks);
  r.mean.samples = r.blocks;
  if (!r.plateau)
    r.mean.warning = "blocking reached no plateau (" + std::to_string(n) + " samples): the error is a lower bound";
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
