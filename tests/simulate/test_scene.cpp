// Scenes: every key validated, unknown keys refused, messages name the file, key and value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "granfd/core/error.hpp"
#include "granfd/simulate/run.hpp"
#include "granfd/simulate/scene.hpp"

namespace granfd {

namespace {
const std::string base = R"(
method = "dsmc-homogeneous"
seed = 3
[box]
number_density = 0.1
[[species]]
name = "A"
count = 10
mass = 1.0
[[species]]
name = "B"
count = 5
mass = 2.0
[restitution]
AA = 0.9
AB = 0.8
BB = 0.7
[thermostat]
kind = "white-noise"
xi0_squared = 1.0
[time]
dt = 0.01
production = 1.0
)";

std::string error_of(const std::string& text) {
  try {
    (void)parse_scene(text, "s.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}
}  // namespace

TEST(Scene, ParsesAValidScene) {
  const Scene s = parse_scene(base, "s.toml");
  EXPECT_EQ(s.n_particles(), 15U);
  EXPECT_DOUBLE_EQ(s.number_density(), 0.1);
  EXPECT_DOUBLE_EQ(s.alpha[0][1], 0.8);
  EXPECT_DOUBLE_EQ(s.alpha[1][0], 0.8);
  EXPECT_TRUE(s.thermostat.remove_com_velocity);  // default for ζ = 0
  EXPECT_TRUE(s.measurements.temperature);
  EXPECT_EQ(fields_needed(s.measurements), FieldSet(Field::velocity));
}

TEST(Scene, TestParticlesAreLeftOutOfTheDensityAndNeedDsmcAndAGas) {
  const std::string tracers = replace(base, "mass = 2.0", "mass = 2.0\ntest_particles = true");
  const Scene s = parse_scene(tracers, "s.toml");
  EXPECT_TRUE(s.species[1].test_particles);
  EXPECT_EQ(s.n_particles(), 15U);
  EXPECT_DOUBLE_EQ(s.volume(), 10 / 0.1);  // from the 10 of A alone
  EXPECT_DOUBLE_EQ(s.number_density(), 0.1);
  EXPECT_EQ(error_of(replace(tracers, "dsmc-homogeneous", "edmd")),
            "s.toml: species B has test_particles = true, which edmd cannot simulate (its contacts are geometric: use "
            "dsmc-homogeneous or dsmc-cells)");
  EXPECT_EQ(error_of(replace(tracers, "mass = 1.0", "mass = 1.0\ntest_particles = true")),
            "s.toml: every species has test_particles = true: test particles need a species that is not, to collide "
            "with");
}

TEST(Scene, RefusesBadValuesNamingFileKeyAndValue) {
  EXPECT_EQ(error_of(replace(base, "AB = 0.8", "AB = 1.3")), "s.toml: [restitution] AB = 1.3 is outside [0, 1]");
  EXPECT_EQ(error_of(replace(base, "mass = 2.0", "mass = -2.0")),
            "s.toml: [species.1] mass = -2 is outside (0, 1e+12]");
  EXPECT_EQ(error_of(replace(base, "mass = 2.0", "mass = 0")), "s.toml: [species.1] mass = 0 is outside (0, 1e+12]");
  EXPECT_EQ(error_of(replace(base, "dt = 0.01", "dt = 0.01\nfoo = 1")), "s.toml: [time] foo is not a known key");
  EXPECT_EQ(error_of(replace(base, "seed = 3", "seed = 3\nsed = 4")), "s.toml: sed is not a known key");
  EXPECT_EQ(error_of(replace(base, "BB = 0.7\n", "")), "s.toml: [restitution] B-B is missing (or give all = α)");
  EXPECT_NE(error_of(replace(base, "\"white-noise\"", "\"hot\""))
                .find("kind = \"hot\" is not one of white-noise, heat-bath, none"),
            std::string::npos);
  EXPECT_NE(error_of(replace(base, "production = 1.0", "production = 1.005")).find("not a multiple of dt"),
            std::string::npos);
  EXPECT_NE(error_of(replace(base, "number_density = 0.1", "side = 10\nnumber_density = 0.1")).find("exactly one of"),
            std::string::npos);
  EXPECT_NE(error_of(base + "measurements = [\"mobility\"]\n").find("not a known key"), std::string::npos);
  EXPECT_NE(error_of("seed = 1\nmethod = \"dsmc-homogeneous\"\nmeasurements = [\"mobility\"]\n" +
                     base.substr(base.find("[box]")))
                .find("[perturbation.drag] is missing"),
            std::string::npos);
  EXPECT_NE(error_of("x = [").find("TOML syntax error"), std::string::npos);
}

TEST(Scene, FieldsFollowTheMeasurements) {
  Measurements m;
  m.temperature = true;
  EXPECT_EQ(fields_needed(m), FieldSet(Field::velocity));  // no positions for temperature only
  m = {};
  m.msd = true;
  EXPECT_EQ(fields_needed(m), Field::position | Field::image);
  m.response = true;
  EXPECT_EQ(fields_needed(m), Field::position | Field::image | Field::velocity);
}

}  // namespace granfd

namespace granfd {

TEST(Scene, RefusesWhatItWouldOtherwiseMisreadOrClamp) {
  const std::string drag = "\n[perturbation.drag]\namplitude = 0.1\ntagged = ";
  EXPECT_NE(error_of(base + drag + "-5\n").find("tagged = -5 is not a count"), std::string::npos);
  EXPECT_NE(error_of(base + drag + "0\n").find("tags no particle"), std::string::npos);
  EXPECT_EQ(error_of(base + drag + "1\n"), "");  // an odd count (a single tracer) is allowed
  EXPECT_NE(error_of(replace(base, "number_density = 0.1", "number_density = 0.1\ncell_size = 1.0"))
                .find("cell_size is for dsmc-cells only"),
            std::string::npos);
  EXPECT_NE(error_of(replace(replace(base, "dsmc-homogeneous", "dsmc-cells"), "number_density = 0.1",
                             "number_density = 0.1\ncell_size = 1e-9"))
                .find("at most 8 cells per particle"),
            std::string::npos);
  EXPECT_NE(error_of(replace(base, "number_density = 0.1", "side = 1")).find("packing fraction 11.78"),
            std::string::npos);
  EXPECT_NE(error_of(replace(base, "dt = 0.01", "dt = 1e-300")).find("steps (at most 10^15)"), std::string::npos);
  EXPECT_NE(error_of(replace(base, "name = \"A\"", "name = 'A\xf0\xf0'")).find("is not UTF-8"), std::string::npos);
  EXPECT_NE(error_of(replace(base, "seed = 3", "seed = 3\x01")).find("control character 1"), std::string::npos);
  EXPECT_EQ(error_of(replace(base, "seed = 3", "seed = 3  # α is fine")), "");
  // The documented EDMD limit itself, φ = 0.5, is allowed despite the round-off of L = (V/φ)^{1/2}.
  EXPECT_EQ(
      error_of(replace(replace(base, "dsmc-homogeneous", "edmd"), "number_density = 0.1", "packing_fraction = 0.5")),
      "");
}

}  // namespace granfd

namespace granfd {

TEST(Scene, OverridesFromTheCommandLineAreCheckedAndKeptInTheText) {
  const auto path = std::filesystem::temp_directory_path() / "granfd-scene-overrides.toml";
  std::ofstream(path) << base;
  const Scene s = load_scene(path, {"time.production=2.0", "seed=7", "species.1.mass=5.0", "restitution.AB=0.6"});
  EXPECT_DOUBLE_EQ(s.production, 2.0);
  EXPECT_EQ(s.seed, 7U);
  EXPECT_DOUBLE_EQ(s.species[1].mass, 5.0);
  EXPECT_DOUBLE_EQ(s.alpha[0][1], 0.6);
  // The text kept is the overridden scene: parsed again, it is the same scene.
  EXPECT_EQ(s.text.rfind("# granfd-scene-overrides.toml with --set time.production=2.0", 0), 0U) << s.text;
  const Scene again = parse_scene(s.text, "kept");
  EXPECT_DOUBLE_EQ(again.production, 2.0);
  EXPECT_DOUBLE_EQ(again.species[1].mass, 5.0);
  EXPECT_DOUBLE_EQ(again.alpha[0][1], 0.6);
  auto refused = [&](const std::string& o) {
    try {
      (void)load_scene(path, {o});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused("time.dt").find("is not KEY=VALUE"), std::string::npos);
  EXPECT_NE(refused("species.9.mass=1.0").find("'9' is not an index of the 2 entries"), std::string::npos);
  EXPECT_NE(refused("time.foo=1").find("[time] foo is not a known key"), std::string::npos);
  EXPECT_NE(refused("restitution.AB=1.5").find("AB = 1.5 is outside [0, 1]"), std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace granfd

namespace granfd {

TEST(Scene, ValuesThatWouldCrashTheRunAreRefusedByCheck) {
  // A drag segment of no step (1e-300) divided by zero steps in the run (SIGFPE); a tiny
  // packing fraction gave EDMD a box it could not grid (SIGSEGV). Both are refused at parse time.
  const std::string drag = replace(base, "production = 1.0",
                                   "production = 1.0\n[perturbation.drag]\namplitude = 0.1\n"
                                   "tagged = 2\nsegment = 1e-300");
  EXPECT_NE(error_of(drag).find("segment = 1e-300 is shorter than one step"), std::string::npos) << error_of(drag);
  const std::string tiny = replace(base, "number_density = 0.1", "number_density = 1e-300");
  EXPECT_NE(error_of(tiny).find("[box] number_density makes a box side of"), std::string::npos) << error_of(tiny);
  const std::string phi = replace(base, "number_density = 0.1", "packing_fraction = 1e-300");
  EXPECT_NE(error_of(phi).find("[box] packing_fraction makes a box side of"), std::string::npos) << error_of(phi);
}

TEST(Scene, SubnormalValuesAreRefusedByCheck) {
  // A subnormal mass, ζ or ξ0² passed --check and then turned positions into NaN mid-run (exit 4
  // "position -nan … outside the box"); a subnormal density or drag amplitude was refused only by
  // the run or by analyze. Each is refused at parse time, naming the key and the value.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"mass = 2.0", "mass = 5e-324"},
      {"xi0_squared = 1.0", "xi0_squared = 1e-310"},
      {"xi0_squared = 1.0", "xi0_squared = 1.0\nzeta = 4e-320"},
      {"number_density = 0.1", "number_density = 5e-324"},
      {"number_density = 0.1", "packing_fraction = 5e-324"},
      {"production = 1.0", "production = 1.0\n[perturbation.drag]\namplitude = 1e-315\ntagged = 2"},
  };
  for (const auto& [from, to] : cases) {
    const std::string e = error_of(replace(base, from, to));
    EXPECT_NE(e.find("is subnormal"), std::string::npos) << to << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_EQ(error_of(replace(base, "xi0_squared = 1.0", "xi0_squared = 1.0\nzeta = 0")), "");  // zero is fine
}

}  // namespace granfd
