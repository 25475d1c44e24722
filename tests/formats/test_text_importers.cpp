// LAMMPS dumps and extended XYZ files, written here from a trajectory with known positions, in
// every layout the readers claim to accept; and `import` of them into the granfd contract.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "granfd/core/error.hpp"
#include "granfd/formats/import.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/unwrap.hpp"
#include "granfd/formats/validate.hpp"
#include "synthetic.hpp"

namespace granfd {

namespace {

std::string g17(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

enum class Coordinates { wrapped_with_images, unwrapped_xyz, scaled, scaled_unwrapped };

// A dump of test::Synthetic with shuffled columns, rows in a scrambled order, and a flat z.
std::string lammps_dump(const test::Synthetic& s, Coordinates coordinates) {
  std::ostringstream o;
  for (std::size_t t = 0; t < s.n_frames; ++t) {
    o << "ITEM: TIMESTEP\n" << 10 * t << "\nITEM: NUMBER OF ATOMS\n" << s.n_particles << "\n";
    o << "ITEM: BOX BOUNDS pp pp pp\n0 " << s.box << "\n0 " << s.box << "\n-0.5 0.5\n";
    switch (coordinates) {
      case Coordinates::wrapped_with_images:
        o << "ITEM: ATOMS vy type x id y z vx ix iy iz\n";
        break;
      case Coordinates::unwrapped_xyz:
        o << "ITEM: ATOMS id xu yu zu type vx vy\n";
        break;
      case Coordinates::scaled:
        o << "ITEM: ATOMS xs id ys type\n";
        break;
      case Coordinates::scaled_unwrapped:
        o << "ITEM: ATOMS type id xsu ysu\n";
        break;
    }
    for (std::size_t r = 0; r < s.n_particles; ++r) {
      const std::size_t i = (3 * r + t) % s.n_particles;  // a different row order in every frame
      const double ux = s.unwrapped(t, i, 0), uy = s.unwrapped(t, i, 1);
      const auto fx = fold_into_box(ux, s.box), fy = fold_into_box(uy, s.box);
      const int type = i % 3 == 0 ? 2 : 1;
      const std::size_t id = 100 + 2 * i;  // sparse ids
      switch (coordinates) {
        case Coordinates::wrapped_with_images:
          o << g17(s.velocity(i, 1)) << ' ' << type << ' ' << g17(fx.x) << ' ' << id << ' ' << g17(fy.x) << " 0 "
            << g17(s.velocity(i, 0)) << ' ' << fx.image << ' ' << fy.image << " 0\n";
          break;
        case Coordinates::unwrapped_xyz:
          o << id << ' ' << g17(ux) << ' ' << g17(uy) << " 0 " << type << ' ' << g17(s.velocity(i, 0)) << ' '
            << g17(s.velocity(i, 1)) << '\n';
          break;
        case Coordinates::scaled:
          o << g17(fx.x / s.box) << ' ' << id << ' ' << g17(fy.x / s.box) << ' ' << type << '\n';
          break;
        case Coordinates::scaled_unwrapped:
          o << type << ' ' << id << ' ' << g17(ux / s.box) << ' ' << g17(uy / s.box) << '\n';
          break;
      }
    }
  }
  return o.str();
}

std::vector<double> unwrapped(TrajectoryReader& reader) {
  Unwrapper u(reader.info(), UnwrapMode::automatic);
  const auto b = reader.read(0, reader.info().n_frames, u.required_fields());
  const auto x = u.unwrap(b);
  return {x.begin(), x.end()};
}

void expect_synthetic_displacements(const test::Synthetic& s, const std::vector<double>& x, double tolerance) {
  const std::size_t stride = s.n_particles * 2;
  ASSERT_EQ(x.size(), s.n_frames * stride);
  for (std::size_t t = 0; t < s.n_frames; ++t)
    for (std::size_t i = 0; i < s.n_particles; ++i)
      for (int a = 0; a < 2; ++a) {
        const double got = x[t * stride + i * 2 + a] - x[i * 2 + a];
        const double want = s.unwrapped(t, i, a) - s.unwrapped(0, i, a);
        ASSERT_NEAR(got, want, tolerance) << "frame " << t << " particle " << i;
      }
}

}  // namespace

TEST(LammpsDump, EveryCoordinateLayoutGivesTheSameTrajectory) {
  const test::Synthetic s;
  for (auto layout : {Coordinates::wrapped_with_images, Coordinates::unwrapped_xyz, Coordinates::scaled,
                      Coordinates::scaled_unwrapped}) {
    const auto path = test::temp_path("layout" + std::to_string(static_cast<int>(layout)) + ".lammpstrj");
    std::ofstream(path) << lammps_dump(s, layout);
    auto reader = open_trajectory(path);
    const auto& info = reader->info();
    EXPECT_EQ(info.format, "LAMMPS dump");
    EXPECT_EQ(info.dimension, 2);
    EXPECT_EQ(info.n_particles, s.n_particles);
    EXPECT_EQ(info.n_frames, s.n_frames);
    EXPECT_EQ(info.id.front(), 100);  // rows sorted by id
    EXPECT_EQ(info.species_names, (std::vector<std::string>{"1", "2"}));
    EXPECT_EQ(info.species[0], 1);  // id 100 is particle 0, type 2
    // Scaled coordinates lose a few ulps in x = xs·L.
    expect_synthetic_displacements(s, unwrapped(*reader), 1e-12 * s.box * 10);
    if (layout == Coordinates::wrapped_with_images) {
      EXPECT_TRUE(info.fields.contains(Field::velocity));
      const auto b = reader->read(3, 1, Field::velocity);
      EXPECT_DOUBLE_EQ(b.velocity[2 * 4 + 1], s.velocity(4, 1));
    }
  }
}

TEST(LammpsDump, DimensionCanBeForced) {
  const test::Synthetic s;
  const auto path = test::temp_path("forced.lammpstrj");
  std::ofstream(path) << lammps_dump(s, Coordinates::unwrapped_xyz);
  ReaderOptions o;
  o.dimension = 3;
  EXPECT_EQ(open_trajectory(path, o)->info().dimension, 3);
}

// The dump with an ITEM: TIME block per frame, before or after its TIMESTEP.
std::string with_times(const std::string& dump, const std::vector<double>& times, bool before) {
  std::string text;
  std::size_t frame = 0, at = 0;
  while ((at = dump.find("ITEM: TIMESTEP\n", at)) != std::string::npos) {
    const std::size_t value_end = dump.find('\n', at + 15);
    const std::string time = "ITEM: TIME\n" + g17(times.at(frame)) + "\n";
    const std::size_t next = dump.find("ITEM: TIMESTEP\n", value_end);
    const std::string rest =
        dump.substr(value_end + 1, (next == std::string::npos ? dump.size() : next) - value_end - 1);
    text +=
        before ? time + dump.substr(at, value_end + 1 - at) + rest : dump.substr(at, value_end + 1 - at) + time + rest;
    ++frame, at = value_end;
  }
  return text;
}

TEST(LammpsDump, TimeIsReadBeforeOrAfterTheTimestep) {
  // LAMMPS writes ITEM: TIME before ITEM: TIMESTEP (dump_modify time yes); other writers after.
  const test::Synthetic s;
  const std::string dump = lammps_dump(s, Coordinates::unwrapped_xyz);
  std::vector<double> times;
  for (std::size_t t = 0; t < s.n_frames; ++t) times.push_back(0.25 * static_cast<double>(t));
  for (const bool before : {true, false}) {
    const auto path = test::temp_path(std::string("time_") + (before ? "before" : "after") + ".lammpstrj");
    std::ofstream(path) << with_times(dump, times, before);
    const auto reader = open_trajectory(path);
    ASSERT_EQ(reader->info().time.size(), s.n_frames) << before;
    EXPECT_EQ(reader->info().time.back(), times.back()) << before;
  }
  // A time that decreases is refused, naming the frame.
  std::swap(times[1], times[2]);
  const auto path = test::temp_path("time_decreasing.lammpstrj");
  std::ofstream(path) << with_times(dump, times, true);
  try {
    (void)open_trajectory(path);
    FAIL() << "a decreasing time was accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("time does not increase at frame 2"), std::string::npos) << e.what();
  }
}

TEST(LammpsDump, AFlatZColumnThatMovesLaterIsRefusedWhenItsFrameIsRead) {
  // d = 2 is taken from a z column that is flat in the first frame; a later frame's z is checked.
  const test::Synthetic s;
  std::string dump = lammps_dump(s, Coordinates::unwrapped_xyz);
  const auto path = test::temp_path("moving_z.lammpstrj");
  std::ofstream(path) << dump;
  auto reader = open_trajectory(path);
  ASSERT_EQ(reader->info().dimension, 2);
  EXPECT_NE(reader->info().warnings.back().find("the z column is flat"), std::string::npos);
  // Frame 3's first atom line (a frame the open does not sample): its z (the fourth word) 0
  // becomes 0.5.
  std::size_t items = 0;
  for (int k = 0; k < 4; ++k) items = dump.find("ITEM: ATOMS", items + 1);
  const std::size_t line = dump.find('\n', items) + 1;
  std::size_t word = line;
  for (int k = 0; k < 3; ++k) word = dump.find(' ', word) + 1;
  ASSERT_EQ(dump.substr(word, 2), "0 ");
  dump.replace(word, 1, "0.5");
  std::ofstream(path) << dump;
  reader = open_trajectory(path);
  (void)reader->read(0, 3, Field::position);
  (void)reader->read(0, s.n_frames, Field::velocity);  // velocities alone do not look at z
  try {
    (void)reader->read(3, 1, Field::position);
    FAIL() << "a moving z was read as flat";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("in frame 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("give option dimension 3"), std::string::npos) << e.what();
  }
}

TEST(Extxyz, APlainXyzFileIsCalledXyz) {
  const auto path = test::temp_path("plain.xyz");
  std::ofstream(path) << "2\nplain\nH 0 0 0\nH 1 1 0\n2\nplain\nH 0.1 0 0\nH 1 1.1 0\n";
  EXPECT_EQ(open_trajectory(path)->info().format, "XYZ");
}

TEST(LammpsDump, ChangingAtomCountIsRefused) {
  test::Synthetic s;
  s.n_frames = 2;
  std::string text = lammps_dump(s, Coordinates::scaled);
  text +=
      "ITEM: TIMESTEP\n99\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 1\nITEM: ATOMS xs id ys "
      "type\n0.5 100 0.5 2\n";
  const auto path = test::temp_path("count.lammpstrj");
  std::ofstream(path) << text;
  try {
    (void)open_trajectory(path);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("has 1 atoms, the first frame 7"), std::string::npos) << e.what();
  }
}

TEST(LammpsDump, TriclinicBoxIsRefused) {
  const auto path = test::temp_path("tri.lammpstrj");
  std::ofstream(path) << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"
                         "0 10 0.5\n0 10 0\n0 1 0\nITEM: ATOMS id x y\n1 0.5 0.5\n";
  EXPECT_THROW((void)open_trajectory(path), FormatError);
}

TEST(Extxyz, PropertiesAndLatticeAreRead) {
  const test::Synthetic s;
  std::ostringstream o;
  for (std::size_t t = 0; t < s.n_frames; ++t) {
    o << s.n_particles << "\nLattice=\"" << s.box << " 0 0 0 " << s.box
      << " 0 0 0 1\" Properties=species:S:1:pos:R:3:masses:R:1:momenta:R:3 "
      << "pbc=\"T T F\" time=" << g17(s.dt * static_cast<double>(t)) << " step=" << 10 * t << "\n";
    for (std::size_t i = 0; i < s.n_particles; ++i) {
      const double m = i % 3 == 0 ? 3.0 : 1.0;
      o << (i % 3 == 0 ? "B" : "A") << ' ' << g17(s.unwrapped(t, i, 0)) << ' ' << g17(s.unwrapped(t, i, 1)) << " 0 "
        << g17(m) << ' ' << g17(m * s.velocity(i, 0)) << ' ' << g17(m * s.velocity(i, 1)) << " 0\n";
    }
  }
  const auto path = test::temp_path("synthetic.extxyz");
  std::ofstream(path) << o.str();
  auto reader = open_trajectory(path);
  const auto& info = reader->info();
  EXPECT_EQ(info.dimension, 2);
  EXPECT_EQ(info.box.edges, (std::vector<double>{10.0, 10.0}));
  EXPECT_DOUBLE_EQ(info.time.back(), s.dt * static_cast<double>(s.n_frames - 1));
  EXPECT_EQ(info.step.back(), static_cast<std::int64_t>(10 * (s.n_frames - 1)));
  EXPECT_DOUBLE_EQ(info.species_mass(1), 3.0);
  ASSERT_TRUE(info.fields.contains(Field::velocity));
  const auto b = reader->read(0, 1, Field::velocity);
  EXPECT_NEAR(b.velocity[0], s.velocity(0, 0), 1e-15);
  expect_synthetic_displacements(s, unwrapped(*reader), 1e-12);
}

TEST(Extxyz, TriclinicLatticeIsRefused) {
  const auto path = test::temp_path("tri.extxyz");
  std::ofstream(path) << "1\nLattice=\"10 1 0 0 10 0 0 0 10\" Properties=species:S:1:pos:R:3\nH 0 0 0\n";
  try {
    (void)open_trajectory(path);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("triclinic"), std::string::npos);
  }
}

TEST(Import, LammpsDumpToTheContractLosesNothing) {
  const test::Synthetic s;
  for (auto layout : {Coordinates::wrapped_with_images, Coordinates::unwrapped_xyz, Coordinates::scaled}) {
    const auto dump = test::temp_path("in" + std::to_string(static_cast<int>(layout)) + ".lammpstrj");
    std::ofstream(dump) << lammps_dump(s, layout);
    const auto h5 = test::temp_path("out" + std::to_string(static_cast<int>(layout)) + ".h5");
    ReaderOptions options;
    EXPECT_THROW((void)import_trajectory(dump, h5, options), FormatError);  // no time: needs --dt
    options.dt = 0.05;
    EXPECT_THROW((void)import_trajectory(dump, h5, options), FormatError);  // no masses: needs --mass
    options.masses = {{"1", 1.0}, {"2", 3.0}};
    const auto summary = import_trajectory(dump, h5, options);
    EXPECT_EQ(summary.n_frames, s.n_frames);
    EXPECT_TRUE(validate_trajectory(h5).empty());
    auto source = open_trajectory(dump);
    auto copy = open_trajectory(h5);
    EXPECT_EQ(copy->info().creator, "granfd");
    EXPECT_EQ(copy->info().species_names, source->info().species_names);
    EXPECT_EQ(copy->info().species, source->info().species);
    EXPECT_DOUBLE_EQ(copy->info().species_mass(1), 3.0);
    EXPECT_DOUBLE_EQ(copy->info().time[3], 0.05 * 30);
    EXPECT_EQ(copy->info().fields.contains(Field::velocity), source->info().fields.contains(Field::velocity));
    const auto a = unwrapped(*source);
    const auto b = unwrapped(*copy);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
      ASSERT_NEAR(a[k], b[k], 4 * std::numeric_limits<double>::epsilon() * (s.box + std::abs(a[k]))) << k;
  }
}

}  // namespace granfd
