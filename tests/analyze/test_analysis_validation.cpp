// The analyzers against exact results, tolerances from their own error bars:
//  - free Ornstein–Uhlenbeck particles (point particles under a heat bath, written by the
//    simulator, whose exactness is tested in test_dsmc_validation): T, B(τ), χ(τ), R(τ), C(τ)
//    in closed form;
//  - the MSD of the LAMMPS sample run read from its unwrapped text dump and from its H5MD file
//    (wrapped + images), equal to the text dump's precision;
//  - error bars that cover the exact answer at the stated rate over many seeds;
//  - bad input: one-line errors.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "../ornstein_uhlenbeck.hpp"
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
constexpr int mode = 2;

std::string ou_scene(std::uint64_t seed, std::size_t n, const std::string& extra, const std::string& time) {
  return "method = \"dsmc-homogeneous\"\nseed = " + std::to_string(seed) + "\n" + extra +
         "\n[box]\nside = 20.0\n[[species]]\nname = \"P\"\ncount = " + std::to_string(n) +
         "\nmass = 2.0\ndiameter = 0.0\n[restitution]\nall = 1.0\n[thermostat]\nkind = \"heat-bath\"\ntemperature = "
         "0.7\ngamma = 1.0\n"
         "[time]\n" +
         time + "\n";
}

std::filesystem::path run(const std::string& text, const std::string& name) {
  const auto path = test::temp_path(name + ".h5");
  (void)run_realization(parse_scene(text, name), 0, path);
  return path;
}

double exact_msd(double tau) { return test::ou::msd(tau, T, m, a); }

using test::expect_curve;

}  // namespace

TEST(AnalysisValidation, OrnsteinUhlenbeckMsdAndTemperature) {
  const auto path = run(ou_scene(1, 400, "measurements = [\"msd\", \"temperature\"]\n[output]\ninterval = 0.5",
                                 "dt = 0.1\nequilibration = 20\nproduction = 400"),
                        "ou_msd");
  AnalysisOptions o;
  Ensemble e({path}, o);
  const auto report = analyze(e, ObservableSet::of({"temperature", "msd"}), true);
  EXPECT_WITHIN_SIGMA(report.temperature->species[0], T, 4);
  expect_curve(report.msd->msd[0], exact_msd, "B(τ)");
  // D: B ≈ 2(T/m)/a (τ − 1/a) at long τ, so D = T/(m a) = T/γ.
  const Estimate D = report.msd->diffusion[0];
  EXPECT_WITHIN_SIGMA(D, T / gamma_, 4);
}

TEST(AnalysisValidation, OrnsteinUhlenbeckMobilityAndEinsteinTemperature) {
  // χ(τ) = (1/γ)(τ − (1 − e^{−aτ})/a) = B(τ)/(2T): the FD relation holds exactly in equilibrium.
  const auto path =
      run(ou_scene(2, 400,
                   "measurements = [\"mobility\"]\n[output]\ninterval = 0.5\n[perturbation.drag]\namplitude = 0.05\n"
                   "tagged = 400\nsegment = 20.0",
                   "dt = 0.1\nequilibration = 20\nproduction = 2000"),
          "ou_chi");
  AnalysisOptions o;
  Ensemble e({path}, o);
  const auto r = compute_mobility(e);
  EXPECT_EQ(r.segments, 100U);
  expect_curve(
      r.chi[0], [](double tau) { return test::ou::chi(tau, a, gamma_); }, "χ(τ)");
  EXPECT_WITHIN_SIGMA(r.mobility[0], 1.0 / gamma_, 4);
}

TEST(AnalysisValidation, TemperatureRatioOfAnElasticMixtureUnderAHeatBathIsOne) {
  // Equipartition: T_B/T_A = 1 exactly. The ratio's error, from the linearised series, is smaller
  // than the one propagated from T_A and T_B as if they were independent (their fluctuations
  // are correlated through the collisions and the common centre of mass).
  const std::string scene =
      "method = \"dsmc-homogeneous\"\nseed = 8\n[box]\nnumber_density = 0.2\n[[species]]\nname = \"A\"\ncount = "
      "300\nmass = 1.0\n[[species]]\nname = \"B\"\ncount = 300\nmass = 3.0\n[restitution]\nall = 1.0\n"
      "[thermostat]\nkind = \"heat-bath\"\ntemperature = 1.5\ngamma = 0.2\n[time]\ndt = 0.05\nequilibration = 60\n"
      "production = 400\n[output]\ninterval = 0.5\n";
  AnalysisOptions o;
  Ensemble e({run(scene, "ratio_equipartition")}, o);
  const auto r = compute_temperature(e);
  ASSERT_EQ(r.ratio.size(), 2U);
  EXPECT_EQ(r.ratio[0].value, 1.0);
  const Estimate& q = r.ratio[1];
  EXPECT_WITHIN_SIGMA(q, 1.0, 4);
  EXPECT_NEAR(q.value, r.species[1].value / r.species[0].value, 1e-12);
  const double independent = q.value * std::hypot(r.species[0].error / r.species[0].value,
                                                  r.species[1].error / r.species[1].value);
  EXPECT_LT(q.error, independent);
  EXPECT_GT(q.error, 0.0);
}

TEST(AnalysisValidation, MsdLeavesOutTheDraggedParticles) {
  // Half of the free OU particles are pulled by a strong drag (drift ξ/γ = 1 in segments of 20,
  // against a thermal displacement of √(2Tτ/γ) ≈ 3.7 at τ = 10): the MSD of the others, which the
  // analysis keeps, is the exact free B(τ); with every particle dragged the drift stays in, and
  // the method says so.
  auto scene = [](std::size_t tagged) {
    return ou_scene(4, 400,
                    "measurements = [\"msd\", \"mobility\"]\n[output]\ninterval = 0.5\n[perturbation.drag]\n"
                    "amplitude = 1.0\ntagged = " +
                        std::to_string(tagged) + "\nsegment = 20.0",
                    "dt = 0.1\nequilibration = 20\nproduction = 400");
  };
  AnalysisOptions o;
  o.max_lag = 10.0;
  o.blocks = 16;  // 20 lags checked at 4σ: an error bar from 8 blocks has only 7 degrees of freedom
  {
    Ensemble e({run(scene(200), "ou_msd_half_dragged")}, o);
    const auto r = compute_msd(e);
    EXPECT_NE(r.method.find("the dragged particles left out (200 of P)"), std::string::npos) << r.method;
    expect_curve(r.msd[0], exact_msd, "B(τ) of the undragged half");
  }
  Ensemble e({run(scene(400), "ou_msd_all_dragged")}, o);
  const auto r = compute_msd(e);
  EXPECT_NE(r.method.find("every particle of P is dragged"), std::string::npos) << r.method;
  const std::size_t k = r.msd[0].value.size() - 1;  // τ = 10: the drift's (ξτ/γ)² ≈ 50 (less a sign change) on B ≈ 13
  EXPECT_GT(r.msd[0].value[k], exact_msd(r.msd[0].lag_time[k]) + 10 * r.msd[0].error[k]);
}

TEST(AnalysisValidation, OrnsteinUhlenbeckResponseAndCorrelation) {
  // Kick Δv_y = γ_i ξ cos(k x)/m; with Gaussian displacements ⟨cos kΔx⟩ = e^{−k² B/2}:
  //   R(τ) = e^{−aτ} e^{−k² B(τ)/2} / (2m),   C(τ) = (T/m) e^{−aτ} e^{−k² B(τ)/2} = 2T R(τ).
  const auto path =
      run(ou_scene(3, 1000,
                   "measurements = [\"response\"]\n[output]\ninterval = 0.2\n[perturbation.kick]\namplitude = 0.02\n"
                   "mode = 2\ninterval = 8.0",
                   "dt = 0.1\nequilibration = 20\nproduction = 800"),
          "ou_rc");
  // Both estimators of R: the plain average over kicks, and the one with the pre-kick part
  // subtracted as a control variate (the default), which must be as exact and less noisy.
  std::vector<ResponseResult> results;
  for (bool control_variate : {false, true}) {
    AnalysisOptions o;
    o.max_lag = 6.0;
    o.response_control_variate = control_variate;
    Ensemble e({path}, o);
    const auto r = compute_response(e);
    EXPECT_EQ(r.kicks, 100U);
    EXPECT_EQ(r.method.find("control variate: the pre-kick part subtracted") != std::string::npos, control_variate)
        << r.method;
    const double k = 2.0 * std::numbers::pi * mode / 20.0;
    auto shape = [k](double tau) { return std::exp(-a * tau) * std::exp(-0.5 * k * k * exact_msd(tau)); };
    expect_curve(
        r.response[0], [&](double tau) { return shape(tau) / (2 * m); }, "R(τ)");
    expect_curve(
        r.correlation[0], [&](double tau) { return T / m * shape(tau); }, "C(τ)");
    // R(0) = 1/(2m), C(0) = T/m
    EXPECT_LE(std::abs(r.response[0].value[0] - 1.0 / (2 * m)), 4 * r.response[0].error[0]);
    EXPECT_LE(std::abs(r.correlation[0].value[0] - T / m), 4 * r.correlation[0].error[0]);
    EXPECT_WITHIN_SIGMA(r.rc_temperature[0], T, 4);
    results.push_back(r);
  }
  const auto &plain = results[0], &cv = results[1];
  // The control variate removes most of R's noise where the pre-kick part dominates (small lags)
  // and never adds any; the two agree within their errors (they share the kicks: the difference
  // is bounded by the plain one's error).
  EXPECT_LT(cv.response[0].error[0], 0.2 * plain.response[0].error[0]);
  EXPECT_LT(cv.response[0].error[5], plain.response[0].error[5]);
  EXPECT_LT(cv.rc_temperature[0].error, plain.rc_temperature[0].error);
  EXPECT_LE(std::abs(cv.rc_temperature[0].value - plain.rc_temperature[0].value), 3 * plain.rc_temperature[0].error);
}

namespace {
// Over `runs` independent runs (seeds from `seed0`), how many put `exact` within 2σ of the
// estimate, and how many flag it.
template <class F>
std::pair<int, int> coverage(int runs, int seed0, std::size_t n, const std::string& extra, const std::string& time,
                             F estimate, double exact) {
  int covered = 0, flagged = 0;
  for (int seed = seed0; seed < seed0 + runs; ++seed) {
    const auto path = run(ou_scene(static_cast<std::uint64_t>(seed), n, extra, time), "coverage");
    AnalysisOptions o;
    Ensemble e({path}, o);
    const Estimate x = estimate(e);
    covered += std::abs(x.value - exact) <= 2 * x.error ? 1 : 0;
    flagged += x.warning.empty() ? 0 : 1;
  }
  return {covered, flagged};
}
}  // namespace

TEST(AnalysisValidation, ErrorBarsCoverTheExactAnswerAtTheStatedRate) {
  // 60 independent runs: T within 2σ in 95.4 % of them; binomial spread √(60·0.954·0.046) = 1.6,
  // so at least 57.2 − 3·1.6 = 52 must cover it.
  const auto [covered, flagged] = coverage(
      60, 100, 20, "measurements = [\"temperature\"]\n[output]\ninterval = 0.5",
      "dt = 0.1\nequilibration = 10\nproduction = 200", [](Ensemble& e) { return compute_temperature(e).species[0]; },
      T);
  EXPECT_GE(covered, 52) << covered << " of 60";
  std::cout << "T within 2σ in " << covered << " of 60 runs (" << flagged << " flagged)\n";
}

TEST(AnalysisValidation, DiffusionErrorBarsFromOriginBlocksCoverTheExactAnswer) {
  // 40 independent runs of free OU particles, D = T/γ exactly; one file each, so the error comes
  // from the 8 origin blocks by jackknife (Student-t widened). Within 2σ in 95.4 % of runs:
  // binomial spread √(40·0.954·0.046) = 1.3, so at least 38.2 − 3·1.3 = 34 must cover it.
  const auto [covered, flagged] = coverage(
      40, 300, 50, "measurements = [\"msd\"]\n[output]\ninterval = 0.5",
      "dt = 0.1\nequilibration = 10\nproduction = 800", [](Ensemble& e) { return compute_msd(e).diffusion[0]; },
      T / gamma_);
  EXPECT_GE(covered, 34) << covered << " of 40";
  EXPECT_EQ(flagged, 0);
  std::cout << "D within 2σ in " << covered << " of 40 runs\n";
}

TEST(AnalysisValidation, TheLagZeroResponseCoversItsExactValueAtTheNominalRate) {
  // R_s(0) = 1/(2m) exactly. With the control variate, what remains of a kick's R(0) is
  // (1/N) Σ cos²(k x_i)/m, a function of positions that kicks half a time unit apart share: kicks
  // are not independent samples of it. 200 runs of 50 OU particles, 600 kicks each: within 1σ in
  // 68.3 % of runs, binomial spread 6.6, so at least 136.6 − 3·6.6 ≈ 117 must cover it (400 runs:
  // 65.5 ± 2.4 %). Kicks taken as independent samples (blocks = kicks, as granfd did before
  // 2026-12-20) cover it in 29 % of runs (400 runs): at most half may.
  int covered = 0, covered_per_kick = 0;
  for (int seed = 500; seed < 700; ++seed) {
    const auto path = run(ou_scene(static_cast<std::uint64_t>(seed), 50,
                                   "measurements = [\"response\"]\n[output]\ninterval = 0.25\n[perturbation.kick]\n"
                                   "amplitude = 0.02\nmode = 2\ninterval = 0.5",
                                   "dt = 0.05\nequilibration = 10\nproduction = 300"),
                          "r0_coverage");
    for (const std::size_t blocks : {std::size_t{8}, std::size_t{1000000}}) {
      AnalysisOptions o;
      o.max_lag = 0.25;
      o.blocks = blocks;
      Ensemble e({path}, o);
      const auto r = compute_response(e);
      const bool within = std::abs(r.response[0].value[0] - 1.0 / (2 * m)) <= r.response[0].error[0];
      (blocks == 8 ? covered : covered_per_kick) += within ? 1 : 0;
    }
  }
  std::cout << "R(0) within 1σ in " << covered << " of 200 runs (kicks as independent samples: " << covered_per_kick
            << ")\n";
  EXPECT_GE(covered, 117);
  EXPECT_LE(covered_per_kick, 100);
}

TEST(AnalysisValidation, LammpsTextDumpAndH5mdGiveTheSameMsd) {
  const std::filesystem::path samples = GRANFD_SAMPLES;
  AnalysisOptions text_options;
  text_options.reader.dt = 0.001;
  text_options.blocks = 1;
  AnalysisOptions h5_options;
  h5_options.blocks = 1;
  Ensemble text({samples / "lammps/dump.unwrapped.lammpstrj"}, text_options);
  Ensemble h5({samples / "lammps-h5md/lammps2d_h5md.h5"}, h5_options);
  const auto a = compute_msd(text), b = compute_msd(h5);
  // Each printed coordinate is off by at most half a unit of its 6th digit; |x| < 100 here, so a
  // displacement by 2·5e-4 at most, and B by 2√B·δ + δ².
  const double delta = 2 * 5e-4;
  for (std::size_t s = 0; s < 2; ++s)
    for (std::size_t m2 = 1; m2 < a.msd[s].value.size(); ++m2) {
      const double B = b.msd[s].value[m2];
      EXPECT_NEAR(a.msd[s].value[m2], B, 2 * std::sqrt(B) * delta + delta * delta) << "species " << s << " lag " << m2;
    }
}

TEST(AnalysisValidation, BadInputIsOneLine) {
  const auto path = run(ou_scene(5, 10, "measurements = [\"msd\"]", "dt = 0.1\nproduction = 2"), "no_velocity");
  AnalysisOptions o;
  Ensemble e({path}, o);
  try {
    (void)compute_temperature(e);
    FAIL();
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("needs velocity"), std::string::npos) << err.what();
  }
  try {
    (void)compute_mobility(e);
    FAIL();
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("needs drag markers"), std::string::npos) << err.what();
  }
  // analyze without --observables skips what it cannot do, and says why.
  const auto report = analyze(e, ObservableSet::defaults(), false);
  EXPECT_TRUE(report.msd.has_value());
  EXPECT_FALSE(report.temperature.has_value());
  EXPECT_GE(report.notes.size(), 3U);
}

}  // namespace granfd
