// The analysis says when a result cannot be believed, from the command line: a ballistic-only
// run's D flagged in the table, on stderr and in the JSON; a long run's not; FD checks in words;
// the same run twice refused; a fit window outside the curve refused.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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

// Simulates, analyses with --json, and returns the run's outcome and its JSON document.
struct Analysed {
  test::Run run;
  nlohmann::json document;
  std::filesystem::path trajectory;
};
Analysed analyse(const std::string& name, const std::string& scene) {
  const auto trajectory = simulate(name, scene);
  const auto json = test::temp_path(name + ".json");
  Analysed a{test::granfd("analyze " + trajectory.string() + " --json " + json.string()), {}, trajectory};
  a.document = nlohmann::json::parse(test::slurp(json));  // throws, failing the test, on bad JSON
  return a;
}

}  // namespace

TEST(CliTrust, BallisticRunFlagsItsDiffusionEverywhere) {
  // γ = 0.01: the velocity relaxes over 100 time units, the run lasts 40: B(τ) ∝ τ² throughout.
  const auto [r, doc, trajectory] = analyse("ballistic", ou_scene(0.01, 40, 0.1));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: D_P: no linear regime"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("* "), std::string::npos) << r.out;  // a flagged cell
  EXPECT_NE(r.out.find("* D_P: no linear regime"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("NOT TRUSTED"), std::string::npos) << r.out;
  const auto& diffusion = doc.at("species").at(0).at("diffusion");
  EXPECT_EQ(diffusion.at("warning").get<std::string>().rfind("no linear regime", 0), 0U) << diffusion;
  EXPECT_EQ(doc.at("schema_version"), 2);
  EXPECT_FALSE(doc.at("granfd_version").get<std::string>().empty());
  const auto& window = doc.at("fits").at("diffusion").at("P");
  EXPECT_LT(window.at("begin").get<double>(), window.at("end").get<double>()) << window;
  EXPECT_EQ(doc.at("checks").at(0).at("subject"), "P");
  EXPECT_EQ(doc.at("checks").at(0).at("relation"), "D/mu = T");
}

TEST(CliTrust, LongRunNeedsNoFlagOnItsDiffusion) {
  // γ = 2: τ_c = 0.5, lags to 1/16 of 400 = 25 ≫ 5 τ_c.
  const auto [r, doc, run] = analyse("diffusive", ou_scene(2.0, 400, 0.25));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning: D_P"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("warning: mu_P"), std::string::npos) << r.err;
  const auto& diffusion = doc.at("species").at(0).at("diffusion");
  ASSERT_TRUE(diffusion.is_object()) << doc.at("species");
  EXPECT_FALSE(diffusion.contains("warning")) << diffusion;
  EXPECT_NE(r.out.find("P: D/mu = T within"), std::string::npos) << r.out;  // exactly true in equilibrium
  // The JSON on stdout with --json - (the table then goes to stderr), under either spelling.
  const auto piped = test::granfd("analyse " + run.string() + " --json -");
  EXPECT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(nlohmann::json::parse(piped.out).at("species").at(0).at("diffusion"), diffusion);  // stdout is JSON alone
  EXPECT_NE(piped.err.find("P: D/mu = T within"), std::string::npos) << piped.err;
  // The same file twice, and a fit window beyond the curve.
  const auto twice = test::granfd("analyze " + run.string() + " " + run.string());
  EXPECT_EQ(twice.exit_code, 3) << twice.err;
  EXPECT_NE(twice.err.find("are the same file"), std::string::npos) << twice.err;
  const auto fit = test::granfd("msd " + run.string() + " --fit 100:200");
  EXPECT_EQ(fit.exit_code, 2) << fit.err;
  EXPECT_NE(fit.err.find("--fit 100:200"), std::string::npos) << fit.err;
}

}  // namespace granfd
