// The analysis says when a result cannot be believed, from the command line: a ballistic-only
// run's D flagged in the table, on stderr and in the JSON; a long run's not; FD checks in words;
// the same run twice refused; a fit window outside the curve refused.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "../formats/synthetic.hpp"
#include "run.hpp"

namespace granfd {

namespace {

// Free Ornstein–Uhlenbeck point particles (velocity relaxation time m/γ), with a drag.
std::string ou_scene(double gamma, double production, double interval) {
  return "method = \"dsmc-homogeneous\"\nseed = 7\nmeasurements = [\"temperature\", \"msd\", \"mobility\"]\n"
         "[box]\nside = 20.0\n[[species]]\nname = \"P\"\ncount = 200\nmass = 1.0\ndiameter = 0.0\n"
         "[restitution]\nall = 1.0\n[thermostat]\nkind = \"heat-bath\"\ntemperature = 1.0\ngamma = " +
         std::to_string(gamma) + "\n[time]\ndt = 0.05\nequilibration = 10\nproduction = " + std::to_string(production) +
         "\n[output]\ninterval = " + std::to_string(interval) +
         "\n[perturbation.drag]\namplitude = 0.05\ntagged = 100\nsegment = " + std::to_string(production / 10) + "\n";
}

std::filesystem::path simulate(const std::string& name, const std::string& text) {
  const auto scene = test::temp_path(name + ".toml");
  std::ofstream(scene) << text;
  const auto out = test::temp_path(name + ".h5");
  std::filesystem::remove(out);
  const auto r = test::granfd("simulate " + scene.string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return out;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(CliTrust, BallisticRunFlagsItsDiffusionEverywhere) {
  // γ = 0.01: the velocity relaxes over 100 time units, the run lasts 40: B(τ) ∝ τ² throughout.
  const auto run = simulate("ballistic", ou_scene(0.01, 40, 0.1));
  const auto json = test::temp_path("ballistic.json");
  const auto r = test::granfd("analyze " + run.string() + " --json " + json.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: D_P: no linear regime"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find(" *"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("* D_P: no linear regime"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("NOT TRUSTED"), std::string::npos) << r.out;
  const std::string j = slurp(json);
  const auto diffusion = j.find("\"diffusion\": {");
  ASSERT_NE(diffusion, std::string::npos);
  EXPECT_NE(j.substr(diffusion, 400).find("\"warning\": \"no linear regime"), std::string::npos) << j.substr(diffusion, 400);
  EXPECT_NE(j.find("\"checks\": [\n    {\"subject\": \"P\", \"relation\": \"D/mu = T\""), std::string::npos);
}

TEST(CliTrust, LongRunNeedsNoFlagOnItsDiffusion) {
  // γ = 2: τ_c = 0.5, lags to 1/16 of 400 = 25 ≫ 5 τ_c.
  const auto run = simulate("diffusive", ou_scene(2.0, 400, 0.25));
  const auto json = test::temp_path("diffusive.json");
  const auto r = test::granfd("analyze " + run.string() + " --json " + json.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning: D_P"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("warning: mu_P"), std::string::npos) << r.err;
  const std::string j = slurp(json);
  const auto diffusion = j.find("\"diffusion\": {");
  ASSERT_NE(diffusion, std::string::npos);
  const auto end = j.find('}', diffusion);
  EXPECT_EQ(j.substr(diffusion, end - diffusion).find("warning"), std::string::npos) << j.substr(diffusion, 200);
  EXPECT_NE(r.out.find("P: D/mu = T within"), std::string::npos) << r.out;  // exactly true in equilibrium
  // The same file twice, and a fit window beyond the curve.
  const auto twice = test::granfd("analyze " + run.string() + " " + run.string());
  EXPECT_EQ(twice.exit_code, 3) << twice.err;
  EXPECT_NE(twice.err.find("are the same file"), std::string::npos) << twice.err;
  const auto fit = test::granfd("msd " + run.string() + " --fit 100:200");
  EXPECT_EQ(fit.exit_code, 2) << fit.err;
  EXPECT_NE(fit.err.find("--fit 100:200"), std::string::npos) << fit.err;
}

}  // namespace granfd
