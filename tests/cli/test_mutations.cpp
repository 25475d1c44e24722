// A deterministic mutation run over the test corpus (tests/corpus/<format>/): from each seed file a
// fixed-seed generator makes mutants (bytes flipped, runs of bytes overwritten, truncations,
// duplicated slices, numbers replaced by extreme ones), and every mutant goes through the command
// line with a time limit. A mutant may be refused (exit 2 or 3) or read (0); a signal, a sanitizer
// report, a hang or a failed-run exit (4) is a bug: the mutant is kept under the test's temporary
// folder and named, to be added to tests/corpus/findings/ once fixed (those are run one by one
// below, not mutated: a mutant of a hang is mostly a hang). The same run is part of
// `scripts/test --sanitize`. The coverage-guided fuzzers (scripts/fuzz) go further.
#include <gtest/gtest.h>
#include <sys/wait.h>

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
