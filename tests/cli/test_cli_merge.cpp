// Map–reduce from the command line: `analyze FILE… --partial` on shares of an ensemble, then
// `merge`, gives the analysis of all the files (every number to 1e-12, the table to the byte);
// partials that are not one ensemble are refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../formats/synthetic.hpp"
#include "granfd/analyze/ensemble.hpp"
#include "granfd/formats/archive.hpp"
#include "json_compare.hpp"
#include "run.hpp"

namespace granfd {

namespace {

std::string mixture(const std::string& method, const std::string& measurements, const std::string& perturbation) {
  return "method = \"" + method + "\"\nseed = 21\nrealizations = 4\nmeasurements = [" + measurements +
         "]\n[box]\nnumber_density = 0.1\n[[species]]\nname = \"A\"\ncount = 100\nmass = 1.0\n[[species]]\nname = "
         "\"B\"\ncount = 100\nmass = 3.0\n[restitution]\nall = 0.8\n[thermostat]\nkind = \"white-noise\"\n"
         "xi0_squared = 0.01\n[time]\ndt = 0.05\nequilibration = 5\nproduction = 60\n" +
         perturbation;
}

// Four realizations of `scene`; analyze of all of them against merge of partials of 1 and 3.
void expect_merge_equals_serial(const std::string& name, const std::string& scene, const std::string& options = "") {
  const auto dir = test::temp_path(name);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scene.toml") << scene;
  const std::string d = dir.string();
  ASSERT_EQ(test::granfd("simulate -q " + d + "/scene.toml -o " + d + "/run.h5").exit_code, 0);
  const std::string all = d + "/run.r0000.h5 " + d + "/run.r0001.h5 " + d + "/run.r0002.h5 " + d + "/run.r0003.h5";
  const auto serial = test::granfd("analyze " + all + options + " --json " + d + "/serial.json");
  ASSERT_EQ(serial.exit_code, 0) << serial.err;
  const auto one = test::granfd("analyze " + d + "/run.r0000.h5" + options + " --partial " + d + "/part1.h5");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.out.find("partial analysis of 1 file"), std::string::npos) << one.out;
  const auto three = test::granfd("analyze " + d + "/run.r0001.h5 " + d + "/run.r0002.h5 " + d +
                                  "/run.r0003.h5" + options + " --partial " + d + "/part2.h5");
  ASSERT_EQ(three.exit_code, 0) << three.err;
  const auto merged = test::granfd("merge " + d + "/part1.h5 " + d + "/part2.h5 --json " + d + "/merged.json");
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(merged.out, serial.out);
  const auto a = nlohmann::json::parse(test::slurp(dir / "serial.json"));
  const auto b = nlohmann::json::parse(test::slurp(dir / "merged.json"));
  test::expect_same_numbers(a, b, name, 1e-12, {"granfd_version"});
}

}  // namespace

TEST(CliMerge, PartialsOfADraggedMixtureMergeIntoItsEnsembleAnalysis) {
  expect_merge_equals_serial(
      "merge_drag", mixture("dsmc-cells", "\"temperature\", \"msd\", \"mobility\"",
                            "[perturbation.drag]\namplitude = 0.02\ntagged = 20\nsegment = 10.0\n"));
}

TEST(CliMerge, PartialsOfAKickedMixtureMergeIntoItsEnsembleAnalysis) {
  expect_merge_equals_serial("merge_kicks",
                             mixture("dsmc-homogeneous", "\"temperature\", \"response\"",
                                     "[perturbation.kick]\namplitude = 0.05\nmode = 1\ninterval = 5.0\n"));
}

TEST(CliMerge, PartialsOfZeroFieldWeightsMergeIntoTheirEnsembleAnalysis) {
  expect_merge_equals_serial("merge_weights",
                             mixture("dsmc-homogeneous", "\"temperature\", \"msd\", \"zero-field-mobility\"", ""));
}

TEST(CliMerge, PartialsOfTheVelocityAutocorrelationMergeIntoTheirEnsembleAnalysis) {
  // An analysis added through the registry alone (vacf) merges like the others: its curves
  // reach the JSON through the report.
  expect_merge_equals_serial("merge_vacf", mixture("dsmc-homogeneous", "\"temperature\", \"msd\"", ""),
                             " --observables vacf,msd");
}

TEST(CliMerge, PartialsOfTheCurrentSpectraMergeIntoTheirEnsembleAnalysis) {
  // In cells (collective modes, their sum beside the checks), with more modes than the default.
  expect_merge_equals_serial("merge_currents",
                             mixture("dsmc-cells", "\"temperature\", \"msd\", \"zero-field-mobility\"", ""),
                             " --observables temperature,msd,mobility,currents --modes 6");
}

TEST(CliMerge, PartialsThatAreNotOneEnsembleAreRefusedByName) {
  const auto dir = test::temp_path("merge_refused");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scene.toml") << mixture("dsmc-homogeneous", "\"temperature\", \"msd\"", "");
  const std::string d = dir.string();
  ASSERT_EQ(test::granfd("simulate -q " + d + "/scene.toml -o " + d + "/run.h5").exit_code, 0);
  ASSERT_EQ(test::granfd("analyze " + d + "/run.r0000.h5 --partial " + d + "/a.h5").exit_code, 0);
  ASSERT_EQ(test::granfd("analyze " + d + "/run.r0001.h5 --max-lag 5 --partial " + d + "/b.h5").exit_code, 0);
  ASSERT_EQ(test::granfd("analyze " + d + "/run.r0002.h5 --partial " + d + "/c.h5").exit_code, 0);
  auto r = test::granfd("merge " + d + "/a.h5 " + d + "/b.h5");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("analysis options differ"), std::string::npos) << r.err;
  r = test::granfd("merge " + d + "/a.h5 " + d + "/a.h5");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("same realization"), std::string::npos) << r.err;
  r = test::granfd("merge " + d + "/a.h5");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("two or more"), std::string::npos) << r.err;
  r = test::granfd("merge " + d + "/run.r0000.h5");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("not a granfd analysis partial"), std::string::npos) << r.err;
  r = test::granfd("merge " + d + "/a.h5 " + d + "/c.h5");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // A partial that lost a product, or whose curves were cut: one line naming it, the file behind
  // it and the key.
  Archive damaged = read_archive(dir / "c.h5", "/granfd_partial", "granfd analysis partial");
  damaged.numbers.erase(Ensemble::product_key(0, "temperature/means"));
  write_archive(dir / "lost.h5", "/granfd_partial", "granfd analysis partial", damaged);
  r = test::granfd("merge " + d + "/a.h5 " + d + "/lost.h5");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find(d + "/lost.h5, its file 0 (" + d + "/run.r0002.h5), file 1 of the merge: "
                       "file/000001/temperature/means is missing"),
            std::string::npos)
      << r.err;
  damaged = read_archive(dir / "c.h5", "/granfd_partial", "granfd analysis partial");
  damaged.numbers.at(Ensemble::product_key(0, "msd/per_species/0/values")).pop_back();
  write_archive(dir / "cut.h5", "/granfd_partial", "granfd analysis partial", damaged);
  r = test::granfd("merge " + d + "/a.h5 " + d + "/cut.h5");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("holds fewer values than its lengths"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = test::granfd("analyze " + d + "/run.r0000.h5 --partial " + d + "/x.h5 --json " + d + "/x.json");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("give --json, -o and --plot to granfd merge"), std::string::npos) << r.err;
}

}  // namespace granfd
