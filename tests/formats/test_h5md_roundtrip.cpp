// The writer and the reader agree on every field, marker and attribute of the file contract.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>

#include "granfd/core/error.hpp"
#include "granfd/formats/h5md_writer.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/units.hpp"
#include "granfd/formats/unwrap.hpp"
#include "granfd/formats/validate.hpp"
#include "synthetic.hpp"

namespace granfd {

TEST(H5md, RoundTripOfEveryField) {
  const test::Synthetic s;
  const auto path = test::temp_path("roundtrip.h5");
  s.write(path, 4);
  auto reader = open_trajectory(path);
  const auto& info = reader->info();
  EXPECT_EQ(info.format, "H5MD");
  EXPECT_EQ(info.format_version, "1.1");
  EXPECT_EQ(info.creator, "granfd");
  EXPECT_EQ(info.n_particles, s.n_particles);
  EXPECT_EQ(info.dimension, 2);
  EXPECT_EQ(info.n_frames, s.n_frames);
  EXPECT_EQ(info.fields, Field::position | Field::image | Field::velocity);
  EXPECT_EQ(info.positions, PositionConvention::wrapped);
  ASSERT_EQ(info.species_names, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(info.count(0), 4U);
  EXPECT_EQ(info.count(1), 3U);
  EXPECT_DOUBLE_EQ(info.species_mass(1), 3.0);
  EXPECT_DOUBLE_EQ(info.species_mass(0), 1.0);
  EXPECT_EQ(info.box.edges, (std::vector<double>{10.0, 10.0}));
  EXPECT_EQ(info.seed, 42U);
  EXPECT_EQ(info.method, "synthetic");
  EXPECT_EQ(info.scene_text, "# synthetic\n");
  EXPECT_TRUE(info.warnings.empty());
  for (std::size_t t = 0; t < s.n_frames; ++t) {
    EXPECT_EQ(info.step[t], static_cast<std::int64_t>(10 * t));
    EXPECT_DOUBLE_EQ(info.time[t], 0.5 * static_cast<double>(t));
  }
  // Blocks of any size, not aligned with the chunks, give the same frames.
  Unwrapper unwrapper(info, UnwrapMode::automatic);
  EXPECT_EQ(unwrapper.mode(), UnwrapMode::images);
  for (std::size_t first = 0; first < s.n_frames; first += 3) {
    const std::size_t count = std::min<std::size_t>(3, s.n_frames - first);
    const auto block = reader->read(first, count, Field::position | Field::image | Field::velocity);
    const auto u = unwrapper.unwrap(block);
    for (std::size_t t = 0; t < count; ++t)
      for (std::size_t i = 0; i < s.n_particles; ++i)
        for (int a = 0; a < 2; ++a) {
          const std::size_t k = t * s.n_particles * 2 + i * 2 + static_cast<std::size_t>(a);
          EXPECT_NEAR(u[k], s.unwrapped(first + t, i, a), 1e-12);
          EXPECT_GE(block.position[k], 0.0);
          EXPECT_LT(block.position[k], 10.0);
          EXPECT_DOUBLE_EQ(block.velocity[k], s.velocity(i, a));
        }
  }
  EXPECT_TRUE(validate_trajectory(path).empty());
}

TEST(H5md, ReadsOnlyTheFieldsAskedFor) {
  const test::Synthetic s;
  const auto path = test::temp_path("fields.h5");
  s.write(path);
  auto reader = open_trajectory(path);
  const auto block = reader->read(2, 5, Field::position);
  EXPECT_EQ(block.position.size(), 5 * s.n_particles * 2);
  EXPECT_TRUE(block.velocity.empty());
  EXPECT_TRUE(block.image.empty());
}

TEST(H5md, VelocityOnlyFileHasNoPositions) {
  test::Synthetic s;
  auto config = s.config();
  config.fields = Field::velocity;
  const auto path = test::temp_path("velocity_only.h5");
  {
    H5mdWriter writer(path, config);
    std::vector<double> v(s.n_particles * 2, 0.25);
    for (int t = 0; t < 9; ++t) writer.append_frame(t, 0.1 * t, {}, {}, v);
  }
  auto reader = open_trajectory(path);
  EXPECT_EQ(reader->info().fields, FieldSet(Field::velocity));
  EXPECT_EQ(reader->info().n_frames, 9U);
  EXPECT_THROW((void)reader->read(0, 1, Field::position), InputError);
  EXPECT_DOUBLE_EQ(reader->read(8, 1, Field::velocity).velocity.back(), 0.25);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_LE(H5Lexists(f, "/particles/all/position", H5P_DEFAULT), 0);
  H5Fclose(f);
}

TEST(H5md, PerturbationMarkersRoundTrip) {
  test::Synthetic s;
  auto config = s.config();
  config.drag = true;
  config.drag_tagged = {1, 2, 4, 5};
  config.drag_force = {0.01, 0.0};
  config.kicks = true;
  config.observables = {{"kinetic_energy", 2, units::energy}, {"collisions", 1, ""}};
  const auto path = test::temp_path("markers.h5");
  std::vector<Kick> kicks;
  {
    H5mdWriter writer(path, config);
    std::vector<double> x(s.n_particles * 2, 1.0);
    std::vector<std::int32_t> n(s.n_particles * 2, 0);
    const std::vector<std::int8_t> signs1{1, -1, 1, -1}, signs2{-1, -1, 1, 1};
    for (int t = 0; t < 10; ++t) {
      if (t == 2) writer.drag_on(t, 0.5 * t, signs1);
      if (t == 5) writer.drag_on(t, 0.5 * t, signs2);  // ends the first segment
      if (t == 3 || t == 7) {
        Kick k{t, 0.5 * t, 0.05, 4, {}};
        for (std::size_t i = 0; i < s.n_particles; ++i) k.sign.push_back(i % 2 ? 1 : -1);
        writer.append_kick(k);
        kicks.push_back(k);
      }
      writer.append_frame(t, 0.5 * t, x, n, x);
      const double e[2] = {1.0 * t, 2.0 * t};
      writer.append_observable(0, t, 0.5 * t, e);
      const double c = 3.0 * t;
      writer.append_observable(1, t, 0.5 * t, {&c, 1});
    }
  }
  auto reader = open_trajectory(path);
  const auto& m = reader->info().markers;
  ASSERT_TRUE(m.has_drag);
  EXPECT_EQ(m.drag.tagged, config.drag_tagged);
  EXPECT_EQ(m.drag.force, config.drag_force);
  ASSERT_EQ(m.drag.segments.size(), 2U);
  EXPECT_EQ(m.drag.segments[0].step_on, 2);
  EXPECT_EQ(m.drag.segments[0].step_off, 5);
  EXPECT_DOUBLE_EQ(m.drag.segments[0].time_off, 2.5);
  EXPECT_EQ(m.drag.segments[1].step_off, -1);
  EXPECT_EQ(m.drag.segments[1].sign, (std::vector<std::int8_t>{-1, -1, 1, 1}));
  ASSERT_TRUE(m.has_kicks);
  ASSERT_EQ(m.kick.kicks.size(), 2U);
  EXPECT_EQ(m.kick.kick_axis, 1);
  EXPECT_EQ(m.kick.wave_axis, 0);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(m.kick.kicks[k].step, kicks[k].step);
    EXPECT_DOUBLE_EQ(m.kick.kicks[k].amplitude, 0.05);
    EXPECT_EQ(m.kick.kicks[k].mode, 4);
    EXPECT_EQ(m.kick.kicks[k].sign, kicks[k].sign);
  }
  EXPECT_TRUE(validate_trajectory(path).empty());
  // The observables are plain H5MD time series.
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t ds = H5Dopen2(f, "/observables/kinetic_energy/value", H5P_DEFAULT);
  double e[20];
  ASSERT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, e), 0);
  EXPECT_DOUBLE_EQ(e[19], 18.0);
  H5Dclose(ds);
  EXPECT_GT(H5Lexists(f, "/h5md/modules/granfd_perturbation", H5P_DEFAULT), 0);
  H5Fclose(f);

  // Schema 1 (files that state no schema_version, before 2026-12-16) holds the markers under
  // /observables: still read, and named by validate as the older layout.
  reader.reset();
  f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(H5Lmove(f, "/parameters/granfd/perturbation", f, "/observables/perturbation", H5P_DEFAULT, H5P_DEFAULT),
            0);
  ASSERT_GE(H5Adelete_by_name(f, "/parameters/granfd", "schema_version", H5P_DEFAULT), 0);
  H5Fclose(f);
  const auto old = open_trajectory(path)->info().markers;
  EXPECT_EQ(old.location, "/observables/perturbation");
  EXPECT_EQ(old.drag.segments.size(), 2U);
  EXPECT_EQ(old.kick.kicks.size(), 2U);
  const auto problems = validate_trajectory(path);
  ASSERT_EQ(problems.size(), 1U);
  EXPECT_NE(problems[0].find("an older layout"), std::string::npos) << problems[0];
}

TEST(H5md, TheBoxIsATimeDependentDiagonalMatrixAndUnitsAreReduced) {
  // The layout MDAnalysis reads (tests/python/open_with_mdanalysis.py runs MDAnalysis itself).
  test::Synthetic s;
  const auto path = test::temp_path("box_units.h5");
  s.write(path);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t ds = H5Dopen2(f, "/particles/all/box/edges/value", H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  hid_t space = H5Dget_space(ds);
  hsize_t dims[3] = {};
  ASSERT_EQ(H5Sget_simple_extent_ndims(space), 3);
  H5Sget_simple_extent_dims(space, dims, nullptr);
  EXPECT_EQ(dims[0], s.n_frames);
  EXPECT_EQ(dims[1], 2U);
  EXPECT_EQ(dims[2], 2U);
  std::vector<double> edges(dims[0] * 4);
  ASSERT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, edges.data()), 0);
  EXPECT_DOUBLE_EQ(edges.back(), s.box);
  EXPECT_DOUBLE_EQ(edges[edges.size() - 2], 0.0);
  H5Sclose(space);
  H5Dclose(ds);
  EXPECT_GT(H5Aexists_by_name(f, "/particles/all/mass", "unit", H5P_DEFAULT), 0);
  // No unit where MDAnalysis looks: it refuses a unit it does not know.
  EXPECT_EQ(H5Aexists_by_name(f, "/particles/all/position/value", "unit", H5P_DEFAULT), 0);
  EXPECT_EQ(H5Aexists_by_name(f, "/particles/all/position/time", "unit", H5P_DEFAULT), 0);
  H5Fclose(f);
  EXPECT_EQ(open_trajectory(path)->info().box.edges, std::vector<double>(2, s.box));
}

TEST(H5md, WriterRefusesPositionsOutsideTheBox) {
  const test::Synthetic s;
  H5mdWriter writer(test::temp_path("outside.h5"), s.config());
  std::vector<double> x(s.n_particles * 2, 1.0), v(s.n_particles * 2, 0.0);
  std::vector<std::int32_t> n(s.n_particles * 2, 0);
  x[5] = 10.0;  // = L: outside [0, L)
  EXPECT_THROW(writer.append_frame(0, 0.0, x, n, v), StateError);
}

TEST(H5md, AlreadyUnwrappedPositionsWithImagesAreNotUnwrappedTwice) {
  // What LAMMPS writes with `dump_modify unwrap yes`: unwrapped positions and the true images.
  // Made from a granfd file by rewriting its positions and creator with the bare C API.
  const test::Synthetic s;
  const auto path = test::temp_path("unwrap_yes.h5");
  s.write(path);
  std::vector<double> u(s.n_frames * s.n_particles * 2);
  for (std::size_t t = 0; t < s.n_frames; ++t)
    for (std::size_t i = 0; i < s.n_particles; ++i)
      for (int a = 0; a < 2; ++a) u[(t * s.n_particles + i) * 2 + a] = s.unwrapped(t, i, a);
  {
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    hid_t ds = H5Dopen2(f, "/particles/all/position/value", H5P_DEFAULT);
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, u.data()), 0);
    H5Dclose(ds);
    hid_t creator = H5Gopen2(f, "/h5md/creator", H5P_DEFAULT);
    H5Adelete(creator, "name");
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 6);
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t attr = H5Acreate2(creator, "name", type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attr, type, "lammps");
    H5Aclose(attr), H5Sclose(space), H5Tclose(type), H5Gclose(creator), H5Fclose(f);
  }
  auto reader = open_trajectory(path);
  EXPECT_EQ(reader->info().creator, "lammps");
  EXPECT_EQ(reader->info().positions, PositionConvention::unwrapped);
  ASSERT_EQ(reader->info().warnings.size(), 1U);
  EXPECT_NE(reader->info().warnings[0].find("already unwrapped"), std::string::npos);
  Unwrapper unwrapper(reader->info(), UnwrapMode::automatic);
  EXPECT_EQ(unwrapper.mode(), UnwrapMode::none);
  const auto block = reader->read(0, s.n_frames, unwrapper.required_fields());
  const auto x = unwrapper.unwrap(block);
  EXPECT_DOUBLE_EQ(x.back(), s.unwrapped(s.n_frames - 1, s.n_particles - 1, 1));
  // The same file, wrapped again, is detected as wrapped.
  auto wrapped_path = test::temp_path("wrapped.h5");
  s.write(wrapped_path);
  EXPECT_EQ(open_trajectory(wrapped_path)->info().positions, PositionConvention::wrapped);
}

}  // namespace granfd
