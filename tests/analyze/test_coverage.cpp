// Error bars that cover at their nominal rate, on synthetic data with known answers: the ratio
// and the difference of two correlated estimates of the same samples (D_s and μ_s of one set of
// files: propagate()'s joint jackknife), over many independent repeats.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>
#include <random>

#include "granfd/analyze/report.hpp"
#include "granfd/analyze/stopping_rule.hpp"
#include "granfd/core/estimate.hpp"

namespace granfd {

namespace {

// Over `repeats` repeats: n samples of a pair (a, b) with means (ma, mb), standard deviations
// (sa, sb) and correlation r, each mean an Estimate of the samples "files"; f(a, b) propagated;
// the share of repeats whose interval f ± error holds f(ma, mb).
double coverage_of(double r, const std::function<double(const std::vector<double>&)>& f, bool joint,
                   double* printed_over_spread) {
  const std::size_t repeats = 2000, n = 10;
  const double ma = 2.0, mb = 4.0, sa = 0.2, sb = 0.3;
  std::mt19937_64 rng(20261218);
  std::normal_distribution<double> normal;
  const double truth = f({ma, mb});
  std::size_t covered = 0;
  double sum_error = 0, sum = 0, sum2 = 0;
  for (std::size_t k = 0; k < repeats; ++k) {
    std::vector<double> a(n), b(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double z1 = normal(rng), z2 = normal(rng);
      a[i] = ma + sa * z1;
      b[i] = mb + sb * (r * z1 + std::sqrt(1 - r * r) * z2);
    }
    const Estimate A = sample_mean(a, joint ? "files" : ""), B = sample_mean(b, joint ? "files" : "");
    const Estimate q = propagate({A, B}, f);
    covered += std::abs(q.value - truth) <= q.error ? 1 : 0;
    sum_error += q.error, sum += q.value, sum2 += q.value * q.value;
  }
  const double mean = sum / repeats, spread = std::sqrt((sum2 - repeats * mean * mean) / (repeats - 1));
  *printed_over_spread = sum_error / repeats / spread;
  return static_cast<double>(covered) / repeats;
}

// Four binomial standard errors of a 68.27 % coverage over 2000 repeats: 4.2 %.
constexpr double nominal = 0.6827;
const double tolerance = 4 * std::sqrt(nominal * (1 - nominal) / 2000);

}  // namespace

TEST(Coverage, TheRatioOfTwoCorrelatedEstimatesCoversAtTheNominalRate) {
  auto ratio = [](const std::vector<double>& v) { return v[0] / v[1]; };
  for (const double r : {0.0, 0.7, -0.5}) {
    double width = 0;
    const double c = coverage_of(r, ratio, true, &width);
    EXPECT_NEAR(c, nominal, tolerance) << "r = " << r;
    EXPECT_NEAR(width, 1.0, 0.1) << "r = " << r;
  }
  // The same pairs propagated as independent (no common samples declared): too wide for r > 0,
  // the fault the joint jackknife removes (B's Einstein ratio of the quickstart: 1.62 times).
  double width = 0;
  const double c = coverage_of(0.7, ratio, false, &width);
  EXPECT_GT(c, nominal + tolerance);
  EXPECT_GT(width, 1.3);
}

TEST(Coverage, TheDifferenceOfTwoCorrelatedEstimatesCoversAtTheNominalRate) {
  auto difference = [](const std::vector<double>& v) { return v[1] - v[0]; };  // T − D/μ, say
  for (const double r : {0.7, -0.5}) {
    double width = 0;
    const double c = coverage_of(r, difference, true, &width);
    EXPECT_NEAR(c, nominal, tolerance) << "r = " << r;
    EXPECT_NEAR(width, 1.0, 0.1) << "r = " << r;
  }
}

TEST(Coverage, AnInputOfOtherSamplesEntersAsIndependent) {
  // A of the samples "files", B of "kicks": B is propagated linearly, A by its replicates, and
  // the result keeps no replicates (it depends on samples of two sets).
  const Estimate A = sample_mean(std::vector<double>{1.0, 1.2, 0.9, 1.1}, "files");
  const Estimate B = sample_mean(std::vector<double>{2.0, 2.4, 1.8}, "kicks");
  const Estimate q = propagate({A, B}, [](const std::vector<double>& v) { return v[0] * v[1]; });
  const double expected = std::sqrt(std::pow(B.value * A.error, 2) + std::pow(A.value * B.error, 2));
  EXPECT_NEAR(q.error, expected, 1e-3 * expected);
  EXPECT_TRUE(q.replicates.empty());
  // Of one set alone, the result carries the set's replicates (a ratio of ratios chains).
  const Estimate A2 = sample_mean(std::vector<double>{3.0, 3.1, 2.8, 3.3}, "files");
  const Estimate p = propagate({A, A2}, [](const std::vector<double>& v) { return v[0] / v[1]; });
  EXPECT_EQ(p.replicate_of, "files:4");
  EXPECT_EQ(p.replicates.size(), 4U);
}

}  // namespace granfd

namespace granfd {

namespace {

struct SeriesCoverage {
  double all = 0, unflagged = 0, width = 0;  // coverage, coverage of the unwarned, mean error / exact
  std::size_t flagged = 0;
};

// Over 2000 repeats, the time average of n samples of a stationary Gaussian series, the sum of
// AR(1) processes of integrated autocorrelation times taus[j] and variances weights[j] (mean 0):
// how often time_average's interval holds 0, and its mean error against the exact standard error
// of the mean, √(Σ_t (1 − |t|/n) C(t) / n).
SeriesCoverage series_coverage(std::size_t n, const std::vector<double>& taus, const std::vector<double>& weights) {
  const std::size_t repeats = 2000;
  std::mt19937_64 rng(20261224);
  std::normal_distribution<double> normal;
  std::vector<double> phi;
  for (double tau : taus) phi.push_back((2 * tau - 1) / (2 * tau + 1));
  double exact2 = 0;
  for (std::size_t j = 0; j < taus.size(); ++j) {
    double s = 1, p = 1;
    for (std::size_t t = 1; t < n; ++t)
      p *= phi[j], s += 2 * (1 - static_cast<double>(t) / static_cast<double>(n)) * p;
    exact2 += weights[j] * s / static_cast<double>(n);
  }
  const double exact = std::sqrt(exact2);
  SeriesCoverage c;
  std::size_t covered = 0, covered_unflagged = 0;
  std::vector<double> x(n);
  for (std::size_t k = 0; k < repeats; ++k) {
    std::fill(x.begin(), x.end(), 0.0);
    for (std::size_t j = 0; j < taus.size(); ++j) {
      double y = normal(rng);  // stationary start
      const double kick = std::sqrt(1 - phi[j] * phi[j]), scale = std::sqrt(weights[j]);
      for (std::size_t t = 0; t < n; ++t) {
        if (t > 0) y = phi[j] * y + kick * normal(rng);
        x[t] += scale * y;
      }
    }
    const TimeAverage r = time_average(x);
    const bool in = std::abs(r.mean.value) <= r.mean.error;
    covered += in ? 1 : 0;
    if (r.mean.warning.empty())
      covered_unflagged += in ? 1 : 0;
    else
      ++c.flagged;
    c.width += r.mean.error / exact;
  }
  c.all = static_cast<double>(covered) / repeats;
  c.unflagged = static_cast<double>(covered_unflagged) / static_cast<double>(repeats - c.flagged);
  c.width /= repeats;
  return c;
}

}  // namespace

// md-mixture's T_s series: 4000 frames, τ_int ≈ 56 frames. Lee et al.'s blocking criterion
// declared a plateau in 69 % of such runs, and those covered 59 % with 0.87 of the true error
// (the plateau is declared when the error happens to be low); the other runs, flagged, covered 88 %.
TEST(Coverage, TheTimeAverageOfAStronglyCorrelatedSeriesCoversAtTheNominalRate) {
  const SeriesCoverage c = series_coverage(4000, {56}, {1});
  EXPECT_NEAR(c.all, nominal, tolerance);
  EXPECT_NEAR(c.unflagged, nominal, tolerance);
  EXPECT_GE(c.width, 0.95);  // widened by the t quantile of ν ≈ 7 degrees of freedom (1.08)
  EXPECT_LE(c.width, 1.15);
  EXPECT_LT(c.flagged, 100u);
}

// Two time scales, a fast one (τ = 5) and a slow one (τ = 150) of equal weight, τ_int = 77.5.
TEST(Coverage, TheTimeAverageOfATwoTimeScaleSeriesCoversAtTheNominalRate) {
  const SeriesCoverage c = series_coverage(4000, {5, 150}, {0.5, 0.5});
  EXPECT_NEAR(c.unflagged, nominal, tolerance);
  EXPECT_GE(c.width, 0.9);
  EXPECT_LE(c.width, 1.15);
}

// Weakly correlated (τ_int = 2): no block of pairs, many windows, the plain error.
TEST(Coverage, TheTimeAverageOfAWeaklyCorrelatedSeriesCoversAtTheNominalRate) {
  const SeriesCoverage c = series_coverage(4000, {2}, {1});
  EXPECT_NEAR(c.all, nominal, tolerance);
  EXPECT_NEAR(c.width, 1.0, 0.05);
}

// A series far shorter than its correlation time (τ_int = 400 in 1000 samples: the error covers
// 41 % with 0.55 of the exact width) underestimates its τ_int, the more so the shorter it looks;
// no test on one run can tell which runs are wrong; the regime is flagged in over 30 % of them
// (42 % measured: the runs whose τ_int looks long enough escape the flag).
// Longer series (md-mixture's T_B: τ_int ≈ 86 of 4000 samples) almost never.
TEST(Coverage, ASeriesShorterThanItsCorrelationTimeSaysSoInMostRuns) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  const auto flagged_share = [&](double tau, std::size_t n) {
    const double phi = (2 * tau - 1) / (2 * tau + 1);
    std::size_t flagged = 0;
    for (int k = 0; k < 400; ++k) {
      std::vector<double> x(n);
      double y = normal(rng);
      for (double& v : x) v = y = phi * y + std::sqrt(1 - phi * phi) * normal(rng);
      const TimeAverage r = time_average(x);
      EXPECT_EQ(r.resolved, r.mean.warning.empty()) << r.mean.warning;
      flagged += r.resolved ? 0 : 1;
    }
    return static_cast<double>(flagged) / 400;
  };
  EXPECT_GT(flagged_share(400, 1000), 0.3);
  EXPECT_LT(flagged_share(86, 4000), 0.02);
}

}  // namespace granfd

namespace granfd {

namespace {

// Over 2000 repeats of measure's rule on standard Gaussian samples (one per realization): start
// with `first` realizations, analyse (mean ± Student-t widened error), stop when the error is at
// most `goal`, else add next_batch_size() more. The share of repeats whose final interval holds
// 0, and the mean printed error over the final means' spread.
void stopping_rule_coverage(double goal, std::size_t width, double* coverage, double* printed_over_spread,
                            double* mean_count) {
  const std::size_t repeats = 2000, first = 8;
  std::mt19937_64 rng(20261224 + width);
  std::normal_distribution<double> normal;
  std::size_t covered = 0;
  double sum_error = 0, sum = 0, sum2 = 0, count = 0;
  for (std::size_t k = 0; k < repeats; ++k) {
    std::vector<double> x;
    std::size_t batch = (first + width - 1) / width * width;
    Estimate e;
    std::optional<Look> previous;
    for (;;) {
      for (std::size_t i = 0; i < batch; ++i) x.push_back(normal(rng));
      e = sample_mean(x);
      const double judged = judged_error(e.error, x.size(), previous);
      if (judged <= goal) break;
      previous = Look{e.error, x.size()};
      batch = next_batch_size(x.size(), (judged / goal) * (judged / goal), width);
    }
    covered += std::abs(e.value) <= e.error ? 1 : 0;
    sum_error += e.error, sum += e.value, sum2 += e.value * e.value;
    count += static_cast<double>(x.size());
  }
  const double mean = sum / repeats;
  *coverage = static_cast<double>(covered) / repeats;
  *printed_over_spread = sum_error / repeats / std::sqrt((sum2 - repeats * mean * mean) / (repeats - 1));
  *mean_count = count / repeats;
}

}  // namespace

// Stopping on its own error estimate is optional stopping: a look whose error happens to be low
// stops the run. Judged by one look, the final interval covered 63 % at n ≈ 26 (goal 0.2, width
// 1); judged by two looks (stopping_rule.hpp) it covers at the nominal rate whatever the width
// (--jobs × ranks). The mean printed error stays 0.89 of the final means' spread at n ≈ 30 (their
// distribution, a mixture over stopping times, has wider tails than one Gaussian); 0.95–1.0 at
// n ≥ 100.
TEST(Coverage, TheStoppingRuleKeepsTheCoverageOfItsFinalInterval) {
  for (const double goal : {0.2, 0.1, 0.05})
    for (const std::size_t width : {1u, 2u, 8u}) {
      double coverage = 0, width_ratio = 0, n = 0;
      stopping_rule_coverage(goal, width, &coverage, &width_ratio, &n);
      EXPECT_NEAR(coverage, nominal, tolerance) << "goal " << goal << ", width " << width << ", n " << n;
      EXPECT_GE(width_ratio, 0.85) << "goal " << goal << ", width " << width << ", n " << n;
      EXPECT_LE(width_ratio, 1.15) << "goal " << goal << ", width " << width << ", n " << n;
    }
}

TEST(StoppingRule, TheNextBatchAtMostDoublesAndFillsTheCores) {
  EXPECT_EQ(next_batch_size(8, 4.0, 1), 8u);    // needs ×4: doubles
  EXPECT_EQ(next_batch_size(8, 1.3, 1), 3u);    // ⌈8 · 0.3⌉
  EXPECT_EQ(next_batch_size(8, 1.3, 2), 4u);    // in whole pairs
  EXPECT_EQ(next_batch_size(8, 1.01, 4), 4u);   // at least one per core
  EXPECT_EQ(next_batch_size(100, 1.0, 1), 1u);  // met but asked again: one more
}

}  // namespace granfd

namespace granfd {

TEST(Coverage, NeighbouringOriginBlocksCorrelateAsTheOverlapOfTheirWindowsSays) {
  // The correction fitted_slope makes for the origin blocks of one file rests on this: for a
  // Brownian path (increments N(0, 1)), the MSD at lag τ from the origins of block k (pairs
  // reaching into block k + 1) and that of block k + 1 correlate by τ/(8L − 2τ). 4000 paths of 8
  // blocks of L = 250 origins: 28000 neighbouring pairs, the correlation's error 1/√28000 = 0.006.
  const std::size_t L = 250, K = 8, paths = 4000;
  std::mt19937_64 rng(20261224);
  std::normal_distribution<double> normal;
  for (const std::size_t tau : {std::size_t{62}, std::size_t{125}}) {
    std::vector<double> x(K * L + tau + 1);
    double s1 = 0, s2 = 0, s11 = 0, s22 = 0, s12 = 0, n = 0;
    for (std::size_t p = 0; p < paths; ++p) {
      x[0] = 0;
      for (std::size_t t = 1; t < x.size(); ++t) x[t] = x[t - 1] + normal(rng);
      std::vector<double> block(K, 0.0);
      for (std::size_t k = 0; k < K; ++k) {
        for (std::size_t t = k * L; t < (k + 1) * L; ++t) block[k] += (x[t + tau] - x[t]) * (x[t + tau] - x[t]);
        block[k] /= static_cast<double>(L);
      }
      for (std::size_t k = 0; k + 1 < K; ++k) {
        s1 += block[k], s2 += block[k + 1], s11 += block[k] * block[k], s22 += block[k + 1] * block[k + 1];
        s12 += block[k] * block[k + 1], n += 1;
      }
    }
    const double cov = s12 / n - s1 / n * s2 / n;
    const double rho = cov / std::sqrt((s11 / n - s1 / n * s1 / n) * (s22 / n - s2 / n * s2 / n));
    const double predicted = static_cast<double>(tau) / (8.0 * L - 2.0 * static_cast<double>(tau));
    EXPECT_NEAR(rho, predicted, 3 / std::sqrt(n)) << "τ = " << tau;
    EXPECT_GT(rho, 3 / std::sqrt(n)) << "τ = " << tau;  // not zero: the blocks are not independent
  }
}

TEST(Coverage, TheSlopeOfOneFilesOriginBlocksCarriesTheirOverlap) {
  // The same eight block curves, as origin blocks of one file spanning 250 (lags to 125) and as
  // independent samples: the error of the slope fitted to 125 differs by the stated factor.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  CurveSamples blocks, independent;
  for (int k = 0; k < 8; ++k) {
    std::vector<double> curve(126), weight(126, 250.0);
    const double slope = 2.0 + 0.1 * normal(rng);
    for (std::size_t m = 0; m < curve.size(); ++m) curve[m] = slope * static_cast<double>(m) + 0.01 * normal(rng);
    blocks.add(curve, weight), independent.add(curve, weight);
  }
  blocks.set_source("origin blocks"), independent.set_source("origin blocks");
  blocks.set_block_span(250.0);
  LinearFitWindow w;
  w.begin = 20.0, w.end = 125.0;
  const Estimate a = fitted_slope(blocks, 1.0, w, 1.0), b = fitted_slope(independent, 1.0, w, 1.0);
  const double rho = 125.0 / (8 * 250.0 - 250.0), K = 8;
  EXPECT_DOUBLE_EQ(a.value, b.value);
  EXPECT_NEAR(a.error / b.error, std::sqrt((1 + 2 * rho * (K - 1) / K) / (1 - 2 * rho / K)), 1e-12);
  // and its leave-one-out values, which ratios are built from, spread by the same factor
  ASSERT_EQ(a.replicates.size(), 8U);
  EXPECT_NEAR(jackknife_error(a.replicates) / jackknife_error(b.replicates), a.error / b.error, 1e-12);
}

}  // namespace granfd
