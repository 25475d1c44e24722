#pragma once
// The whole command line as one call: the subcommands (one add_<name>_command each) on a CLI11
// app, parsed from `args` and run, every error caught and mapped to its exit code. The executable's
// main prints the message and exits with the code; the Python module raises the exception of that
// kind (python/granfd). Output goes where the command sends it (std::cout, std::cerr).
#include <string>
#include <vector>

#include "granfd/core/error.hpp"

namespace granfd::cli {

struct CommandResult {
  int exit_code = 0;    ///< ExitCode: 0, 2 bad usage, 3 bad file, 4 failed run
  std::string message;  ///< the one-line error (empty on success); --help and --version print instead
};

/// Runs `granfd args…` (args[0] is the program name). The cluster (cluster.hpp) must be set up.
[[nodiscard]] CommandResult run_command(const std::vector<std::string>& args);

/// Whether `simulate` draws its progress bar when stderr is not a terminal: the Python module
/// sets it while std::cerr goes to sys.stderr, so that a notebook shows the bar. Off by default.
[[nodiscard]] bool& progress_without_a_terminal();

}  // namespace granfd::cli
