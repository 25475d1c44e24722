#pragma once
// "did you mean …?" for a mistyped subcommand or option: the nearest known name by edit distance.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace granfd::cli {

/// The candidate nearest to `word` (optimal string alignment distance: insertions, deletions,
/// substitutions and swaps of neighbours), when it is at most 2 edits and at most a third of the
/// word away; empty otherwise.
[[nodiscard]] std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

/// What to add to a parse error of `app` for the command line argv: "; did you mean 'analyze'?"
/// for an unknown subcommand, "; did you mean --blocks?" for an unknown option of the subcommand
/// given; empty when nothing is near.
[[nodiscard]] std::string suggestion(const CLI::App& app, int argc, const char* const* argv);

}  // namespace granfd::cli
