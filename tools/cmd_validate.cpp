// granfd validate FILE: exit 0 when a granfd file meets the granfd file contract, or a foreign
// file reads whole (its differences from the contract listed); else one line per problem, exit 3.
#include <iostream>

#include "commands.hpp"
#include "granfd/core/error.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/validate.hpp"

namespace granfd::cli {

void add_validate_command(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("validate", "Check a file against the granfd file contract (docs/file-format.md)");
  cmd->add_option("file", *file, "H5MD file")->required();
  cmd->callback([file] {
    const Validation v = validate_file(*file);
    if (v.foreign && v.problems.empty()) {
      // A file of another program is read, not judged by granfd's own contract.
      std::cout << *file << ": readable: every frame reads with finite values";
      if (v.differences.empty()) {
        std::cout << ", and it meets the granfd file contract\n";
        return;
      }
      std::cout << "; " << v.differences.size() << " difference" << (v.differences.size() == 1 ? "" : "s")
                << " from the granfd file contract, none a problem for the analysis (granfd import writes a "
                   "file that meets it):\n";
      for (const auto& d : v.differences) std::cout << "  " << d << '\n';
      return;
    }
    std::vector<std::string> problems = v.problems;
    if (!v.foreign) problems.insert(problems.end(), v.differences.begin(), v.differences.end());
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
