// granfd export: a granfd run as a LAMMPS dump and as extended XYZ, imported back, is the same
// trajectory (positions to rounding of the unwrapping, velocities, masses, species, steps, times).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../formats/synthetic.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/unwrap.hpp"
#include "run.hpp"

namespace granfd {

namespace {

const std::string scene = R"(method = "dsmc-homogeneous"
seed = 3
measurements = ["temperature", "msd"]
[box]
number_density = 0.1
[[species]]
name = "A"
count = 30
mass = 1.0
[[species]]
name = "B"
count = 20
mass = 3.0
[restitution]
all = 0.8
[thermostat]
kind = "white-noise"
xi0_squared = 0.1
[time]
dt = 0.05
equilibration = 5
production = 20
[output]
interval = 0.5
)";

// Unwrapped positions [frame][particle][axis] and velocities of a whole file.
struct Whole {
  TrajectoryInfo info;
  std::vector<double> unwrapped, velocity;
};

Whole read_whole(const std::filesystem::path& path) {
  auto reader = open_trajectory(path);
  Whole w{reader->info(), {}, {}};
  Unwrapper u(w.info, UnwrapMode::automatic);
  const auto block = reader->read(0, w.info.n_frames, u.required_fields() | Field::velocity);
  const auto x = u.unwrap(block);
  w.unwrapped.assign(x.begin(), x.end());
  w.velocity = block.velocity;
  return w;
}

// velocity_ulps: extended XYZ stores momenta m·v, from which v comes back to a rounding or two.
void expect_same_trajectory(const Whole& a, const Whole& b, bool up_to_first_frame_images, bool from_momenta = false) {
  ASSERT_EQ(a.info.n_frames, b.info.n_frames);
  ASSERT_EQ(a.info.n_particles, b.info.n_particles);
  ASSERT_EQ(a.info.dimension, b.info.dimension);
  EXPECT_EQ(a.info.step, b.info.step);
  EXPECT_EQ(a.info.time, b.info.time);
  EXPECT_EQ(a.info.species, b.info.species);
  EXPECT_EQ(a.info.mass, b.info.mass);
  EXPECT_EQ(a.info.box.edges, b.info.box.edges);
  if (!from_momenta) {
    EXPECT_EQ(a.velocity, b.velocity);  // 17 significant digits: exact
  } else {
    ASSERT_EQ(a.velocity.size(), b.velocity.size());
    for (std::size_t k = 0; k < a.velocity.size(); ++k)
      ASSERT_NEAR(a.velocity[k], b.velocity[k], 4e-16 * std::abs(a.velocity[k])) << k;
  }
  const std::size_t stride = a.info.n_particles * static_cast<std::size_t>(a.info.dimension);
  double worst = 0;
  for (std::size_t k = 0; k < a.unwrapped.size(); ++k) {
    // extended XYZ has no images: the path is unwrapped by minimum image from the first frame.
    const double shift = up_to_first_frame_images ? (a.unwrapped[k % stride] - b.unwrapped[k % stride]) : 0.0;
    worst = std::max(worst, std::abs(a.unwrapped[k] - b.unwrapped[k] - shift));
  }
  EXPECT_LT(worst, 1e-11);
}

}  // namespace

TEST(CliExport, LammpsDumpAndExtendedXyzImportBackToTheSameTrajectory) {
  const auto scene_path = test::temp_path("export.toml");
  std::ofstream(scene_path) << scene;
  const auto run = test::temp_path("export_run.h5");
  ASSERT_EQ(test::granfd("simulate -q --overwrite " + scene_path.string() + " -o " + run.string()).exit_code, 0);
  const Whole original = read_whole(run);
  for (const std::string to : {"lammps", "extxyz", "h5md3"}) {
    const auto text = test::temp_path("export." + to), back = test::temp_path("export_back_" + to + ".h5");
    const auto e = test::granfd("export " + run.string() + " --to " + to + " -o " + text.string());
    ASSERT_EQ(e.exit_code, 0) << e.err;
    EXPECT_NE(e.out.find("41 frames of 50 particles"), std::string::npos) << e.out;
    if (to == "h5md3") {
      // Three axes stored, z flat and marked as padding: read back in 2-D, without a warning.
      const Whole padded = read_whole(text);
      EXPECT_EQ(padded.info.stored_dimension, 3);
      EXPECT_TRUE(padded.info.warnings.empty()) << padded.info.warnings.front();
      expect_same_trajectory(original, padded, false);
      continue;
    }
    // The dump has no ITEM: TIME (MDAnalysis does not parse it): time = step · dt, with dt in the
    // summary; it names species by type (1, 2) and by element (A, B); the importer reads the type.
    std::string dt;
    if (to == "lammps") {
      const auto at = e.out.find("dt = ");
      ASSERT_NE(at, std::string::npos) << e.out;
      dt = " --dt " + e.out.substr(at + 5, e.out.find_first_of(" \n", at + 5) - at - 5);
    }
    const auto i = test::granfd("import " + text.string() + " -o " + back.string() +
                                (to == "lammps" ? " --species-map 1=A,2=B" + dt : ""));
    ASSERT_EQ(i.exit_code, 0) << i.err;
    const Whole imported = read_whole(back);
    EXPECT_EQ(imported.info.species_names, original.info.species_names) << to;
    expect_same_trajectory(original, imported, to == "extxyz", to == "extxyz");
  }
}

TEST(CliExport, BadRequestsAreOneLine) {
  const auto scene_path = test::temp_path("export_bad.toml");
  std::ofstream(scene_path) << scene;
  const auto run = test::temp_path("export_bad.h5");
  ASSERT_EQ(test::granfd("simulate -q --overwrite " + scene_path.string() + " -o " + run.string()).exit_code, 0);
  const auto r = test::granfd("export " + run.string() + " --to pdb -o " + test::temp_path("x.pdb").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--to 'pdb' is not one of lammps, extxyz, h5md3"), std::string::npos) << r.err;
  const auto same = test::granfd("export " + run.string() + " --to lammps -o " + run.string());
  EXPECT_EQ(same.exit_code, 2) << same.err;
  // An open box has no edges to write: refused, not made up (pyh5md's 1-D random walk).
  const auto walk = test::temp_path("walk.dump");
  const auto open =
      test::granfd("export " + std::string(GRANFD_SAMPLES) + "/pyh5md/walk_1d.h5 --to lammps -o " + walk.string());
  EXPECT_EQ(open.exit_code, 3) << open.err;
  EXPECT_NE(open.err.find("walk_1d.h5: has no box edges"), std::string::npos) << open.err;
  EXPECT_FALSE(std::filesystem::exists(walk));  // nothing half-written is left
}

}  // namespace granfd
