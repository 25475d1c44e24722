// simulate --jobs and granfd measure end to end from the command line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../formats/synthetic.hpp"
#include "json_compare.hpp"
#include "run.hpp"

namespace granfd {

namespace {

// A small mixture with the zero-field mobility: a realization takes a few tenths of a second.
const std::string scene = R"(method = "dsmc-homogeneous"
seed = 9
measurements = ["temperature", "msd", "zero-field-mobility"]
[box]
number_density = 0.1
[[species]]
name = "A"
count = 100
mass = 1.0
[[species]]
name = "B"
count = 100
mass = 3.0
[restitution]
AA = 0.3
AB = 0.5
BB = 0.7
[thermostat]
kind = "white-noise"
xi0_squared = 0.01
[time]
dt = 0.05
equilibration = 50
production = 400
[output]
interval = 1.0
)";

std::filesystem::path scene_file(const std::string& name) {
  const auto path = test::temp_path(name);
  std::ofstream(path) << scene;
  return path;
}

std::filesystem::path fresh_folder(const std::string& name) {
  const auto dir = test::temp_path(name);
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace

TEST(CliMeasure, ParallelRealizationsAreTheSerialFilesByteForByte) {
  const auto s = scene_file("jobs.toml");
  const auto serial = test::temp_path("serial.h5"), parallel = test::temp_path("parallel.h5");
  const auto a = test::granfd("simulate -q --overwrite " + s.string() + " --set realizations=3 --jobs 1 -o " +
                              serial.string());
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b = test::granfd("simulate -q --overwrite " + s.string() + " --set realizations=3 --jobs 2 -o " +
                              parallel.string());
  ASSERT_EQ(b.exit_code, 0) << b.err;
  for (const char* r : {".r0000.h5", ".r0001.h5", ".r0002.h5"}) {
    const auto x = test::slurp(serial.parent_path() / (serial.stem().string() + r));
    const auto y = test::slurp(parallel.parent_path() / (parallel.stem().string() + r));
    ASSERT_FALSE(x.empty()) << r;
    EXPECT_TRUE(x == y) << r;
    EXPECT_NE(b.out.find(parallel.stem().string() + r), std::string::npos) << b.out;
  }
}

TEST(CliMeasure, AFailingRealizationStopsTheOthersAndIsOneLine) {
  const auto s = scene_file("jobs_fail.toml");
  const auto r = test::granfd("simulate -q " + s.string() + " --set realizations=4 --jobs 2 -o /nonexistent/x.h5");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/x.r000"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot create the file: No such file or directory"), std::string::npos) << r.err;  // why
}

TEST(CliMeasure, StopsWhenTheTargetsAreMetAndSaysSo) {
  const auto s = scene_file("measure.toml");
  const auto dir = fresh_folder("measure_met");
  const auto r = test::granfd("measure " + s.string() +
                              " --target temperature_ratio=0.01 --target global_einstein=3sigma --max-time 120 -o " +
                              dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("measure: every target met with 8 realizations"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("temperature_ratio:B"), std::string::npos) << r.out;
  // Each realization analysed into its partial, its trajectory deleted (--keep-trajectories keeps it).
  EXPECT_TRUE(std::filesystem::exists(dir / (s.stem().string() + ".partial.r0007.h5")));
  EXPECT_FALSE(std::filesystem::exists(dir / (s.stem().string() + ".r0007.h5")));
  EXPECT_FALSE(std::filesystem::exists(dir / (s.stem().string() + ".partial.r0008.h5")));
  EXPECT_NE(r.out.find("were deleted once analysed"), std::string::npos) << r.out;
  const auto record = nlohmann::json::parse(test::slurp(dir / "measure.json")).at("measure");
  EXPECT_EQ(record.at("met"), true) << record;
  EXPECT_EQ(record.at("realizations"), 8);
  EXPECT_EQ(record.at("kept").at("trajectories"), false);
  EXPECT_EQ(record.at("kept").at("partials"), 8);
  ASSERT_EQ(record.at("targets").size(), 2U) << record;  // T_B/T_A (the ratio of B to A) and the global check
  EXPECT_EQ(record.at("targets").at(0).at("name"), "temperature_ratio:B");
  EXPECT_TRUE(record.at("targets").at(0).at("reached").is_number()) << record;  // numbers as numbers
  EXPECT_EQ(record.at("targets").at(0).at("goal"), 0.01) << record;
  EXPECT_EQ(record.at("targets").at(0).at("unit"), "relative error") << record;
  EXPECT_EQ(record.at("targets").at(1).at("met"), true);
  // The folder is not overwritten by accident.
  const auto again = test::granfd("measure " + s.string() + " --target temperature_ratio=0.01 -o " + dir.string());
  EXPECT_EQ(again.exit_code, 2) << again.err;
}

TEST(CliMeasure, TheTimeLimitStopsItAndSaysWhatWasReached) {
  const auto s = scene_file("measure_slow.toml");
  const auto dir = fresh_folder("measure_unmet");
  const auto r = test::granfd("measure " + s.string() +
                              " --target einstein_ratio=0.0001 --max-time 3 --min-realizations 2 --jobs 2 -o " +
                              dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("measure: targets NOT met (--max-time 3 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("einstein_ratio:A: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("NOT met"), std::string::npos) << r.out;
  EXPECT_EQ(nlohmann::json::parse(test::slurp(dir / "measure.json")).at("measure").at("met"), false);
}

TEST(CliMeasure, ATargetTheSceneCannotGiveStopsAfterTheFirstRound) {
  // The scene has no kicks: no R-C temperature, however many realizations.
  const auto s = scene_file("measure_norc.toml");
  const auto dir = fresh_folder("measure_norc");
  const auto r = test::granfd("measure " + s.string() + " --target rc_ratio=0.02 --max-time 100 -o " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--target rc_ratio:A: the scene's runs give no such number (skipped response"),
            std::string::npos)
      << r.err;
}

TEST(CliMeasure, BadTargetsAreOneLine) {
  const auto s = scene_file("measure_bad.toml");
  const auto dir = fresh_folder("measure_bad");
  for (const char* t : {"temperature", "temperature=abc", "frobnicate=0.1", "global_einstein=0.1",
                               "temperature=5sigma", "global.mobility:A=0.1", "temperature=-1", "temperature:C=0.1"}) {
    const auto r = test::granfd("measure " + s.string() + " --target " + t + " --max-time 30 -o " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << t << ": " << r.err;
    EXPECT_NE(r.err.find("--target"), std::string::npos) << t << ": " << r.err;
  }
}

}  // namespace granfd

namespace granfd {

TEST(CliMeasure, ItsPartialsGiveTheAnalysisOfItsKeptTrajectories) {
  // measure judges from the partials; with --keep-trajectories, analyze of the trajectories
  // themselves gives the same numbers (to 1e-12), and granfd merge of the partials the same table.
  const auto s = scene_file("measure_kept.toml");
  const auto dir = fresh_folder("measure_kept");
  const auto r =
      test::granfd("measure " + s.string() + " --target temperature_ratio=0.5 --keep-trajectories -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("kept: the trajectories"), std::string::npos) << r.out;
  // The trajectories' glob does not take the partials, nor the reverse.
  const std::string stem = (dir / s.stem()).string();
  const auto a = test::granfd("analyze '" + stem + ".r*.h5' --json " + (dir / "analyze.json").string());
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto measured = nlohmann::json::parse(test::slurp(dir / "measure.json"));
  const auto analysed = nlohmann::json::parse(test::slurp(dir / "analyze.json"));
  for (const auto* part : {"species", "global"})
    EXPECT_GT(test::expect_same_numbers(measured.at(part), analysed.at(part), part), 0U) << part;
  const auto m = test::granfd("merge " + stem + ".partial.r*.h5");
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(m.out, a.out);
}

}  // namespace granfd
