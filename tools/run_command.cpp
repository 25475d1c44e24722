#include "run_command.hpp"

#include <CLI/CLI.hpp>
#include <new>

#include "commands.hpp"
#include "granfd/core/memory_budget.hpp"
#include "granfd/version.hpp"
#include "suggestions.hpp"

namespace granfd::cli {

bool& progress_without_a_terminal() {
  static bool draw = false;
  return draw;
}

CommandResult run_command(const std::vector<std::string>& args) {
  CLI::App app{"granfd: driven granular mixtures, their trajectories and their temperatures"};
  app.set_version_flag("--version", std::string("granfd ") + code_version);
  app.require_subcommand(1);
  std::string max_memory;
  app.add_option("--max-memory", max_memory,
                 "the memory a file's or a scene's claims may take (4G, 512M; default half the physical memory)")
      ->each([](const std::string& text) { set_memory_budget(text, "--max-memory"); });
  add_info_command(app);
  add_validate_command(app);
  add_import_command(app);
  add_export_command(app);
  add_simulate_command(app);
  add_analyze_commands(app);
  add_measure_command(app);
  add_merge_command(app);
  std::vector<char*> argv;
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  const int argc = static_cast<int>(argv.size());
  try {
    app.parse(argc, argv.data());
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return {app.exit(e), ""};  // --help, --version
    return {static_cast<int>(ExitCode::bad_usage), e.what() + suggestion(app, argc, argv.data())};
  } catch (const Error& e) {
    return {static_cast<int>(e.exit_code()), e.what()};
  } catch (const std::bad_alloc&) {
    return {static_cast<int>(ExitCode::failed_run), "out of memory"};
  } catch (const std::exception& e) {
    return {static_cast<int>(ExitCode::failed_run), e.what()};
  }
  return {0, ""};
}

}  // namespace granfd::cli
