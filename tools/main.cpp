// granfd: simulate, import and analyse driven granular mixtures. Each subcommand lives in its own
// cmd_<name>.cpp; this file only maps errors to exit codes.
#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <string>

#include "cluster.hpp"
#include "commands.hpp"
#include "suggestions.hpp"
#include "granfd/core/error.hpp"
#include "granfd/version.hpp"

int main(int argc, char** argv) {
  granfd::option_spelling() = granfd::OptionSpelling::command_line;  // messages say "--dt", not "option dt"
  std::optional<granfd::cli::Cluster> cluster;  // the MPI job's ranks, or one (cluster.hpp)
  // One line on stderr; under MPI it names the rank, and ends every rank of the job.
  auto fail = [&](const std::string& message, granfd::ExitCode code) {
    const bool ranks = cluster && cluster->distributed();
    std::cerr << "granfd"
              << (ranks ? " (rank " + std::to_string(cluster->rank()) + " of " + std::to_string(cluster->size()) + ")"
                        : std::string())
              << ": " << granfd::one_line(message) << '\n';
    if (ranks) cluster->abort(static_cast<int>(code));
    return static_cast<int>(code);
  };
  CLI::App app{"granfd: driven granular mixtures, their trajectories and their temperatures"};
  app.set_version_flag("--version", std::string("granfd ") + granfd::code_version);
  app.require_subcommand(1);
  granfd::cli::add_info_command(app);
  granfd::cli::add_validate_command(app);
  granfd::cli::add_import_command(app);
  granfd::cli::add_export_command(app);
  granfd::cli::add_simulate_command(app);
  granfd::cli::add_analyze_commands(app);
  granfd::cli::add_measure_command(app);
  granfd::cli::add_merge_command(app);
  try {
    cluster.emplace(argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    return fail(e.what() + granfd::cli::suggestion(app, argc, argv), granfd::ExitCode::bad_usage);
  } catch (const granfd::Error& e) {
    return fail(e.what(), e.exit_code());
  } catch (const std::bad_alloc&) {
    return fail("out of memory", granfd::ExitCode::failed_run);
  } catch (const std::exception& e) {
    return fail(e.what(), granfd::ExitCode::failed_run);
  }
  return 0;
}
