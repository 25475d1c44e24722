#pragma once
// `granfd validate`: does a file meet the granfd file contract (docs/file-format.md)?
#include <filesystem>
#include <string>
#include <vector>

namespace granfd {

/// One line per problem found; empty when the file conforms. Never throws for a bad file:
/// an unreadable file is itself a problem.
[[nodiscard]] std::vector<std::string> validate_trajectory(const std::filesystem::path& path);

}  // namespace granfd
