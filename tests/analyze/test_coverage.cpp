// Error bars that cover at their nominal rate, on synthetic data with known answers: the ratio
// and the difference of two correlated estimates of the same samples (D_s and μ_s of one set of
// files: propagate()'s joint jackknife), over many independent repeats.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "granfd/analyze/report.hpp"
#include "granfd/formats/estimate.hpp"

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
