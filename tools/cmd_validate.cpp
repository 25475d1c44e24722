// granfd validate FILE: exit 0 when the file meets the granfd file contract, else one line per problem.
#include <iostream>

#include "commands.hpp"
#include "granfd/formats/error.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/validate.hpp"

namespace granfd::cli {

void add_validate_command(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("validate", "Check a file against the granfd file contract (docs/file-format.md)");
  cmd->add_option("file", *file, "H5MD file")->required();
  cmd->callback([file] {
    const auto problems = validate_trajectory(*file);
    if (problems.empty()) {
      // An incomplete run still conforms for the frames it has (exit 0); the line says so.
      const auto why = incompleteness(open_trajectory(*file)->info());
      std::cout << *file << ": conforms to the granfd file contract" << (why.empty() ? "" : "; " + why) << '\n';
      return;
    }
    for (const auto& p : problems) std::cout << p << '\n';
    throw FormatError(*file + ": " + std::to_string(problems.size()) + " problem" + (problems.size() == 1 ? "" : "s"));
  });
}

}  // namespace granfd::cli
