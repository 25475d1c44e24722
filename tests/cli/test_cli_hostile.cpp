// Hostile input and faults, from the command line: no crash, no hang, nothing lost, nothing
// overwritten. Every case here crashed, hung, lost data or accepted garbage before.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "../formats/synthetic.hpp"
#include "granfd/core/error.hpp"
#include "granfd/formats/h5md_writer.hpp"
#include "run.hpp"

namespace granfd {

namespace {

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

// A LAMMPS text dump of 2 atoms over 2 frames; `atoms` replaces the ATOMS rows of both frames.
std::string dump(const std::string& columns, const std::string& frame0, const std::string& frame1) {
  std::string s;
  for (int t = 0; t < 2; ++t)
    s += "ITEM: TIMESTEP\n" + std::to_string(t * 100) +
         "\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n-0.5 0.5\nITEM: ATOMS " + columns + "\n" +
         (t == 0 ? frame0 : frame1);
  return s;
}

std::filesystem::path file_with(const std::string& name, const std::string& text) {
  const auto p = test::temp_path(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

const std::string xyz_head = "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=";

const std::string scene = R"(method = "dsmc-homogeneous"
seed = 3
measurements = ["temperature", "msd"]
[box]
number_density = 0.1
[[species]]
name = "A"
count = 200
mass = 1.0
[restitution]
all = 0.9
[thermostat]
kind = "white-noise"
xi0_squared = 0.1
[time]
dt = 0.05
production = 50
[output]
interval = 0.1
)";

}  // namespace

TEST(CliHostile, ZeroFrameFileIsDescribedNotCrashedOn) {
  const auto path = test::temp_path("empty.h5");
  {
    test::Synthetic s;
    H5mdWriter w(path, s.config());  // destroyed without a frame: a run stopped before its first
  }
  const auto info = test::granfd("info " + path.string());
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("frames:      0"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("incomplete: 0"), std::string::npos) << info.out;
  EXPECT_EQ(test::granfd("info --json " + path.string()).exit_code, 0);
  const auto an = test::granfd("analyze " + path.string());
  EXPECT_EQ(an.exit_code, 3);
  EXPECT_NE(an.err.find("holds no frame"), std::string::npos) << an.err;
  const auto va = test::granfd("validate " + path.string());  // it used to say "has no time"
  EXPECT_EQ(va.exit_code, 3);
  EXPECT_NE(va.out.find("holds no frame"), std::string::npos) << va.out;
}

TEST(CliHostile, ExtxyzPropertiesAreCheckedBeforeUse) {
  const std::string atoms = "H 1 1 0\nH 2 2 0\n";
  struct Case {
    std::string properties, expect;
  };
  for (const Case& c : {Case{"species:S:1:pos:R:3:foo:R:-3", "foo has -3 columns"},
                        Case{"species:S:1:pos:R:99999999999", "pos has 99999999999 columns"},
                        Case{"species:S:1:pos:Q:3", "type 'Q'"}}) {
    const auto p = file_with("bad.extxyz", xyz_head + c.properties + "\n" + atoms);
    const auto r = test::granfd("info " + p.string());
    EXPECT_EQ(r.exit_code, 3) << c.properties << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err), 1U) << r.err;
  }
  const auto lattice =
      file_with("lattice.extxyz", "2\nLattice=\"-10 0 0 0 10 0 0 0 10\" Properties=species:S:1:pos:R:3\n" + atoms);
  const auto r = test::granfd("info " + lattice.string());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("Lattice edge 0 is -10"), std::string::npos) << r.err;
}

TEST(CliHostile, LammpsDumpsAtTheEdgesOfTheirFormat) {
  // Ids at both ends of int64, and a type label longer than any int64.
  const auto ids =
      file_with("ids.lammpstrj", dump("id type x y", "-9223372036854775808 1 1 1\n9223372036854775807 1 2 2\n",
                                      "-9223372036854775808 1 1 1\n9223372036854775807 1 2 2\n"));
  const auto a = test::granfd("info " + ids.string());
  EXPECT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.out.find("N = 2"), std::string::npos) << a.out;
  const auto big = file_with("type.lammpstrj", dump("id type x y", "1 99999999999999999999999 1 1\n2 2 2 2\n",
                                                    "1 99999999999999999999999 1 1\n2 2 2 2\n"));
  const auto b = test::granfd("info " + big.string());
  EXPECT_EQ(b.exit_code, 0) << b.err;
  // CRLF line ends and a UTF-8 byte-order mark are read like the plain file.
  std::string text = dump("id type x y", "1 1 1 1\n2 2 2 2\n", "1 1 1.5 1\n2 2 2.5 2\n"), crlf;
  for (char ch : text) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  for (const auto& variant : {crlf, "\xEF\xBB\xBF" + text}) {
    const auto p = file_with("variant.lammpstrj", variant);
    const auto r = test::granfd("info " + p.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("frames:      2"), std::string::npos) << r.out;
  }
  // A mass that changes between frames, and a column named twice, are refused.
  const auto mass =
      file_with("mass.lammpstrj", dump("id type mass x y", "1 1 1.0 1 1\n2 1 1.0 2 2\n", "1 1 2.0 1 1\n2 1 1.0 2 2\n"));
  const auto mass_out = test::temp_path("mass.h5");  // once: temp_path removes what it names
  const auto m2 = test::granfd("import " + mass.string() + " -o " + mass_out.string() + " --dt 1");
  EXPECT_EQ(m2.exit_code, 3) << m2.err;
  EXPECT_NE(m2.err.find("the mass of atom id 1 is 2 in frame 1"), std::string::npos) << m2.err;
  EXPECT_FALSE(std::filesystem::exists(mass_out));  // a failed import leaves nothing
  const auto twice = file_with("twice.lammpstrj", dump("id type x x", "1 1 1 1\n2 1 2 2\n", "1 1 1 1\n2 1 2 2\n"));
  const auto t = test::granfd("info " + twice.string());
  EXPECT_EQ(t.exit_code, 3);
  EXPECT_NE(t.err.find("column 'x' appears twice"), std::string::npos) << t.err;
}

TEST(CliHostile, WhatIsNotARegularFileIsRefusedByName) {
  const auto fifo = test::temp_path("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto f = test::granfd("info " + fifo.string());  // it used to block forever
  EXPECT_EQ(f.exit_code, 3);
  EXPECT_NE(f.err.find("is not a regular file (a FIFO)"), std::string::npos) << f.err;
  const auto z = test::granfd("analyze /dev/zero");
  EXPECT_EQ(z.exit_code, 3);
  EXPECT_NE(z.err.find("/dev/zero: is not a regular file (a device)"), std::string::npos) << z.err;
  const auto dir = test::temp_path("dir");
  std::filesystem::create_directories(dir);
  const auto s = test::granfd("simulate " + dir.string() + " -o x.h5");
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("is a directory"), std::string::npos) << s.err;
}

TEST(CliHostile, NumericOptionsAreParsedStrictlyAndRangeChecked) {
  const auto scene_path = file_with("scene.toml", scene);
  const auto run = test::temp_path("run.h5");
  ASSERT_EQ(test::granfd("simulate -q " + scene_path.string() + " -o " + run.string()).exit_code, 0);
  for (const std::string& args :
       {"analyze " + run.string() + " --threads 100000", "analyze " + run.string() + " --threads -1",
        "analyze " + run.string() + " --blocks 0", "analyze " + run.string() + " --max-lag -1",
        "analyze " + run.string() + " --dt 0", "info " + run.string() + " --dimension 0",
        "analyze " + run.string() + " --window 0:2x", "msd " + run.string() + " --fit 1:2x",
        "simulate " + scene_path.string() + " -o x.h5 --realizations -1",
        "simulate " + scene_path.string() + " -o x.h5 --realizations 0:-1",
        "simulate " + scene_path.string() + " -o x.h5 --realizations 0:2x",
        "simulate " + scene_path.string() + " -o x.h5 --realizations 0:5"}) {
    const auto r = test::granfd(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1U) << args << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists("x.h5"));
}

TEST(CliHostile, AnOutputIsNeverAnInputNorAnExistingTrajectory) {
  const auto scene_path = file_with("scene.toml", scene);
  const auto run = test::temp_path("run.h5");
  ASSERT_EQ(test::granfd("simulate -q " + scene_path.string() + " -o " + run.string()).exit_code, 0);
  const std::string before = test::slurp(run);
  const auto json = test::granfd("analyze " + run.string() + " --json " + run.string());
  EXPECT_EQ(json.exit_code, 2);
  EXPECT_NE(json.err.find("is one of the inputs"), std::string::npos) << json.err;
  EXPECT_EQ(test::slurp(run), before);
  const auto self = test::granfd("simulate " + scene_path.string() + " -o " + scene_path.string());
  EXPECT_EQ(self.exit_code, 2);
  EXPECT_EQ(test::slurp(scene_path), scene);
  const auto again = test::granfd("simulate -q " + scene_path.string() + " -o " + run.string());
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("exists; give --overwrite"), std::string::npos) << again.err;
  EXPECT_EQ(test::granfd("simulate -q --overwrite " + scene_path.string() + " -o " + run.string()).exit_code, 0);
  EXPECT_EQ(test::slurp(run), before);  // the same scene and seed: the same bytes
}

TEST(CliHostile, TheSameSceneAndSeedGiveTheSameBytesSecondsApart) {
  const auto scene_path = file_with("scene.toml", scene);
  const auto a = test::temp_path("a.h5"), b = test::temp_path("b.h5");
  ASSERT_EQ(test::granfd("simulate -q " + scene_path.string() + " -o " + a.string()).exit_code, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // HDF5 object times have 1 s resolution
  ASSERT_EQ(test::granfd("simulate -q " + scene_path.string() + " -o " + b.string()).exit_code, 0);
  EXPECT_TRUE(test::slurp(a) == test::slurp(b)) << "the two files differ";
}

TEST(CliHostile, AFullDiskKeepsEveryFlushedFrameAndSaysWhy) {
  // A file size limit (RLIMIT_FSIZE, deterministic; SIGXFSZ ignored so that write() fails with
  // EFBIG) stands for a full disk: the run fails at a block write, exit 4 with the reason.
  auto text = scene;
  text.replace(text.find("production = 50"), 15, "production = 2000");
  const auto scene_path = file_with("big.toml", text);
  const auto run = test::temp_path("full.h5");
  // 20 MB (ulimit counts KiB) of a 160 MB run: a few blocks of 4 MiB fit.
  const auto r =
      test::granfd("--version >/dev/null; (trap '' XFSZ; ulimit -f 20000; exec " + std::string(GRANFD_BINARY) +
                   " simulate -q " + scene_path.string() + " -o " + run.string() + ")");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  const auto info = test::granfd("info " + run.string());
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("status:      incomplete"), std::string::npos) << info.out;
  EXPECT_EQ(info.out.find("frames:      0"), std::string::npos) << info.out;  // frames were flushed and kept
  EXPECT_EQ(test::granfd("validate " + run.string()).exit_code, 0);
  // A result that does not fit is not left half-written under its name (4 KiB: room for the
  // error message, which goes to a file too, not for the MSD's series).
  const auto json = test::temp_path("out.json");
  const auto a =
      test::granfd("--version >/dev/null; (trap '' XFSZ; ulimit -f 4; exec " + std::string(GRANFD_BINARY) +
                   " analyze " + run.string() + " --observables msd --json " + json.string() + "2 >/dev/null)");
  EXPECT_EQ(a.exit_code, 4) << a.err;
  EXPECT_NE(a.err.find("File too large"), std::string::npos) << a.err;
  EXPECT_FALSE(std::filesystem::exists(json.string() + "2"));
}

TEST(CliHostile, AHeaderClaimingUnstoredDataIsRefusedAtOnce) {
  // 10⁸ particles claimed by a chunked dataset never written: a few KB on disk.
  const auto path = test::temp_path("claim.h5");
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t g = H5Gcreate2(f, "/h5md/creator", lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(g);
  hsize_t dims[3] = {2, 100000000, 2}, chunk[3] = {1, 1000000, 2}, maxdims[3] = {H5S_UNLIMITED, 100000000, 2};
  hid_t space = H5Screate_simple(3, dims, maxdims);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 3, chunk);
  hid_t d = H5Dcreate2(f, "/particles/all/position/value", H5T_IEEE_F64LE, space, lcpl, dcpl, H5P_DEFAULT);
  const std::int64_t steps[2] = {0, 1};
  hsize_t two = 2;
  hid_t s1 = H5Screate_simple(1, &two, nullptr);
  hid_t step = H5Dcreate2(f, "/particles/all/position/step", H5T_STD_I64LE, s1, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(step, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, steps);
  H5Dclose(step), H5Sclose(s1), H5Dclose(d), H5Pclose(dcpl), H5Sclose(space), H5Pclose(lcpl), H5Fclose(f);
  ASSERT_LT(std::filesystem::file_size(path), 100000U);
  const auto start = std::chrono::steady_clock::now();
  const auto r = test::granfd("info " + path.string());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("/particles/all/position/value"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not stored"), std::string::npos) << r.err;
}

}  // namespace granfd

namespace granfd {

TEST(CliHostile, MessagesNameTheValueLineAndImportRefusesAnOpenBox) {
  const auto bad = file_with("step.lammpstrj", "ITEM: TIMESTEP\nabc\n");
  const auto r = test::granfd("info " + bad.string());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("step.lammpstrj:2: 'abc' is not an integer"), std::string::npos) << r.err;
  // No Lattice: an open box, which validate would refuse, so import refuses it at once.
  const auto open =
      file_with("open.extxyz", "2\nProperties=species:S:1:pos:R:3\nH 1 1 0\nH 2 2 0\n2\n\nH 1 1 0\nH 2 2.5 0\n");
  const auto out = test::temp_path("open.h5");
  const auto i = test::granfd("import " + open.string() + " -o " + out.string() + " --dt 1 --mass H=1");
  EXPECT_EQ(i.exit_code, 3) << i.err;
  EXPECT_NE(i.err.find("the box is open"), std::string::npos) << i.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace granfd

namespace granfd {

namespace {

// The processes whose command line holds `text` (from /proc: no ps or pgrep needed).
std::size_t processes_with(const std::string& text) {
  std::size_t n = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    std::string cmdline = test::slurp(entry.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(text) != std::string::npos && cmdline.find("/bin/sh") == std::string::npos) ++n;
  }
  return n;
}

// 2000 disks of a dilute gas for `production` time units (seconds of CPU): runs to interrupt or
// to race.
std::string long_run_scene(int realizations, const std::string& measurements, double production, double interval) {
  return "method = \"dsmc-homogeneous\"\nseed = 3\nrealizations = " + std::to_string(realizations) +
         "\nmeasurements = [" + measurements +
         "]\n[box]\nnumber_density = 0.1\n[[species]]\nname = \"A\"\ncount = 2000\nmass = 1.0\n[restitution]\n"
         "all = 0.8\n[thermostat]\nkind = \"white-noise\"\nxi0_squared = 0.1\n[time]\ndt = 0.05\nequilibration = 1\n"
         "production = " + number_text(production) + "\n[output]\ninterval = " + number_text(interval) + "\n";
}

}  // namespace

TEST(CliHostile, RealizationsInChildrenStopWithTheParentAndItSaysWhatFinished) {
  // Two realizations at a time, each long; the parent signalled in the middle. SIGTERM: it stops
  // the children, names what finished and what was stopped, and dies of the signal (143); SIGKILL
  // leaves it no say, and the children end with it (their parent-death signal).
  const auto scene_path = file_with("long.toml", long_run_scene(4, "\"temperature\", \"msd\"", 20000, 50.0));
  for (const char* signal : {"TERM", "KILL"}) {
    const auto out = test::temp_path(std::string("children_") + signal + ".h5");
    // In a subshell, so that the harness's redirection takes the whole line's output.
    const auto r = test::granfd("--version >/dev/null; (" + std::string(GRANFD_BINARY) +
                                " simulate -q --overwrite --jobs 2 " + scene_path.string() + " -o " + out.string() +
                                " & p=$!; sleep 1.5; kill -" + signal + " $p; wait $p; echo \"exit $?\"; sleep 0.5)");
    const std::string stem = out.parent_path() / out.stem();
    EXPECT_EQ(processes_with(stem), 0U) << signal << ": realizations still run after their parent ended";
    if (std::string(signal) == "TERM") {
      EXPECT_NE(r.out.find("exit 143"), std::string::npos) << r.out;
      EXPECT_NE(r.err.find("interrupted by signal 15: realizations finished: none; stopped (their files kept, marked "
                           "incomplete): 0, 1; not started: 2"),
                std::string::npos)
          << r.err;
      const auto info = test::granfd("info " + stem + ".r0000.h5");
      EXPECT_NE(info.out.find("status:      incomplete"), std::string::npos) << info.out;
    } else {
      EXPECT_NE(r.out.find("exit 137"), std::string::npos) << r.out;
    }
  }
}

}  // namespace granfd

namespace granfd {

TEST(CliHostile, ANameWithANewlineCannotSplitAMessage) {
  // A file name (or a group or species name inside a file) with control characters: the message
  // stays one line, the characters escaped.
  const auto r = test::granfd("info \"$(printf 'bad\\nname.h5')\"");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("bad\\nname.h5"), std::string::npos) << r.err;
}

}  // namespace granfd

namespace granfd {

TEST(CliHostile, LammpsValuesOutOfTheirRangeAreRefusedNotReinterpreted) {
  // An image flag past 32 bits was read modulo 2^32 (2^32 + 1 as 1); a box of -inf … inf, of
  // ±1e308 (an infinite edge) or of 5e-324 was accepted.
  auto dump = [](const std::string& bounds, const std::string& image) {
    return "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n" + bounds +
           "0 10\n-0.5 0.5\nITEM: ATOMS id type x y z ix iy iz\n1 1 0.5 0.5 0 " + image + " 0 0\n";
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {dump("0 10\n", "4294967297"), "image flag 4294967297 is outside the 32-bit range"},
      {dump("-inf inf\n", "0"), "do not make a finite, positive edge"},
      {dump("-1e308 1e308\n", "0"), "do not make a finite, positive edge"},
      {dump("0 5e-324\n", "0"), "do not make a finite, positive edge"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto path = file_with("range" + std::to_string(k) + ".lammpstrj", cases[k].first);
    const auto r = test::granfd("import " + path.string() + " -o " + test::temp_path("range.h5").string() +
                                " --dt 0.1 --mass 1=1");
    EXPECT_EQ(r.exit_code, 3) << k << ": " << r.err;
    EXPECT_NE(r.err.find(cases[k].second), std::string::npos) << k << ": " << r.err;
  }
}

}  // namespace granfd

namespace granfd {

TEST(CliHostile, ASecondWriterOfTheSameOutputIsRefusedWithOrWithoutOverwrite) {
  // One simulate writes f.h5 for a few seconds; a second one aimed at the same path, with
  // --overwrite or without, is refused in one line naming the first's pid, and the first's file
  // is whole (validate passes). Before: both exited 0 and validate refused the file.
  const auto scene_path = file_with("writer.toml", long_run_scene(1, "\"temperature\"", 12000, 1.0));
  const auto out = test::temp_path("two_writers.h5");
  std::filesystem::remove(out);
  const auto r = test::granfd("--version >/dev/null; (" + std::string(GRANFD_BINARY) + " simulate -q " +
                              scene_path.string() + " -o " + out.string() + " > /dev/null & p=$!; sleep 0.7; " +
                              GRANFD_BINARY + " simulate -q --overwrite " + scene_path.string() + " -o " +
                              out.string() + "; echo \"second $?\"; " + GRANFD_BINARY + " simulate -q " +
                              scene_path.string() + " -o " + out.string() + "; echo \"third $?\"; wait $p; " +
                              "echo \"first $?\")");
  EXPECT_NE(r.out.find("second 2"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.out.find("third 2"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.out.find("first 0"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.err.find("another granfd process (pid "), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;  // one line per refusal
  EXPECT_EQ(test::granfd("validate " + out.string()).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(out.string() + ".lock"));  // removed by its holder
  // Once the first has finished, --overwrite replaces the file as before.
  EXPECT_EQ(test::granfd("simulate -q --overwrite " + scene_path.string() + " --set time.production=10 -o " +
                         out.string())
                .exit_code,
            0);
}

}  // namespace granfd
