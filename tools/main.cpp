// granfd: simulate, import and analyse driven granular mixtures. Each subcommand lives in its own
// cmd_<name>.cpp and run_command() runs them; this file only prints the error and exits with its
// code.
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cluster.hpp"
#include "granfd/core/error.hpp"
#include "run_command.hpp"

int main(int argc, char** argv) {
  granfd::option_spelling() = granfd::OptionSpelling::command_line;  // messages say "--dt", not "option dt"
  std::optional<granfd::cli::Cluster> cluster;  // the MPI job's ranks, or one (cluster.hpp)
  // One line on stderr; under MPI it names the rank, and ends every rank of the job.
  auto fail = [&](const std::string& message, int code) {
    const bool ranks = cluster && cluster->distributed();
    std::cerr << "granfd"
              << (ranks ? " (rank " + std::to_string(cluster->rank()) + " of " + std::to_string(cluster->size()) + ")"
                        : std::string())
              << ": " << granfd::one_line(message) << '\n';
    if (ranks) cluster->abort(code);
    return code;
  };
  try {
    cluster.emplace(argc, argv);
  } catch (const granfd::Error& e) {
    return fail(e.what(), static_cast<int>(e.exit_code()));
  }
  const auto result = granfd::cli::run_command(std::vector<std::string>(argv, argv + argc));
  if (result.exit_code != 0 && !result.message.empty()) return fail(result.message, result.exit_code);
  return result.exit_code;
}
