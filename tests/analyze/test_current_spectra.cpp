// The momentum current spectra, the collective modes behind an Einstein ratio above 1:
//  - homogeneous DSMC has no local momentum conservation: S_⊥(k) = S_∥(k) = 1 within errors;
//  - DSMC with cells at ζ = 0 conserves momentum locally and drives the longest shear modes with
//    its noise: S_⊥(k_min) well above 1 (docs/observables.md), and the Einstein checks that fail say
//    so; with friction (ζ = 0.1, the centre of mass removed) the modes are damped: S_⊥ stays small.
#include <gtest/gtest.h>

#include <cmath>

#include "../formats/synthetic.hpp"
#include "granfd/analyze/report.hpp"
#include "granfd/simulate/run.hpp"
#include "granfd/simulate/scene.hpp"

namespace granfd {

namespace {

// The Fig. 2(a) mixture (N = 1000, n = 0.1: L = 100) for 2000 time units.
std::filesystem::path mixture_run(const std::string& method, const std::string& friction, const std::string& name,
                                  const std::string& production = "2000.0") {
  const std::string text = "method = \"" + method +
                           "\"\ndimension = 2\nseed = 201\nmeasurements = [\"temperature\", \"msd\", "
                           "\"zero-field-mobility\"]\n[box]\nnumber_density = 0.1\n[[species]]\nname = \"A\"\ncount = "
                           "500\nmass = 1.0\n[[species]]\nname = \"B\"\ncount = 500\nmass = 3.0\n[restitution]\nAA = "
                           "0.3\nAB = 0.5\nBB = 0.7\n[thermostat]\nkind = \"white-noise\"\nxi0_squared = 0.01\n" +
                           friction + "\n[time]\ndt = 0.05\nequilibration = 200.0\nproduction = " + production + "\n[output]\n"
                           "interval = 1.0\n";
  const auto path = test::temp_path(name + ".h5");
  (void)run_realization(parse_scene(text, name), 0, path);
  return path;
}

AnalysisReport analysed(const std::filesystem::path& path, std::size_t modes = 4) {
  AnalysisOptions o;
  o.current_modes = modes;
  Ensemble e({path}, o);
  return analyze(e, ObservableSet::parse("temperature,msd,mobility,currents", "test"), true);
}

}  // namespace

TEST(CurrentSpectra, HomogeneousDsmcHasNoCollectiveModes) {
  const auto r = analysed(mixture_run("dsmc-homogeneous", "zeta = 0.0", "currents_homogeneous"));
  ASSERT_TRUE(r.collective_modes);
  for (const auto* spectrum : {&r.collective_modes->transverse, &r.collective_modes->longitudinal})
    for (std::size_t n = 0; n < spectrum->size(); ++n)
      EXPECT_NEAR((*spectrum)[n].value, 1.0, 4 * (*spectrum)[n].error) << "mode " << n + 1;
  for (const auto& c : r.checks) EXPECT_TRUE(c.cause.empty()) << c.text;
}

TEST(CurrentSpectra, CellsWithoutFrictionDriveHotShearModesAndTheEinsteinCheckSaysSo) {
  const auto r = analysed(mixture_run("dsmc-cells", "zeta = 0.0", "currents_cells"));
  ASSERT_TRUE(r.collective_modes);
  const Estimate& S = r.collective_modes->transverse.front();
  EXPECT_GT(S.value - 4 * S.error, 2.0) << S.value << " ± " << S.error;  // measured 5.2 ± 0.4
  bool explained = false;
  for (const auto& c : r.checks)
    if (c.subject == "A" && c.relation == "D/mu = T") {
      EXPECT_EQ(c.verdict, "violated") << c.text;
      EXPECT_EQ(c.cause, "collective modes") << c.text;
      EXPECT_NE(c.text.find("S_⊥(k_min) = "), std::string::npos) << c.text;
      explained = true;
    }
  EXPECT_TRUE(explained);
  // The modes' sum (mode_sum.hpp) accounts for the measured excess T_E/T − 1 of each species with
  // no free parameter, within three standard errors of the difference (measured 0.118 ± 0.015
  // against 0.119 ± 0.034 for A, 0.074 ± 0.015 against 0.081 ± 0.021 for B); one file: flagged.
  for (const auto& c : r.checks)
    if (c.relation == "D/mu = T" && c.subject != "global") {
      ASSERT_TRUE(c.predicted_excess) << c.text;
      const auto& sp = c.subject == "A" ? r.species[0] : r.species[1];
      const double measured = sp.einstein_ratio->value - 1, sigma = std::hypot(sp.einstein_ratio->error,
                                                                                c.predicted_excess->error);
      EXPECT_GT(c.predicted_excess->value, 3 * c.predicted_excess->error) << c.text;
      EXPECT_LE(std::abs(c.predicted_excess->value - measured), 3 * sigma) << c.text;
      EXPECT_NE(c.predicted_excess->warning.find("one file"), std::string::npos) << c.text;
    }
}

TEST(CurrentSpectra, MoreModesExtendTheSpectrumAndKeepTheFirstOnes) {
  const auto path = mixture_run("dsmc-cells", "zeta = 0.0", "currents_modes");
  const auto four = analysed(path), twelve = analysed(path, 12);
  ASSERT_EQ(twelve.collective_modes->transverse.size(), 12U);
  for (std::size_t n = 0; n < 4; ++n) {
    EXPECT_EQ(twelve.collective_modes->transverse[n].value, four.collective_modes->transverse[n].value);
    EXPECT_EQ(twelve.collective_modes->viscosity[n].value, four.collective_modes->viscosity[n].value);
  }
  // The shear modes' excess falls with k (S_⊥ − 1 ∝ 1/k² where they are driven by the noise).
  EXPECT_LT(twelve.collective_modes->transverse[11].value, twelve.collective_modes->transverse[1].value);
}

TEST(CurrentSpectra, AModeThatOutlivesHalfTheRunHasItsDecayFittedAndFlagged) {
  // The longest shear mode of the cells at ζ = 0 decays in about 1/(νk²) ≈ 130 time units: in a
  // run of 150 its correlation stays above 1/e for half the run. Its ν comes from an exponential
  // fitted there, finite and positive, and says so; the shorter modes' do not need it.
  const auto r = analysed(mixture_run("dsmc-cells", "zeta = 0.0", "currents_short", "150.0"));
  ASSERT_TRUE(r.collective_modes);
  const Estimate& nu = r.collective_modes->viscosity.front();
  EXPECT_TRUE(std::isfinite(nu.value) && nu.value > 0) << nu.value;
  EXPECT_NE(nu.warning.find("mode 1 outlives half the run"), std::string::npos) << nu.warning;
  EXPECT_EQ(r.collective_modes->viscosity.back().warning.find("outlives"), std::string::npos)
      << r.collective_modes->viscosity.back().warning;
}

TEST(CurrentSpectra, FrictionDampsTheShearModes) {
  const auto r = analysed(mixture_run("dsmc-cells", "zeta = 0.1\nremove_com_velocity = true", "currents_friction"));
  ASSERT_TRUE(r.collective_modes);
  const Estimate& S = r.collective_modes->transverse.front();
  EXPECT_LT(S.value, 2.0) << S.value << " ± " << S.error;
}

}  // namespace granfd
