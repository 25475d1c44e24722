// A deterministic mutation run over the test corpus (tests/corpus/<format>/): from each seed file a
// fixed-seed generator makes mutants (bytes flipped, runs of bytes overwritten, truncations,
// duplicated slices, numbers replaced by extreme ones), and every mutant goes through the command
// line with a time limit. A mutant may be refused (exit 2 or 3) or read (0); a signal, a sanitizer
// report, a hang or a failed-run exit (4) is a bug: the mutant is kept under the test's temporary
// folder and named, to be added to tests/corpus/findings/ once fixed (those are run one by one
// below, not mutated: a mutant of a hang is mostly a hang). The same run is part of
// `scripts/test --sanitize`. The coverage-guided fuzzers (scripts/fuzz) go further.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <random>
#include <sstream>

#include "../formats/synthetic.hpp"
#include "run.hpp"

namespace granfd {

namespace {

const std::filesystem::path corpus = std::filesystem::path(GRANFD_SOURCE_DIR) / "tests" / "corpus";

std::string mutate(const std::string& seed, bool text, std::mt19937_64& rng) {
  std::string m = seed;
  auto below = [&](std::size_t n) { return static_cast<std::size_t>(rng() % std::max<std::size_t>(n, 1)); };
  // Binary files: half the positions in the first or last 4 KiB, where HDF5 keeps most metadata.
  auto position = [&]() {
    if (text || m.size() < 8192 || rng() % 2 == 0) return below(m.size());
    return rng() % 2 == 0 ? below(4096) : m.size() - 1 - below(4096);
  };
  switch (rng() % (text ? 5 : 4)) {
    case 0:
      for (std::size_t k = 0, n = 1 + below(8); k < n && !m.empty(); ++k)
        m[position()] ^= static_cast<char>(1 + below(255));
      break;
    case 1: {
      const std::size_t at = position(), n = 1 + below(16);
      const char fill = text ? "9-.e\n :"[below(7)] : (rng() % 2 == 0 ? '\xff' : '\0');
      for (std::size_t k = at; k < at + n && k < m.size(); ++k) m[k] = fill;
      break;
    }
    case 2:
      m.resize(position());
      break;
    case 3: {
      const std::size_t at = position(), n = 1 + below(text ? 200 : 4096);
      m.insert(position(), m.substr(at, n));
      break;
    }
    default: {  // a number replaced by an extreme one
      static const char* extremes[] = {
          "-1",     "0",         "1e308", "-1e308", "nan", "inf", "99999999999999999999", "-9223372036854775808",
          "1e-300", "4294967296"};
      std::size_t at = position();
      while (at < m.size() && !std::isdigit(static_cast<unsigned char>(m[at]))) ++at;
      std::size_t end = at;
      while (end < m.size() && (std::isdigit(static_cast<unsigned char>(m[end])) || m[end] == '.')) ++end;
      if (at < m.size()) m.replace(at, end - at, extremes[below(std::size(extremes))]);
    }
  }
  return m;
}

struct Outcome {
  int exit_code;
  std::string err;
};

// `granfd ARGS` with a time limit; 124 when it ran out.
Outcome run(const std::string& args, int seconds) {
  const auto err = test::temp_path("stderr.txt");
  const std::string command = "timeout -k 2 " + std::to_string(seconds) + " " + std::string(GRANFD_BINARY) + " " +
                              args + " >/dev/null 2>" + err.string();
  const int status = std::system(command.c_str());
  Outcome o{WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), test::slurp(err)};
  return o;
}

// Every mutant of every seed in corpus/<format>, through each of `commands` in turn (FILE stands
// for the mutant).
void mutation_run(const std::string& format, const std::string& extension, bool text, std::size_t mutants_per_seed,
                  const std::vector<std::string>& commands) {
  std::mt19937_64 rng(20261216);
  std::size_t runs = 0, refused = 0;
  std::vector<std::filesystem::path> seeds;
  for (const auto& entry : std::filesystem::directory_iterator(corpus / format)) seeds.push_back(entry.path());
  std::sort(seeds.begin(), seeds.end());
  ASSERT_FALSE(seeds.empty()) << (corpus / format);
  for (const auto& seed_path : seeds) {
    const std::string seed = test::slurp(seed_path);
    std::string first = commands.front();
    first.replace(first.find("FILE"), 4, seed_path.string());
    const Outcome unmutated = run(first, 30);
    EXPECT_EQ(unmutated.exit_code, 0) << "the seed itself: granfd " << first << ": " << unmutated.err;
    for (std::size_t k = 0; k < mutants_per_seed; ++k) {
      const std::string mutant = mutate(seed, text, rng);
      const auto path = test::temp_path(seed_path.stem().string() + "." + std::to_string(k) + extension);
      std::ofstream(path, std::ios::binary) << mutant;
      std::string args = commands[k % commands.size()];
      for (std::size_t at; (at = args.find("FILE")) != std::string::npos;) args.replace(at, 4, path.string());
      const Outcome o = run(args, 30);
      ++runs;
      refused += o.exit_code != 0 ? 1 : 0;
      const bool fine = o.exit_code == 0 || o.exit_code == 2 || o.exit_code == 3;
      EXPECT_TRUE(fine) << "granfd " << args << " exited " << o.exit_code << (o.exit_code == 124 ? " (timed out)" : "")
                        << ": " << o.err.substr(0, 2000);
      if (fine) std::filesystem::remove(path);
    }
  }
  std::cout << format << ": " << runs << " mutants run, " << refused << " refused, " << runs - refused << " read\n";
}

}  // namespace

TEST(Mutations, H5mdFilesNeverCrashHangOrFail) {
  mutation_run("h5md", ".h5", false, 60,
               {"info FILE", "validate FILE", "analyze FILE --overwrite --json " + test::temp_path("m.json").string(),
                "info --json FILE", "import FILE -o " + test::temp_path("m.h5").string() + " --overwrite"});
}

TEST(Mutations, LammpsDumpsNeverCrashHangOrFail) {
  mutation_run("lammps", ".lammpstrj", true, 120,
               {"info FILE", "validate FILE", "analyze FILE --dt 0.001",
                "import FILE --dt 0.001 -o " + test::temp_path("m.h5").string() + " --overwrite"});
}

TEST(Mutations, ExtxyzFilesNeverCrashHangOrFail) {
  mutation_run("extxyz", ".extxyz", true, 120,
               {"info FILE", "analyze FILE --dt 1",
                "import FILE --dt 1 --mass H=1 --mass He=4 -o " + test::temp_path("m.h5").string() + " --overwrite"});
}

TEST(Mutations, EveryFindingIsRefusedInTime) {
  std::size_t findings = 0;
  for (const auto& entry : std::filesystem::directory_iterator(corpus / "findings")) {
    const bool scene = entry.path().extension() == ".toml";
    for (const std::string& command :
         scene ? std::vector<std::string>{"simulate --check"} : std::vector<std::string>{"info", "analyze"}) {
      const auto start = std::chrono::steady_clock::now();
      const Outcome o = run(command + " " + entry.path().string(), 60);
      const auto seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      EXPECT_TRUE(o.exit_code == 0 || o.exit_code == 2 || o.exit_code == 3)
          << "granfd " << command << " " << entry.path() << " exited " << o.exit_code << ": " << o.err;
      EXPECT_LT(seconds, 30.0) << entry.path();
    }
    ++findings;
  }
  EXPECT_GE(findings, 4U);
}

TEST(Mutations, ScenesNeverCrashHangOrFail) { mutation_run("scene", ".toml", true, 75, {"simulate --check FILE"}); }

}  // namespace granfd

namespace granfd {

namespace {

// Every dataset of an HDF5 file, by path.
std::vector<std::string> datasets_of(hid_t file) {
  std::vector<std::string> out;
  H5Ovisit(
      file, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &out);
  return out;
}

// Replaces dataset `path` of `file` by one of the structures that point elsewhere or lie about
// their size: 0 an external link to a FIFO, 1 a dangling soft link, 2 a virtual dataset whose
// source is missing, 3 external raw storage in a neighbouring file, 4 a deflated extent of 10¹²
// along the first axis with one chunk written.
void replace_dataset(hid_t file, const std::string& path, int kind, const std::filesystem::path& dir) {
  const hid_t old = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(old);
  const hid_t type = H5Dget_type(old);
  const int rank = std::max(1, H5Sget_simple_extent_ndims(space));
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank), 1);
  if (H5Sget_simple_extent_ndims(space) > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Dclose(old);
  H5Ldelete(file, path.c_str(), H5P_DEFAULT);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  const hid_t native = H5Tget_native_type(type, H5T_DIR_DEFAULT);
  if (kind == 0) {
    H5Lcreate_external((dir / "fifo.h5").c_str(), "/data", file, path.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  } else if (kind == 1) {
    H5Lcreate_soft("/nowhere/at/all", file, path.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  } else if (kind == 2 || kind == 3) {
    const hid_t vspace = H5Screate_simple(rank, dims.data(), nullptr);
    if (kind == 2) {
      H5Pset_virtual(dcpl, vspace, (dir / "missing.h5").c_str(), "/data", vspace);
    } else {
      hsize_t bytes = H5Tget_size(native);
      for (auto d : dims) bytes *= d;
      H5Pset_external(dcpl, (dir / "neighbour.bin").c_str(), 0, bytes);
    }
    const hid_t d = H5Dcreate2(file, path.c_str(), native, vspace, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    H5Dclose(d), H5Sclose(vspace);
  } else {
    std::vector<hsize_t> huge = dims, chunk = dims;
    huge[0] = hsize_t{1000000000000};
    chunk[0] = 64;
    const hid_t hspace = H5Screate_simple(rank, huge.data(), nullptr);
    H5Pset_chunk(dcpl, rank, chunk.data());
    H5Pset_deflate(dcpl, 1);
    const hid_t d = H5Dcreate2(file, path.c_str(), native, hspace, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    std::vector<hsize_t> start(static_cast<std::size_t>(rank), 0);
    hsize_t n = 1;
    for (auto c : chunk) n *= c;
    std::vector<unsigned char> zeros(n * H5Tget_size(native), 0);
    const hid_t mem = H5Screate_simple(rank, chunk.data(), nullptr);
    H5Sselect_hyperslab(hspace, H5S_SELECT_SET, start.data(), nullptr, chunk.data(), nullptr);
    H5Dwrite(d, native, mem, hspace, H5P_DEFAULT, zeros.data());
    H5Sclose(mem), H5Dclose(d), H5Sclose(hspace);
  }
  H5Tclose(native), H5Tclose(type), H5Pclose(dcpl), H5Sclose(space);
}

}  // namespace

// The structural mutants of round two: every dataset of every H5MD seed replaced, in turn, by an
// external link (to a FIFO: following it blocks), a dangling soft link, a virtual dataset whose
// source is missing, external raw storage and a deflated extent of 10¹²; each through info and
// analyze with a time limit. Refused (2, 3) or read (0); a hang, a signal or exit 4 fails.
TEST(Mutations, H5mdStructuresThatPointElsewhereOrLieNeverHangOrFail) {
  const auto dir = test::temp_path("structures");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ASSERT_EQ(::mkfifo((dir / "fifo.h5").c_str(), 0644), 0);
  std::ofstream(dir / "neighbour.bin", std::ios::binary) << std::string(1 << 20, '\x7f');
  std::size_t runs = 0, refused = 0;
  for (const auto& entry : std::filesystem::directory_iterator(corpus / "h5md")) {
    const hid_t seed = H5Fopen(entry.path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(seed, 0) << entry.path();
    const auto paths = datasets_of(seed);
    H5Fclose(seed);
    for (std::size_t p = 0; p < paths.size(); ++p)
      for (int kind = 0; kind < 5; ++kind) {
        const auto mutant = dir / (entry.path().stem().string() + "." + std::to_string(p) + "." + std::to_string(kind) + ".h5");
        std::filesystem::copy_file(entry.path(), mutant, std::filesystem::copy_options::overwrite_existing);
        const hid_t f = H5Fopen(mutant.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        ASSERT_GE(f, 0);
        replace_dataset(f, paths[p], kind, dir);
        H5Fclose(f);
        for (const char* command : {"info", "analyze"}) {
          const Outcome o = run(std::string(command) + " " + mutant.string(), 20);
          ++runs;
          refused += o.exit_code != 0 ? 1 : 0;
          EXPECT_TRUE(o.exit_code == 0 || o.exit_code == 2 || o.exit_code == 3)
              << "granfd " << command << " " << mutant << " (" << paths[p] << ", kind " << kind << ") exited "
              << o.exit_code << (o.exit_code == 124 ? " (timed out)" : "") << ": " << o.err.substr(0, 500);
        }
      }
  }
  std::cout << "structures: " << runs << " runs, " << refused << " refused\n";
}

}  // namespace granfd
