// granfd simulate and analyze end to end from the command line.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../formats/synthetic.hpp"
#include "granfd/formats/trajectory.hpp"
#include "run.hpp"

namespace granfd {

namespace {
const std::string scene = R"(method = "dsmc-cells"
seed = 4
measurements = ["temperature", "msd", "mobility", "response"]
[box]
number_density = 0.2
[[species]]
name = "A"
count = 150
mass = 1.0
[[species]]
name = "B"
count = 50
mass = 4.0
[restitution]
all = 0.8
[thermostat]
kind = "white-noise"
xi0_squared = 0.1
[time]
dt = 0.05
equilibration = 10
production = 100
[output]
interval = 0.25
[perturbation.drag]
amplitude = 0.02
tagged = [40, 20]
segment = 10.0
[perturbation.kick]
amplitude = 0.05
mode = 1
interval = 5.0
)";
}  // namespace

TEST(Cli, CompressedRunHoldsTheSameTrajectory) {
  // [output] compression = "deflate": lossless, so the export of the same scene and seed is the
  // same text, and every per-frame field carries the shuffle and deflate filters.
  const auto scene_path = test::temp_path("compress.toml");
  std::ofstream(scene_path) << scene;
  const auto plain = test::temp_path("plain.h5"), packed = test::temp_path("packed.h5");
  const auto plain_xyz = test::temp_path("plain.extxyz"), packed_xyz = test::temp_path("packed.extxyz");
  const std::string common = "simulate " + scene_path.string() + " -q --set time.production=20 -o ";
  ASSERT_EQ(test::granfd(common + plain.string()).exit_code, 0);
  const auto sim = test::granfd(common + packed.string() + " --set 'output.compression=\"deflate\"'");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_EQ(test::granfd("validate " + packed.string()).exit_code, 0);
  ASSERT_EQ(test::granfd("export " + plain.string() + " -o " + plain_xyz.string() + " --to extxyz").exit_code, 0);
  ASSERT_EQ(test::granfd("export " + packed.string() + " -o " + packed_xyz.string() + " --to extxyz").exit_code, 0);
  const std::string a = test::slurp(plain_xyz), b = test::slurp(packed_xyz);
  EXPECT_GT(a.size(), 100000U);
  EXPECT_TRUE(a == b) << "the compressed run exports differently";
  const hid_t f = H5Fopen(packed.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const char* field : {"position", "image", "velocity"}) {
    const hid_t ds = H5Dopen2(f, (std::string("/particles/all/") + field + "/value").c_str(), H5P_DEFAULT);
    const hid_t dcpl = H5Dget_create_plist(ds);
    unsigned flags = 0, level = 0;
    std::size_t n = 1;
    EXPECT_GE(H5Pget_filter_by_id2(dcpl, H5Z_FILTER_SHUFFLE, &flags, &n, &level, 0, nullptr, nullptr), 0) << field;
    n = 1;
    EXPECT_GE(H5Pget_filter_by_id2(dcpl, H5Z_FILTER_DEFLATE, &flags, &n, &level, 0, nullptr, nullptr), 0) << field;
    EXPECT_EQ(level, 1U) << field;
    H5Pclose(dcpl);
    H5Dclose(ds);
  }
  H5Fclose(f);
  const auto bad = test::granfd(common + packed.string() + " --overwrite --set 'output.compression=\"lzf\"'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("compression"), std::string::npos) << bad.err;
}

TEST(Cli, SimulateThenAnalyze) {
  const auto scene_path = test::temp_path("scene.toml");
  std::ofstream(scene_path) << scene;
  const auto out = test::temp_path("run.h5");
  const auto sim = test::granfd("simulate " + scene_path.string() + " -o " + out.string());
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_NE(sim.out.find("401 frames (position, image, velocity)"), std::string::npos) << sim.out;
  EXPECT_EQ(test::granfd("validate " + out.string()).exit_code, 0);
  const auto json = test::temp_path("r.json"), results = test::temp_path("r.h5");
  const auto an = test::granfd("analyze " + out.string() + " --json " + json.string() + " -o " + results.string());
  ASSERT_EQ(an.exit_code, 0) << an.err;
  EXPECT_NE(an.out.find("Eq. (global) prediction"), std::string::npos) << an.out;
  const std::string j = test::slurp(json);
  for (const char* key : {"\"species\"", "\"einstein_temperature\"", "\"rc_temperature\"", "\"series\"", "\"msd_A\"",
                          "\"chi_B\"", "\"response_global\"", "\"correlation_A\"", "\"einstein_prediction\""})
    EXPECT_NE(j.find(key), std::string::npos) << key;
  // --plot: PNG files rendered by gnuplot, with their data and scripts.
  const auto plots = test::temp_path("plots");
  const auto pl = test::granfd("analyze " + out.string() + " --plot " + plots.string());
  ASSERT_EQ(pl.exit_code, 0) << pl.err;
  for (const char* name : {"msd.png", "einstein.png", "response.png"}) {
    std::ifstream png(plots / name, std::ios::binary);
    char magic[4] = {};
    png.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << name;
    EXPECT_TRUE(std::filesystem::exists(plots / (std::string(name).substr(0, std::string(name).size() - 4) + ".gp"))) << name;
  }
  hid_t f = H5Fopen(results.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const char* path : {"/observables/analysis/msd_A/value", "/observables/analysis/chi_B/error",
                           "/observables/analysis/response_A/count", "/observables/analysis/scalars/temperature_A",
                           "/observables/analysis/scalars/einstein_prediction_global",
                           "/observables/analysis/scalars/temperature_ratio_B", "/observables/analysis/scalars/rc_ratio_A"})
    EXPECT_GT(H5Lexists(f, path, H5P_DEFAULT), 0) << path;
  // The results file holds everything the JSON does: the document itself, byte for byte, and the
  // samples behind each number.
  const hid_t doc = H5Dopen2(f, "/parameters/granfd/analysis_json", H5P_DEFAULT);
  ASSERT_GE(doc, 0);
  std::string bytes(static_cast<std::size_t>(H5Dget_storage_size(doc)), '\0');
  ASSERT_GE(H5Dread(doc, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()), 0);
  H5Dclose(doc);
  EXPECT_TRUE(bytes == j) << bytes.size() << " bytes against " << j.size();
  EXPECT_GT(H5Aexists_by_name(f, "/observables/analysis/scalars/temperature_A", "samples", H5P_DEFAULT), 0);
  H5Fclose(f);
  // `fdr`: the FD checks alone, the same numbers and words as analyze's, without D, mu or notes.
  const auto fdr = test::granfd("fdr " + out.string());
  ASSERT_EQ(fdr.exit_code, 0) << fdr.err;
  EXPECT_EQ(fdr.out.rfind("species  T ", 0), 0U) << fdr.out;
  EXPECT_EQ(fdr.out.find("N mass"), std::string::npos) << fdr.out;  // no D, mu columns
  EXPECT_EQ(fdr.out.find("msd: "), std::string::npos) << fdr.out;
  std::istringstream lines(an.out);
  std::size_t checks = 0;
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("A: ", 0) == 0 || line.rfind("B: ", 0) == 0 || line.rfind("global: ", 0) == 0) {
      ++checks;
      EXPECT_NE(fdr.out.find(line), std::string::npos) << line << " in\n" << fdr.out;
    }
  EXPECT_GE(checks, 5U) << an.out;  // D/mu and T_RC per species, and the global ones
}

TEST(Cli, SingleAnalyzersAndTheirErrors) {
  const auto scene_path = test::temp_path("scene.toml");
  std::ofstream(scene_path) << scene;
  const auto out = test::temp_path("run.h5");
  ASSERT_EQ(test::granfd("simulate -q " + scene_path.string() + " -o " + out.string()).exit_code, 0);
  for (const char* sub : {"temperature", "msd", "mobility", "response", "fdr"}) {
    const auto r = test::granfd(std::string(sub) + " " + out.string());
    EXPECT_EQ(r.exit_code, 0) << sub << r.err;
  }
  // mobility on a file without drag markers: one line, exit 2
  const auto lammps =
      test::granfd("mobility " + std::string(GRANFD_SAMPLES) + "/lammps/dump.unwrapped.lammpstrj --dt 0.001");
  EXPECT_EQ(lammps.exit_code, 2);
  EXPECT_NE(lammps.err.find("needs drag markers"), std::string::npos) << lammps.err;
  const auto no_v = test::granfd("temperature " + std::string(GRANFD_SAMPLES) + "/pyh5md/walk_1d.h5");
  EXPECT_EQ(no_v.exit_code, 2);
  EXPECT_NE(no_v.err.find("needs velocity"), std::string::npos) << no_v.err;
  const auto bad_scene = test::temp_path("bad.toml");
  std::ofstream(bad_scene)
      << "method = \"dsmc-homogeneous\"\nseed = 1\n[box]\nside = 1\n[[species]]\nname = \"A\"\ncount = 1\nmass = -1\n";
  const auto bad = test::granfd("simulate " + bad_scene.string() + " -o /tmp/x.h5");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("[species.0] mass = -1 is outside"), std::string::npos) << bad.err;  // from 0, as --set
  // The species a message names is the one --set names: counted from 0 in both.
  const auto set = test::granfd("simulate --check " + bad_scene.string() + " --set 'species.0.mass={a=1}'");
  EXPECT_EQ(set.exit_code, 2);
  EXPECT_NE(set.err.find("[species.0] mass = "), std::string::npos) << set.err;
  // A foreign file: the MSD of the LAMMPS run, straight from its text dump.
  const auto msd =
      test::granfd("msd " + std::string(GRANFD_SAMPLES) + "/lammps/dump.unwrapped.lammpstrj --dt 0.001 --blocks 2");
  EXPECT_EQ(msd.exit_code, 0) << msd.err;
}

TEST(Cli, SingleTracerThermometer) {
  // N_B = 1: an uncoupled heavy tracer in a driven gas (the paper's thermometer case B).
  const auto scene_path = test::temp_path("tracer.toml");
  std::ofstream(scene_path) << R"(method = "dsmc-homogeneous"
seed = 8
measurements = ["temperature", "msd", "mobility"]
[box]
number_density = 0.2
[[species]]
name = "gas"
count = 300
mass = 1.0
[[species]]
name = "tracer"
count = 1
mass = 4.0
coupled = false
[restitution]
all = 0.7
[thermostat]
kind = "heat-bath"
temperature = 1.0
gamma = 0.5
[time]
dt = 0.05
equilibration = 10
production = 400
[output]
interval = 0.5
[perturbation.drag]
amplitude = 0.05
tagged = [0, 1]
segment = 20.0
)";
  const auto out = test::temp_path("tracer.h5");
  ASSERT_EQ(test::granfd("simulate -q " + scene_path.string() + " -o " + out.string()).exit_code, 0);
  const auto json = test::temp_path("tracer.json");
  const auto r = test::granfd("analyze " + out.string() + " --json " + json.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tracer        1"), std::string::npos) << r.out;
  const std::string j = test::slurp(json);
  // The tracer's temperature, diffusion, mobility and Einstein temperature all carry errors.
  const auto at = j.find("\"name\": \"tracer\"");
  ASSERT_NE(at, std::string::npos);
  const std::string tracer = j.substr(at, j.find('}', j.find("\"rc_ratio\"", at)) - at);
  for (const char* key : {"\"temperature\": {", "\"diffusion\": {", "\"mobility\": {", "\"einstein_temperature\": {"})
    EXPECT_NE(tracer.find(key), std::string::npos) << key << " in " << tracer;
  // The χ–B plot has only the tracer's data (the gas is not dragged), under the tracer's name.
  const auto plots = test::temp_path("tracer plots, it's here");  // a space and a quote in the folder
  const auto p = test::granfd("analyze " + out.string() + " --plot \"" + plots.string() + "\"");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const std::string gp = test::slurp(plots / "einstein.gp");
  EXPECT_NE(gp.find("index 0 using 1:2:3:4 with xyerrorbars title 'tracer'"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("title 'gas'"), std::string::npos) << gp;

  // [output] particles = ["tracer"]: the same run (scene and seed) with only the tracer written
  // frame by frame. The tracer's D and μ are the same numbers; the gas's temperature comes from
  // the simulator's /observables; the file is a small fraction of the full one.
  const auto part = test::temp_path("tracer_only.h5");
  const auto sim = test::granfd("simulate -q " + scene_path.string() + " -o " + part.string() +
                                " --set 'output.particles=[\"tracer\"]'");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_LT(std::filesystem::file_size(part), std::filesystem::file_size(out) / 20);
  EXPECT_EQ(test::granfd("validate " + part.string()).exit_code, 0);
  EXPECT_NE(test::granfd("info " + part.string()).out.find("gas: count 0 of 300 (not written per particle), mass 1"),
            std::string::npos);
  const auto part_json = test::temp_path("tracer_only.json");
  const auto rp = test::granfd("analyze " + part.string() + " --json " + part_json.string());
  ASSERT_EQ(rp.exit_code, 0) << rp.err;
  EXPECT_NE(rp.out.find("gas         300"), std::string::npos) << rp.out;  // the system's N_s
  const auto full = nlohmann::json::parse(j), only = nlohmann::json::parse(test::slurp(part_json));
  for (const char* key : {"diffusion", "mobility"}) {
    EXPECT_EQ(only["species"][1][key]["value"], full["species"][1][key]["value"]) << key;
    EXPECT_TRUE(only["species"][0][key].is_null()) << key;  // no gas particle in the file
    EXPECT_TRUE(only["global"][key].is_null()) << key;
  }
  for (std::size_t s : {0U, 1U}) {  // two estimators of T_s from one run: far closer than the error
    const double a = only["species"][s]["temperature"]["value"], b = full["species"][s]["temperature"]["value"];
    EXPECT_LT(std::abs(a - b), only["species"][s]["temperature"]["error"].get<double>()) << s;
  }
  EXPECT_EQ(only["species"][0]["theory_temperature"], full["species"][0]["theory_temperature"]);
  // What [output] particles cannot do is refused, naming the key.
  for (const auto& [set, expect] : std::vector<std::pair<std::string, std::string>>{
           {"'output.particles=[\"dust\"]'", "names \"dust\", which is not a species"},
           {"'output.particles=[\"gas\"]'", "tags 1 particles of species tracer"},
           {"'output.particles=[]'", "must be a non-empty array"}}) {
    const auto bad = test::granfd("simulate -q " + scene_path.string() + " -o " + part.string() +
                                  " --overwrite --set " + set);
    EXPECT_EQ(bad.exit_code, 2) << set;
    EXPECT_NE(bad.err.find(expect), std::string::npos) << bad.err;
  }
}

TEST(Cli, EnsembleOfRealizations) {
  const auto scene_path = test::temp_path("scene.toml");
  std::ofstream(scene_path) << "realizations = 3\n" + scene;  // a top-level key: before the first table
  const auto out = test::temp_path("ens.h5");
  const auto sim = test::granfd("simulate -q --overwrite " + scene_path.string() + " -o " + out.string());
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const std::string pattern = (out.parent_path() / (out.stem().string() + ".r*.h5")).string();
  const auto an = test::granfd("analyze '" + pattern + "'");
  ASSERT_EQ(an.exit_code, 0) << an.err;
  EXPECT_NE(an.out.find("3 realizations (files)"), std::string::npos) << an.out;
}

}  // namespace granfd
