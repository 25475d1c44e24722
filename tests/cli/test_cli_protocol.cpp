// Perturbation protocols (--protocol, docs/protocol.md): a granfd run with a drag and kicks,
// exported to a LAMMPS dump (which records neither) and imported back with the protocol that
// export writes, gets the same full analysis — μ_s, R_s, C_s, every FD ratio and check — as the
// original file; a protocol that does not fit its trajectory is refused in one line naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../formats/synthetic.hpp"
#include "json_compare.hpp"
#include "run.hpp"

namespace granfd {

namespace {

const std::string scene = R"(method = "dsmc-cells"
seed = 5
measurements = ["temperature", "msd", "mobility", "response"]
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
all = 0.8
[thermostat]
kind = "white-noise"
xi0_squared = 0.01
[time]
dt = 0.05
equilibration = 5
production = 200
[output]
interval = 0.5
[perturbation.drag]
amplitude = 0.01
tagged = 20
segment = 10.0
[perturbation.kick]
amplitude = 0.05
mode = 1
interval = 10.0
)";

struct Exported {
  std::filesystem::path dir, run, dump, protocol;
  std::string dt;
};

Exported simulate_and_export(const std::string& name) {
  Exported e;
  e.dir = test::temp_path(name);
  std::filesystem::create_directories(e.dir);
  std::ofstream(e.dir / "scene.toml") << scene;
  e.run = e.dir / "run.h5", e.dump = e.dir / "run.lammpstrj", e.protocol = e.dir / "protocol.toml";
  const auto s = test::granfd("simulate -q --overwrite " + (e.dir / "scene.toml").string() + " -o " + e.run.string());
  EXPECT_EQ(s.exit_code, 0) << s.err;
  const auto x = test::granfd("export " + e.run.string() + " --to lammps -o " + e.dump.string() + " --write-protocol " +
                              e.protocol.string() + " --overwrite");
  EXPECT_EQ(x.exit_code, 0) << x.err;
  const auto at = x.out.find("dt = ");
  EXPECT_NE(at, std::string::npos) << x.out;
  if (at != std::string::npos) e.dt = x.out.substr(at + 5, x.out.find_first_of(" \n", at + 5) - at - 5);
  return e;
}

}  // namespace

TEST(CliProtocol, AnExportedRunImportedWithItsProtocolGetsTheSameFullAnalysis) {
  const Exported e = simulate_and_export("protocol_roundtrip");
  const auto back = e.dir / "back.h5";
  const auto i = test::granfd("import " + e.dump.string() + " -o " + back.string() + " --dt " + e.dt +
                              " --species-map 1=A,2=B --protocol " + e.protocol.string());
  ASSERT_EQ(i.exit_code, 0) << i.err;
  const auto a = test::granfd("analyze " + e.run.string() + " --json " + (e.dir / "original.json").string());
  const auto b = test::granfd("analyze " + back.string() + " --json " + (e.dir / "imported.json").string());
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto original = nlohmann::json::parse(test::slurp(e.dir / "original.json"));
  const auto imported = nlohmann::json::parse(test::slurp(e.dir / "imported.json"));
  // The original run has what the kinetic theory needs; an import does not (no run parameters).
  const std::vector<std::string> skip = {"theory_temperature"};
  for (const auto* part : {"species", "global", "checks", "series", "fits"})
    EXPECT_GT(test::expect_same_numbers(original.at(part), imported.at(part), part, 1e-10, skip), 0U) << part;
  // What the protocol gave: the mobility of both species and the R–C temperatures.
  for (const auto& sp : imported.at("species")) {
    EXPECT_TRUE(sp.at("mobility").is_object()) << sp.dump();
    EXPECT_TRUE(sp.at("rc_ratio").is_object()) << sp.dump();
  }
  // analyze takes the protocol directly, without an import.
  const auto direct =
      test::granfd("analyze " + e.dump.string() + " --dt " + e.dt + " --species-map 1=A,2=B --protocol " +
                   e.protocol.string() + " --json " + (e.dir / "direct.json").string());
  ASSERT_EQ(direct.exit_code, 0) << direct.err;
  const auto from_dump = nlohmann::json::parse(test::slurp(e.dir / "direct.json"));
  test::expect_same_numbers(original.at("species"), from_dump.at("species"), "species", 1e-10, skip);
}

TEST(CliProtocol, AProtocolThatDoesNotFitItsTrajectoryIsOneLineNamingTheKey) {
  const Exported e = simulate_and_export("protocol_refusals");
  const std::string head = "analyze " + e.dump.string() + " --dt " + e.dt + " --protocol ";
  auto refusal = [&](const std::string& name, const std::string& text, const std::string& expected, int code = 2) {
    const auto path = e.dir / (name + ".toml");
    std::ofstream(path) << text;
    const auto r = test::granfd(head + path.string());
    EXPECT_EQ(r.exit_code, code) << name << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << name << ": " << r.err;
  };
  const std::string drag = "[drag]\nforce = [0.01, 0.0]\nplus = [1, 2]\nminus = [3, 4]\n";
  refusal("unknown_id", "[drag]\nforce = [0.01, 0.0]\nplus = [1, 999]\n[[drag.segment]]\non = 0\n",
          "[drag] plus holds id 999, which");
  refusal("before_the_run", drag + "[[drag.segment]]\non = -5\n",
          "[drag.segment.0] on = -5 is outside the trajectory's steps 0");
  refusal("off_before_on", drag + "[[drag.segment]]\non = 100\noff = 50\n",
          "[drag.segment.0] off = 50 is not after on = 100");
  refusal("overlapping", drag + "[[drag.segment]]\non = 0\noff = 100\n[[drag.segment]]\non = 50\n",
          "[drag.segment.1] on = 50 is before the previous segment is switched off");
  refusal("force_of_3", "[drag]\nforce = [0.01, 0.0, 0.0]\nplus = [1]\n[[drag.segment]]\non = 0\n",
          "is not 2 numbers (d = 2)");
  refusal("zero_force", "[drag]\namplitude = 0.0\nplus = [1]\n[[drag.segment]]\non = 0\n", "[drag] amplitude = 0");
  refusal("twice", "[drag]\nforce = [0.01, 0.0]\nplus = [1]\nminus = [1]\n[[drag.segment]]\non = 0\n", "twice");
  refusal("bad_sign", drag + "[[drag.segment]]\non = 0\nsigns = [1, 1, 2, -1]\n", "[drag.segment.0] signs holds 2");
  refusal("few_signs", drag + "[[drag.segment]]\non = 0\nsigns = [1, -1]\n",
          "[drag.segment.0] signs holds 2 signs for 4 tagged particles");
  refusal("between_frames", "[kicks]\namplitude = 0.05\n[[kicks.kick]]\nstep = 5\nsign = 1\n",
          "[kicks.kick.0] step = 5 is no frame's step");
  refusal("kick_signs", "[kicks]\namplitude = 0.05\n[[kicks.kick]]\nstep = 10\nsigns = [1, -1]\n",
          "[kicks.kick.0] signs holds 2 signs for 200 particles");
  refusal("axis", "[kicks]\namplitude = 0.05\naxis = \"z\"\n[[kicks.kick]]\nstep = 10\nsign = 1\n",
          "[kicks] axis = \"z\" is not one of x, y");
  refusal("unknown_key", drag + "[[drag.segment]]\non = 0\nstart = 3\n", "[drag.segment.0] start is not a known key");
  refusal("nothing", "# empty\n", "declares neither [drag] nor [kicks]");
  refusal("syntax", "[drag\n", "TOML syntax error");
  // A file that records its own markers keeps them.
  const auto r = test::granfd("analyze " + e.run.string() + " --protocol " + e.protocol.string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("records its own perturbation markers"), std::string::npos) << r.err;
}

}  // namespace granfd
