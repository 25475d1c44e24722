#pragma once
// The options every subcommand that reads a trajectory shares: --format, --dt, --mass,
// --species-map, --group, --dimension.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "granfd/formats/trajectory.hpp"

namespace granfd::cli {

struct ReaderFlags {
  std::string format = "auto";
  std::optional<double> dt;
  std::vector<std::string> masses;
  std::string species_map;
  std::string group;
  std::optional<int> dimension;
  std::string protocol;
};

void add_reader_flags(CLI::App& command, ReaderFlags& flags);
/// Parses the flags into ReaderOptions; InputError naming the option on a bad value.
[[nodiscard]] ReaderOptions to_reader_options(const ReaderFlags& flags);

}  // namespace granfd::cli
