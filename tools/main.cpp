// granfd: simulate, import and analyse driven granular mixtures. Each subcommand lives in its own
// cmd_<name>.cpp; this file only maps errors to exit codes.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "suggestions.hpp"
#include "granfd/formats/error.hpp"
#include "granfd/version.hpp"

int main(int argc, char** argv) {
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "granfd: " << e.what() << granfd::cli::suggestion(app, argc, argv) << '\n';  // one line
    return static_cast<int>(granfd::ExitCode::bad_usage);
  } catch (const granfd::Error& e) {
    std::cerr << "granfd: " << e.what() << '\n';
    return static_cast<int>(e.exit_code());
  } catch (const std::bad_alloc&) {
    std::cerr << "granfd: out of memory\n";
    return static_cast<int>(granfd::ExitCode::failed_run);
  } catch (const std::exception& e) {
    std::cerr << "granfd: " << e.what() << '\n';
    return static_cast<int>(granfd::ExitCode::failed_run);
  }
  return 0;
}
