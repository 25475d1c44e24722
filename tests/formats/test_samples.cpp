// Every trajectory in tests/data/samples (written by LAMMPS, pyh5md, ASE, MDTraj) reads as its
// README says, or is refused in one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "granfd/core/error.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/unwrap.hpp"

namespace granfd {

namespace {
const std::filesystem::path samples = GRANFD_SAMPLES;

// Unwrapped positions of every frame, [frame][particle][axis].
std::vector<double> unwrapped_positions(TrajectoryReader& reader, UnwrapMode mode) {
  Unwrapper unwrapper(reader.info(), mode);
  const auto block = reader.read(0, reader.info().n_frames, unwrapper.required_fields());
  const auto u = unwrapper.unwrap(block);
  return {u.begin(), u.end()};
}
}  // namespace

TEST(Samples, LammpsH5md10) {
  auto reader = open_trajectory(samples / "lammps-h5md/lammps2d_h5md.h5");
  const auto& info = reader->info();
  EXPECT_EQ(info.format_version, "1.0");
  EXPECT_EQ(info.creator, "lammps");
  EXPECT_EQ(info.n_particles, 400U);
  EXPECT_EQ(info.dimension, 2);
  EXPECT_EQ(info.n_frames, 21U);
  EXPECT_EQ(info.fields, Field::position | Field::image | Field::velocity);
  EXPECT_EQ(info.positions, PositionConvention::wrapped);
  EXPECT_EQ(info.box.edges, (std::vector<double>{40.0, 40.0}));
  EXPECT_FALSE(info.box_varies);
  EXPECT_EQ(info.species_names, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(info.count(0) + info.count(1), 400U);
  EXPECT_FALSE(info.has_mass());
  EXPECT_DOUBLE_EQ(info.time.back(), 20.0);
  EXPECT_EQ(info.step.back(), 20000);
}

TEST(Samples, LammpsH5mdOneFrame) {
  auto reader = open_trajectory(samples / "lammps-h5md/lammps2d_h5md_write_dump.h5");
  EXPECT_EQ(reader->info().n_frames, 1U);
  EXPECT_EQ(reader->info().fields, FieldSet(Field::position));
}

TEST(Samples, Pyh5md11) {
  auto reader = open_trajectory(samples / "pyh5md/example_for_1.1.h5");
  const auto& info = reader->info();
  EXPECT_EQ(info.format_version, "1.1");
  EXPECT_EQ(info.n_particles, 32U);
  EXPECT_EQ(info.dimension, 3);
  EXPECT_EQ(info.n_frames, 4U);
  EXPECT_EQ(info.step, (std::vector<std::int64_t>{0, 1, 2, 10}));
  EXPECT_FALSE(info.has_time());
  EXPECT_TRUE(info.box_varies || info.box.edges.size() == 3);
  EXPECT_TRUE(info.has_mass());
  ReaderOptions with_dt;
  with_dt.dt = 0.5;
  auto timed = open_trajectory(samples / "pyh5md/example_for_1.1.h5", with_dt);
  EXPECT_DOUBLE_EQ(timed->info().time.back(), 5.0);
  EXPECT_TRUE(timed->info().time_from_dt);
}

TEST(Samples, Pyh5mdWalk1d) {
  auto reader = open_trajectory(samples / "pyh5md/walk_1d.h5");
  const auto& info = reader->info();
  EXPECT_EQ(info.dimension, 1);
  EXPECT_EQ(info.n_particles, 30U);
  EXPECT_EQ(info.n_frames, 800U);
  EXPECT_EQ(info.particle_group, "/particles/particles");
  EXPECT_EQ(info.positions, PositionConvention::open);
  const auto block = reader->read(799, 1, Field::position);
  for (double x : block.position) EXPECT_EQ(x, std::round(x));  // int32 positions
}

TEST(Samples, MdtrajIsRefusedInOneLine) {
  try {
    (void)open_trajectory(samples / "mdtraj/mdtraj_lammps2d.h5");
    FAIL() << "an MDTraj file was accepted";
  } catch (const FormatError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("mdtraj_lammps2d.h5"), std::string::npos);
    EXPECT_NE(message.find("not H5MD"), std::string::npos);
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
}

TEST(Samples, LammpsTextDumps) {
  auto wrapped = open_trajectory(samples / "lammps/dump.wrapped.lammpstrj");
  auto unwrapped = open_trajectory(samples / "lammps/dump.unwrapped.lammpstrj");
  for (auto* r : {wrapped.get(), unwrapped.get()}) {
    EXPECT_EQ(r->info().n_particles, 400U);
    EXPECT_EQ(r->info().dimension, 2);  // the z column is flat
    EXPECT_EQ(r->info().n_frames, 21U);
    EXPECT_NEAR(r->info().species_mass(0), 0.666667, 1e-12);
    EXPECT_NEAR(r->info().species_mass(1), 1.82933, 1e-12);
  }
  EXPECT_EQ(wrapped->info().positions, PositionConvention::wrapped);
  EXPECT_EQ(wrapped->info().fields, Field::position | Field::velocity);
  EXPECT_EQ(unwrapped->info().positions, PositionConvention::unwrapped);
  EXPECT_EQ(unwrapped->info().fields, Field::position | Field::image | Field::velocity);
  // Minimum-image unwrapping of the wrapped dump reproduces the displacements of the unwrapped
  // dump to its %g precision (the starting images, from equilibration, are not in the wrapped dump).
  const auto a = unwrapped_positions(*wrapped, UnwrapMode::automatic);
  const auto b = unwrapped_positions(*unwrapped, UnwrapMode::automatic);
  ASSERT_EQ(a.size(), b.size());
  // %g keeps 6 significant digits: a printed x is off by at most half a unit of its 6th digit.
  auto rounding = [](double x) {
    return 0.5 * std::pow(10.0, std::floor(std::log10(std::max(std::abs(x), 1e-300))) - 5);
  };
  const double wrapped_rounding = rounding(39.9999);  // wrapped coordinates lie in [0, 40)
  const std::size_t stride = 800;
  for (std::size_t k = stride; k < a.size(); ++k) {
    const double bound = 2 * wrapped_rounding + rounding(b[k]) + rounding(b[k % stride]);
    ASSERT_NEAR(a[k] - a[k % stride], b[k] - b[k % stride], bound) << k;
  }
}

TEST(Samples, LammpsH5mdMatchesUnwrappedTextDump) {
  // Same run: wrapped + images in H5MD, unwrapped with %g digits in the text dump.
  auto h5 = open_trajectory(samples / "lammps-h5md/lammps2d_h5md.h5");
  auto text = open_trajectory(samples / "lammps/dump.unwrapped.lammpstrj");
  const auto a = unwrapped_positions(*h5, UnwrapMode::automatic);
  const auto b = unwrapped_positions(*text, UnwrapMode::automatic);
  ASSERT_EQ(a.size(), b.size());
  // The text dump's %g: half a unit of the 6th significant digit.
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double bound = 0.5 * std::pow(10.0, std::floor(std::log10(std::max(std::abs(b[k]), 1e-300))) - 5);
    ASSERT_NEAR(a[k], b[k], bound) << k;
  }
}

TEST(Samples, AseExtxyz) {
  auto reader = open_trajectory(samples / "ase/lammps2d.extxyz");
  const auto& info = reader->info();
  EXPECT_EQ(info.n_particles, 400U);
  EXPECT_EQ(info.dimension, 2);
  EXPECT_EQ(info.n_frames, 6U);
  EXPECT_EQ(info.species_names, (std::vector<std::string>{"H", "He"}));
  EXPECT_EQ(info.fields, FieldSet(Field::position));  // momenta need masses
  ReaderOptions masses;
  masses.masses = {{"H", 1.008}, {"He", 4.0026}};
  auto with_mass = open_trajectory(samples / "ase/lammps2d.extxyz", masses);
  EXPECT_TRUE(with_mass->info().fields.contains(Field::velocity));
  // Frame k is frame 4k of the unwrapped LAMMPS dump.
  auto text = open_trajectory(samples / "lammps/dump.unwrapped.lammpstrj");
  const auto xyz = reader->read(5, 1, Field::position);
  const auto dump = text->read(20, 1, Field::position);
  for (std::size_t k = 0; k < xyz.position.size(); ++k) ASSERT_NEAR(xyz.position[k], dump.position[k], 1e-6) << k;
}

}  // namespace granfd
