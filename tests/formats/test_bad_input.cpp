// The bad-input corpus: every malformed file gets one line naming the file and what is wrong
// (FormatError), never a crash or silent garbage. The files are made here, by code.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>

#include "granfd/core/error.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/validate.hpp"
#include "synthetic.hpp"

namespace granfd {

namespace {

// Knobs for a minimal H5MD file written with the bare C API (not by granfd's writer).
struct Minimal {
  std::string creator = "other";
  hsize_t frames = 5;
  hsize_t steps = 5;
  hsize_t N = 3;
  double bad_value = 0.0;  // written at frame 2, particle 1, x, when non-zero
  std::vector<double> mass{1.0, 1.0, 2.0};
  bool triclinic = false;
  bool lzf = false;
  bool h5md_group = true;
  bool position_value = true;
};

void attr_string(hid_t loc, const char* name, const char* value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, std::strlen(value) + 1);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value);
  H5Aclose(a), H5Sclose(space), H5Tclose(type);
}

void dataset(hid_t loc, const char* name, hid_t type, std::vector<hsize_t> dims, const void* data,
             hid_t dcpl = H5P_DEFAULT) {
  hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t d = H5Dcreate2(loc, name, type, space, lcpl, dcpl, H5P_DEFAULT);
  H5Dwrite(d, type == H5T_IEEE_F64LE ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(d), H5Pclose(lcpl), H5Sclose(space);
}

void write_minimal(const std::filesystem::path& path, const Minimal& m) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  if (m.h5md_group) {
    hid_t g = H5Gcreate2(f, "/h5md/creator", lcpl, H5P_DEFAULT, H5P_DEFAULT);
    attr_string(g, "name", m.creator.c_str());
    H5Gclose(g);
  }
  hid_t box = H5Gcreate2(f, "/particles/all/box", lcpl, H5P_DEFAULT, H5P_DEFAULT);
  {
    hsize_t two = 2;
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 9);
    hid_t space = H5Screate_simple(1, &two, nullptr);
    hid_t a = H5Acreate2(box, "boundary", type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, "periodic\0periodic");
    H5Aclose(a), H5Sclose(space), H5Tclose(type);
  }
  if (m.triclinic) {
    const double h[4] = {10.0, 0.5, 0.0, 10.0};
    dataset(box, "edges", H5T_IEEE_F64LE, {2, 2}, h);
  } else {
    const double e[2] = {10.0, 10.0};
    dataset(box, "edges", H5T_IEEE_F64LE, {2}, e);
  }
  H5Gclose(box);
  std::vector<double> x(m.frames * m.N * 2);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = 0.01 * static_cast<double>(k % 97);
  if (m.bad_value != 0.0) x[2 * m.N * 2 + 1 * 2 + 0] = m.bad_value;
  std::vector<std::int64_t> step(m.steps);
  std::vector<double> time(m.steps);
  for (std::size_t t = 0; t < m.steps; ++t)
    step[t] = static_cast<std::int64_t>(t), time[t] = 0.1 * static_cast<double>(t);
  hid_t dcpl = H5P_DEFAULT;
  if (m.lzf) {
    dcpl = H5Pcreate(H5P_DATASET_CREATE);
    hsize_t chunk[3] = {1, m.N, 2};
    H5Pset_chunk(dcpl, 3, chunk);
    H5Pset_filter(dcpl, 32000, H5Z_FLAG_OPTIONAL, 0, nullptr);  // lzf, which libhdf5 lacks
  }
  if (m.position_value)
    dataset(f, "/particles/all/position/value", H5T_IEEE_F64LE, {m.frames, m.N, 2}, x.data(), dcpl);
  else
    H5Gclose(H5Gcreate2(f, "/particles/all/position", lcpl, H5P_DEFAULT, H5P_DEFAULT));
  if (dcpl != H5P_DEFAULT) H5Pclose(dcpl);
  dataset(f, "/particles/all/position/step", H5T_STD_I64LE, {m.steps}, step.data());
  dataset(f, "/particles/all/position/time", H5T_IEEE_F64LE, {m.steps}, time.data());
  dataset(f, "/particles/all/mass", H5T_IEEE_F64LE, {m.N}, m.mass.data());
  H5Pclose(lcpl);
  H5Fclose(f);
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Opens the file and reads every frame; returns the error message (empty if none).
std::string error_of(const std::filesystem::path& path) {
  try {
    auto reader = open_trajectory(path);
    const auto& info = reader->info();
    (void)reader->read(0, info.n_frames, info.fields);
  } catch (const FormatError& e) {
    return e.what();
  }
  return {};
}

void expect_one_line(const std::filesystem::path& path, const std::string& fragment) {
  const std::string message = error_of(path);
  ASSERT_FALSE(message.empty()) << path << " was accepted";
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find(fragment), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  // validate reports the same problem and never throws.
  const auto problems = validate_trajectory(path);
  ASSERT_FALSE(problems.empty());
}

}  // namespace

TEST(BadInput, EmptyFile) {
  const auto p = test::temp_path("empty.h5");
  write_text(p, "");
  expect_one_line(p, "is empty");
}

TEST(BadInput, TextFileNamedH5) {
  const auto p = test::temp_path("text.h5");
  write_text(p, "this is not a trajectory\njust text\n");
  expect_one_line(p, "not a recognised trajectory");
}

TEST(BadInput, TruncatedHdf5) {
  const auto full = test::temp_path("full.h5");
  test::Synthetic s;
  s.n_particles = 200;
  s.n_frames = 200;
  s.write(full, 16);
  const auto p = test::temp_path("truncated.h5");
  std::filesystem::copy_file(full, p, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(p, std::filesystem::file_size(full) / 2);
  expect_one_line(p, "truncated");
}

TEST(BadInput, NoH5mdGroup) {
  const auto p = test::temp_path("no_h5md.h5");
  Minimal m;
  m.h5md_group = false;
  write_minimal(p, m);
  expect_one_line(p, "not H5MD");
}

TEST(BadInput, MissingPositionValue) {
  const auto p = test::temp_path("no_value.h5");
  Minimal m;
  m.position_value = false;
  write_minimal(p, m);
  expect_one_line(p, "/particles/all/position/value is missing");
}

TEST(BadInput, ValueAndStepDiffer) {
  const auto p = test::temp_path("step_mismatch.h5");
  Minimal m;
  m.steps = 4;
  write_minimal(p, m);
  expect_one_line(p, "value has 5 frames but step has 4");
}

TEST(BadInput, NanAndInfPositions) {
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    const auto p = test::temp_path("nonfinite.h5");
    Minimal m;
    m.bad_value = bad;
    write_minimal(p, m);
    expect_one_line(p, "position of particle 1 at frame 2 is");
  }
}

TEST(BadInput, NonPositiveMasses) {
  for (double bad : {-1.0, 0.0}) {
    const auto p = test::temp_path("mass.h5");
    Minimal m;
    m.mass = {1.0, bad, 1.0};
    write_minimal(p, m);
    expect_one_line(p, "mass of particle 1 is");
  }
}

TEST(BadInput, TriclinicBox) {
  const auto p = test::temp_path("triclinic.h5");
  Minimal m;
  m.triclinic = true;
  write_minimal(p, m);
  expect_one_line(p, "triclinic");
}

TEST(BadInput, UnsupportedFilter) {
  const auto p = test::temp_path("lzf.h5");
  Minimal m;
  m.lzf = true;
  write_minimal(p, m);
  expect_one_line(p, "filter 32000 (lzf)");
}

TEST(BadInput, LammpsDumpCutMidFrame) {
  std::ifstream in(std::filesystem::path(GRANFD_SAMPLES) / "lammps/dump.wrapped.lammpstrj");
  std::string text, line;
  for (int k = 0; k < 409 + 9 + 100 && std::getline(in, line); ++k) text += line + "\n";
  const auto p = test::temp_path("cut.lammpstrj");
  write_text(p, text);
  expect_one_line(p, "is cut after 100 of 400 atoms");
}

TEST(BadInput, ExtxyzWrongAtomCount) {
  std::ifstream in(std::filesystem::path(GRANFD_SAMPLES) / "ase/lammps2d.extxyz");
  std::string text, line;
  std::getline(in, line);
  text = "401\n";  // one more than the frame holds
  while (std::getline(in, line)) text += line + "\n";
  const auto p = test::temp_path("count.extxyz");
  write_text(p, text);
  expect_one_line(p, "wrong atom count 401");
}

}  // namespace granfd
