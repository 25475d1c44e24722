#pragma once
// `granfd validate`: does a file meet the granfd file contract (docs/file-format.md)?
#include <filesystem>
#include <string>
#include <vector>

namespace granfd {

/// What a file is, against the contract. Never throws for a bad file: an unreadable file is
/// itself a problem.
struct Validation {
  /// What keeps granfd from reading the file, or would make its numbers garbage: a read that
  /// fails, refused content (species ids, time, markers, masses), a non-finite value.
  std::vector<std::string> problems;
  /// Where a readable file departs from the granfd contract (version, units, chunking, links,
  /// /parameters/granfd, …), one line each; for granfd's own files these are problems too.
  std::vector<std::string> differences;
  bool foreign = false;  ///< not written by granfd (its differences are no fault: granfd import converts)
};
[[nodiscard]] Validation validate_file(const std::filesystem::path& path);

/// The problems of validate_file, with the contract differences of granfd's own files: empty
/// when a granfd file conforms, or a foreign file reads whole.
[[nodiscard]] std::vector<std::string> validate_trajectory(const std::filesystem::path& path);

}  // namespace granfd
