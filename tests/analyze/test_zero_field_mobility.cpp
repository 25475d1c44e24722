// The zero-field mobility (Malliavin weights of the thermostat's noise) against exact results and
// against the drag on the same runs, tolerances from the error bars:
//  - free Ornstein–Uhlenbeck particles under a heat bath and under white noise with friction:
//    χ(τ) = (1/γ)(τ − (1 − e^{−aτ})/a), μ = 1/γ (a = γ/m), the same as the drag's exact answer;
//  - free particles under random kicks (ζ = 0): χ(τ) = τ²/(2m) exactly, whatever the state;
//  - a colliding mixture, in DSMC and in event-driven MD: the weights and the drag agree, and the
//    weights' error bar is the smaller one;
//  - a species the thermostat does not drive gets no number, and says why.
#include <gtest/gtest.h>

#include <cmath>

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

constexpr double m = 2.0, gamma_ = 1.0, a = gamma_ / m;

std::filesystem::path run(const std::string& text, const std::string& name) {
  const auto path = test::temp_path(name + ".h5");
  (void)run_realization(parse_scene(text, name), 0, path);
  return path;
}

// Free point particles of mass 2 (no collisions), with `thermostat` and `extra` lines.
std::string free_particles(std::uint64_t seed, const std::string& thermostat, const std::string& extra,
                           const std::string& time) {
  return "method = \"dsmc-homogeneous\"\nseed = " + std::to_string(seed) + "\n" + extra +
         "\n[box]\nside = 20.0\n[[species]]\nname = \"P\"\ncount = 400\nmass = 2.0\ndiameter = 0.0\n[restitution]\n"
         "all = 1.0\n[thermostat]\n" +
         thermostat + "\n[time]\n" + time + "\n";
}

using test::expect_curve;

double exact_chi(double tau) { return test::ou::chi(tau, a, gamma_); }

// dt = 0.5 (aΔt = 1/4): the integrator is exact at any step, and the weight's position part
// (u2 N2, of order aΔt) matters; frames every 3 steps, so that the bridge's settle (driving.hpp)
// adds three steps' position noise at once.
void expect_exact_ou_mobility(const std::string& thermostat, const std::string& name) {
  const auto path =
      run(free_particles(11, thermostat, "measurements = [\"zero-field-mobility\"]\n[output]\ninterval = 1.5",
                         "dt = 0.5\nequilibration = 20\nproduction = 400"),
          name);
  AnalysisOptions o;
  o.max_lag = 10.0;
  o.blocks = 16;
  Ensemble e({path}, o);
  expect_curve(compute_zero_field_mobility(e).chi[0], exact_chi, "χ(τ)");
  // μ over the default lags (to 25, 12 τ_c), where the automatic window is linear and not flagged.
  Ensemble defaults({path}, AnalysisOptions{});
  const auto r = compute_zero_field_mobility(defaults);
  EXPECT_WITHIN_SIGMA(r.mobility[0], 1.0 / gamma_, 4);
  EXPECT_EQ(r.mobility[0].warning, "");
  EXPECT_NE(r.method.find("zero field"), std::string::npos) << r.method;
}

// Both mobilities of each species from one run: they agree within 4σ of the difference (the
// dragged particles are left out of the weights' average, so the two are independent), and the
// weights' error is the smaller.
void expect_agreement(const std::filesystem::path& path) {
  AnalysisOptions o;
  Ensemble e({path}, o);
  const auto drag = compute_mobility(e);
  const auto weights = compute_zero_field_mobility(e);
  ASSERT_EQ(drag.mobility.size(), weights.mobility.size());
  for (std::size_t s = 0; s < drag.mobility.size(); ++s) {
    const Estimate& d = drag.mobility[s];
    const Estimate& w = weights.mobility[s];
    EXPECT_LE(std::abs(d.value - w.value), 4 * std::hypot(d.error, w.error))
        << "species " << s << ": drag " << d.value << " ± " << d.error << ", weights " << w.value << " ± " << w.error;
    EXPECT_LT(w.error, d.error) << "species " << s;
  }
}

const char* mixture_species =
    "[[species]]\nname = \"A\"\ncount = 200\nmass = 1.0\n[[species]]\nname = \"B\"\ncount = 200\nmass = 3.0\n"
    "[restitution]\nAA = 0.3\nAB = 0.5\nBB = 0.7\n";

}  // namespace

TEST(ZeroFieldMobility, OrnsteinUhlenbeckUnderAHeatBathIsExact) {
  expect_exact_ou_mobility("kind = \"heat-bath\"\ntemperature = 0.7\ngamma = 1.0", "zf_heat_bath");
}

TEST(ZeroFieldMobility, OrnsteinUhlenbeckUnderWhiteNoiseWithFrictionIsExact) {
  expect_exact_ou_mobility("kind = \"white-noise\"\nxi0_squared = 0.3\nzeta = 1.0", "zf_white_noise");
}

TEST(ZeroFieldMobility, RandomKicksWithoutFrictionGiveTheFreeParticleResponse) {
  // ζ = 0 and no collisions: a force F moves a particle by F τ²/(2m) whatever its state.
  const auto path = run(free_particles(12, "kind = \"white-noise\"\nxi0_squared = 0.01\nzeta = 0.0",
                                       "measurements = [\"zero-field-mobility\"]\n[output]\ninterval = 1.5",
                                       "dt = 0.1\nequilibration = 0\nproduction = 200"),
                        "zf_random_kicks");
  AnalysisOptions o;
  o.max_lag = 10.0;
  o.blocks = 16;
  Ensemble e({path}, o);
  const auto r = compute_zero_field_mobility(e);
  expect_curve(r.chi[0], [](double tau) { return tau * tau / (2 * m); }, "χ(τ) = τ²/2m");
}

TEST(ZeroFieldMobility, AgreesWithTheDragInACollidingDsmcMixture) {
  const std::string scene = std::string(
                                "method = \"dsmc-homogeneous\"\nseed = 5\nmeasurements = [\"mobility\", "
                                "\"zero-field-mobility\"]\n[box]\nnumber_density = 0.1\n") +
                            mixture_species +
                            "[thermostat]\nkind = \"white-noise\"\nxi0_squared = 0.01\n[time]\ndt = 0.05\n"
                            "equilibration = 200\nproduction = 2000\n[output]\ninterval = 1.0\n"
                            "[perturbation.drag]\namplitude = 0.02\ntagged = 40\nsegment = 200.0\n";
  expect_agreement(run(scene, "zf_dsmc_mixture"));
}

TEST(ZeroFieldMobility, AgreesWithTheDragInEventDrivenMd) {
  // EDMD's driving is a kick per particle every dt: the weight is that of the velocity kick alone.
  const std::string scene = std::string(
                                "method = \"edmd\"\nseed = 6\nmeasurements = [\"mobility\", "
                                "\"zero-field-mobility\"]\n[box]\npacking_fraction = 0.1\n") +
                            mixture_species +
                            "[thermostat]\nkind = \"white-noise\"\nxi0_squared = 0.05\n[time]\ndt = 0.05\n"
                            "equilibration = 20\nproduction = 400\n[output]\ninterval = 0.2\n"
                            "[perturbation.drag]\namplitude = 0.05\ntagged = 100\nsegment = 20.0\n";
  expect_agreement(run(scene, "zf_edmd_mixture"));
}

TEST(ZeroFieldMobility, AnUndrivenSpeciesHasNoNumberAndSaysWhy) {
  const std::string scene = "method = \"dsmc-homogeneous\"\nseed = 7\nmeasurements = [\"zero-field-mobility\"]\n"
                            "[box]\nnumber_density = 0.1\n[[species]]\nname = \"A\"\ncount = 200\nmass = 1.0\n"
                            "[[species]]\nname = \"T\"\ncount = 1\nmass = 1.0\ncoupled = false\n[restitution]\n"
                            "all = 0.8\n[thermostat]\nkind = \"white-noise\"\nxi0_squared = 0.01\n[time]\ndt = 0.05\n"
                            "equilibration = 10\nproduction = 200\n[output]\ninterval = 1.0\n";
  AnalysisOptions o;
  Ensemble e({run(scene, "zf_undriven")}, o);
  const auto r = compute_zero_field_mobility(e);
  EXPECT_TRUE(std::isfinite(r.mobility[0].value));
  EXPECT_TRUE(std::isnan(r.mobility[1].value));
  EXPECT_NE(r.mobility[1].warning.find("not coupled to the thermostat"), std::string::npos) << r.mobility[1].warning;
  EXPECT_TRUE(std::isnan(r.global_mobility.value));
}

TEST(ZeroFieldMobility, SceneWithoutANoiseToWeighIsRefused) {
  const std::string scene = "method = \"dsmc-homogeneous\"\nseed = 1\nmeasurements = [\"zero-field-mobility\"]\n[box]\n"
                            "number_density = 0.1\n[[species]]\nname = \"A\"\ncount = 20\nmass = 1.0\n[restitution]\n"
                            "all = 1.0\n[thermostat]\nkind = \"none\"\n[time]\ndt = 0.05\nproduction = 10\n";
  try {
    (void)parse_scene(scene, "noiseless.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no species is coupled to a thermostat"), std::string::npos) << e.what();
  }
}

TEST(ZeroFieldMobility, FileWithoutWeightsIsOneLine) {
  const auto path = run(free_particles(13, "kind = \"heat-bath\"\ntemperature = 0.7\ngamma = 1.0",
                                       "measurements = [\"msd\"]", "dt = 0.1\nequilibration = 0\nproduction = 20"),
                        "zf_no_weights");
  AnalysisOptions o;
  Ensemble e({path}, o);
  try {
    (void)compute_zero_field_mobility(e);
    FAIL() << "no error";
  } catch (const InputError& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("malliavin_weight"), std::string::npos) << what;
    EXPECT_NE(what.find("zero-field-mobility"), std::string::npos) << what;
  }
}

}  // namespace granfd
