#pragma once
// Realizations of one scene side by side, each in its own process (Debian's HDF5 is not built
// thread-safe), each with its own file and its own random streams, so that every file is the one
// a serial run writes, byte for byte. `simulate --jobs` and `measure` run through here.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "granfd/simulate/run.hpp"
#include "granfd/simulate/scene.hpp"

namespace granfd::cli {

struct RealizationRun {
  std::size_t realization = 0;
  std::filesystem::path output;
};

struct FinishedRun {
  std::size_t realization = 0;
  std::filesystem::path output;
  std::string summary;       ///< what `describe` made of the run's summary
  double cpu_seconds = 0.0;  ///< user + system time of the run
};

/// The number of cores this process may use (sched_getaffinity), at least 1.
[[nodiscard]] std::size_t available_cores();

/// Runs `runs`, at most `jobs` at a time. `describe` turns a RunSummary into text (in the process
/// that ran it); `finished` is called in this process as each run ends, in the order they end.
/// jobs = 1 runs them here, one after the other, with `progress` (else no progress). The first
/// failure stops the others (SIGTERM: their files stay readable, marked incomplete) and is
/// rethrown with its kind (InputError, FormatError, StateError) and message.
void run_realizations(const Scene& scene, const std::vector<RealizationRun>& runs, std::size_t jobs,
                      const std::function<std::string(const RunSummary&)>& describe,
                      const std::function<void(const FinishedRun&)>& finished,
                      const std::function<Progress(std::size_t realization)>& progress = {});

}  // namespace granfd::cli
