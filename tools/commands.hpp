#pragma once
// One function per subcommand: each adds its options to the app and a callback that maps them to
// one library call (tools/cmd_<name>.cpp).
#include <CLI/CLI.hpp>

namespace granfd::cli {

void add_info_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_import_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_analyze_commands(CLI::App& app);
void add_measure_command(CLI::App& app);
void add_merge_command(CLI::App& app);

}  // namespace granfd::cli
