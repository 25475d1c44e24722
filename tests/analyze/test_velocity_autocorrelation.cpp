// The velocity autocorrelation against exact results, tolerances from its own error bars:
//  - free Ornstein–Uhlenbeck particles (point particles under a heat bath): Z(τ) = (T/m) e^{−aτ},
//    a = γ/m, and its running Green–Kubo integral, whose plateau is D = T/γ, equal to the MSD's;
//  - it is one entry of the registry: asked for by name, not run by default.
#include <gtest/gtest.h>

#include <cmath>

#include "../formats/synthetic.hpp"
#include "../sigma.hpp"
#include "curve_checks.hpp"
#include "granfd/analyze/report.hpp"
#include "granfd/core/error.hpp"
#include "granfd/simulate/run.hpp"
#include "granfd/simulate/scene.hpp"

namespace granfd {

namespace {

constexpr double m = 2.0, gamma_ = 1.0, T = 0.7, a = gamma_ / m;

std::filesystem::path ou_run(std::uint64_t seed, const std::string& name) {
  const std::string text = "method = \"dsmc-homogeneous\"\nseed = " + std::to_string(seed) +
                           "\nmeasurements = [\"msd\", \"temperature\"]\n[box]\nside = 20.0\n[[species]]\nname = "
                           "\"P\"\ncount = 400\nmass = 2.0\ndiameter = 0.0\n[restitution]\nall = 1.0\n[thermostat]\n"
                           "kind = \"heat-bath\"\ntemperature = 0.7\ngamma = 1.0\n[time]\ndt = 0.05\nequilibration = "
                           "20\nproduction = 400\n[output]\ninterval = 0.25\n";
  const auto path = test::temp_path(name + ".h5");
  (void)run_realization(parse_scene(text, name), 0, path);
  return path;
}

const Curve& curve_named(const AnalysisReport& r, const std::string& name) {
  for (const auto& c : r.curves)
    if (c.name == name) return c.curve;
  throw std::runtime_error("no curve " + name);
}

}  // namespace

TEST(VelocityAutocorrelation, OfOrnsteinUhlenbeckParticlesIsExactAndItsGreenKuboIntegralIsTheirD) {
  Ensemble e({ou_run(3, "ou_vacf")}, AnalysisOptions{});
  const auto r = analyze(e, ObservableSet::of({"vacf", "msd"}), true);
  const Curve& z = curve_named(r, "vacf_P");
  test::expect_curve(z, [](double tau) { return T / m * std::exp(-a * tau); }, "Z(τ)", 4);
  // The running integral by trapezoids of the exact Z at the same lags: the estimator's own rule.
  const Curve& gk = curve_named(r, "green_kubo_P");
  const double step = gk.lag_time[1] - gk.lag_time[0];
  test::expect_curve(
      gk,
      [step](double tau) {
        double sum = 0;
        for (double t = 0; t + step / 2 < tau; t += step)
          sum += 0.5 * step * T / m * (std::exp(-a * t) + std::exp(-a * (t + step)));
        return sum;
      },
      "D(t)", 8);
  // Its plateau (the longest lag, over ten relaxation times 1/a) against T/γ, as the MSD's D of
  // the same file.
  const std::size_t last = gk.value.size() - 1;
  const Estimate plateau{gk.value[last], gk.error[last], 8};
  EXPECT_WITHIN_SIGMA(plateau, T / gamma_, 4);
  EXPECT_WITHIN_SIGMA(r.msd->diffusion[0], T / gamma_, 4);
  EXPECT_GT(gk.lag_time[last] * a, 10.0);
}

TEST(VelocityAutocorrelation, IsAskedForByNameAndNotRunByDefault) {
  EXPECT_FALSE(ObservableSet::defaults().contains("vacf"));
  EXPECT_TRUE(ObservableSet::parse("temperature,vacf", "--observables").contains("vacf"));
  try {
    (void)ObservableSet::parse("temperature,vcaf", "--observables");
    FAIL() << "an unknown analysis was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'vcaf' is not one of temperature, msd, mobility, response, vacf"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace granfd
