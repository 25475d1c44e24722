// granfd info / validate / import end to end, on the shared samples and on bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "../formats/synthetic.hpp"
#include "run.hpp"

namespace granfd {

namespace {
const std::string samples = GRANFD_SAMPLES;
std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }
}  // namespace

TEST(Cli, MistypedNamesGetASuggestion) {
  for (const auto& [args, expect] : std::vector<std::pair<std::string, std::string>>{
           {"anlyze run.h5", "'anlyze' is not a subcommand: did you mean 'analyze'?"},
           {"simualte s.toml", "did you mean 'simulate'?"},
           {"frobnicate", "'frobnicate' is not a subcommand (granfd --help lists them)"},
           {"analyse run.h5 --blcks 3", "did you mean --blocks (not --blcks)?"},
           {"msd run.h5 --maxlag=3", "did you mean --max-lag (not --maxlag)?"},
           {"info --jsn run.h5", "did you mean --json (not --jsn)?"}}) {
    const auto r = test::granfd(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(expect), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1U) << r.err;
  }
  // A word far from every name gets no guess.
  EXPECT_EQ(test::granfd("analyze run.h5 --zzzzzzzz").err.find("did you mean"), std::string::npos);
}

TEST(Cli, HelpOnEverySubcommand) {
  // Every subcommand the top-level help lists (and each alias), so that a new one is covered.
  const auto top = test::granfd("--help");
  ASSERT_EQ(top.exit_code, 0);
  std::istringstream lines(top.out.substr(top.out.find("Subcommands:")));
  std::string line;
  std::vector<std::string> subcommands;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string word;
    while (words >> word) {
      const bool more = word.back() == ',';
      if (more) word.pop_back();
      subcommands.push_back(word);
      if (!more) break;
    }
  }
  for (const char* expected : {"info", "validate", "import", "export", "simulate", "measure", "analyze", "analyse",
                               "temperature", "msd", "mobility", "response", "fdr"})
    EXPECT_NE(std::find(subcommands.begin(), subcommands.end(), expected), subcommands.end()) << expected;
  for (const auto& sub : subcommands) {
    const auto r = test::granfd(sub + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, InfoOnEverySample) {
  for (const char* f : {"lammps-h5md/lammps2d_h5md.h5", "lammps-h5md/lammps2d_h5md_write_dump.h5",
                        "pyh5md/example_for_1.1.h5", "pyh5md/walk_1d.h5", "lammps/dump.wrapped.lammpstrj",
                        "lammps/dump.unwrapped.lammpstrj", "ase/lammps2d.extxyz"}) {
    const auto r = test::granfd("info " + samples + "/" + f);
    EXPECT_EQ(r.exit_code, 0) << f << r.err;
    EXPECT_NE(r.out.find("particles:"), std::string::npos) << f;
  }
  const auto json = test::granfd("info --json " + samples + "/lammps-h5md/lammps2d_h5md.h5");
  EXPECT_EQ(json.exit_code, 0);
  EXPECT_NE(json.out.find("\"n_particles\": 400"), std::string::npos) << json.out;
  EXPECT_NE(json.out.find("\"format_version\": \"1.0\""), std::string::npos);
  const auto mdtraj = test::granfd("info " + samples + "/mdtraj/mdtraj_lammps2d.h5");
  EXPECT_EQ(mdtraj.exit_code, 3);
  EXPECT_EQ(lines(mdtraj.err), 1U) << mdtraj.err;
}

TEST(Cli, ImportThenValidate) {
  const auto out = test::temp_path("dump.h5").string();
  const auto bad = test::granfd("import " + samples + "/lammps/dump.unwrapped.lammpstrj -o " + out);
  EXPECT_EQ(bad.exit_code, 3);  // no time
  EXPECT_NE(bad.err.find("--dt"), std::string::npos) << bad.err;
  const auto r = test::granfd("import " + samples + "/lammps/dump.unwrapped.lammpstrj -o " + out + " --dt 0.001");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("21 frames of 400 particles"), std::string::npos) << r.out;
  const auto v = test::granfd("validate " + out);
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  const auto info = test::granfd("info " + out);
  EXPECT_NE(info.out.find("time:        0 … 20, spacing 1"), std::string::npos) << info.out;

  const auto h5md = test::temp_path("lammps_h5md.h5").string();
  const auto r2 = test::granfd("import " + samples + "/lammps-h5md/lammps2d_h5md.h5 -o " + h5md +
                               " --mass 1=0.6667 --mass 2=1.829");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(test::granfd("validate " + h5md).exit_code, 0);
  const auto xyz = test::temp_path("xyz.h5").string();
  const auto r3 =
      test::granfd("import " + samples + "/ase/lammps2d.extxyz -o " + xyz + " --dt 4 --mass H=1.008 --mass He=4.0026");
  ASSERT_EQ(r3.exit_code, 0) << r3.err;
  EXPECT_EQ(test::granfd("validate " + xyz).exit_code, 0);
}

TEST(Cli, ValidateReadsAForeignFileAndListsItsDifferencesFromTheContract) {
  // A valid LAMMPS H5MD file is readable: its departures from granfd's own contract are listed,
  // and are not problems (exit 0).
  const auto r = test::granfd("validate " + samples + "/lammps-h5md/lammps2d_h5md.h5");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("readable: every frame reads"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lammps2d_h5md.h5: H5MD version 1.0, the contract is 1.1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/particles/all/mass is missing"), std::string::npos) << r.out;
  // A foreign file that does not read is still a problem.
  const auto bad = test::temp_path("bad_species.lammpstrj");
  std::ofstream(bad) << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n-0.5 0.5\n"
                        "ITEM: ATOMS id type x y z\n1 1 0.5 nan 0\n";
  EXPECT_EQ(test::granfd("validate " + bad.string()).exit_code, 3);
}

TEST(Cli, ExitCodes) {
  EXPECT_EQ(test::granfd("").exit_code, 2);
  EXPECT_EQ(test::granfd("nonsense").exit_code, 2);
  EXPECT_EQ(test::granfd("info").exit_code, 2);
  const auto missing = test::granfd("info /nonexistent/file.h5");
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_EQ(missing.err, "granfd: /nonexistent/file.h5: no such file\n");
  const auto dt = test::granfd("info " + samples + "/lammps/dump.wrapped.lammpstrj --dt -1");
  EXPECT_EQ(dt.exit_code, 2);
  EXPECT_EQ(lines(dt.err), 1U);
  const auto mass = test::granfd("info " + samples + "/lammps/dump.wrapped.lammpstrj --mass 7=1");
  EXPECT_EQ(mass.exit_code, 2);
  EXPECT_NE(mass.err.find("no species '7'"), std::string::npos) << mass.err;
}

TEST(Cli, BadInputIsOneLineAndExitThree) {
  const auto empty = test::temp_path("empty.h5");
  std::ofstream(empty.string()).close();
  const auto text = test::temp_path("text.h5");
  std::ofstream(text.string()) << "hello\n";
  for (const auto& p : {empty, text}) {
    for (const char* sub : {"info", "import"}) {
      const auto r =
          test::granfd(std::string(sub) + " " + p.string() + (std::string(sub) == "import" ? " -o /tmp/x.h5" : ""));
      EXPECT_EQ(r.exit_code, 3) << sub << ' ' << p;
      EXPECT_EQ(lines(r.err), 1U) << r.err;
      EXPECT_NE(r.err.find(p.string()), std::string::npos) << r.err;
    }
  }
}

}  // namespace granfd
