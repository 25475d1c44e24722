#pragma once
// Runs the granfd binary as a user would, capturing exit code, stdout and stderr.
#include <filesystem>
#include <string>

namespace granfd::test {

struct Run {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `granfd ARGS` through /bin/sh (ARGS quoted by the caller).
Run granfd(const std::string& args);

/// The bytes of a file ("" when it cannot be read).
std::string slurp(const std::filesystem::path& path);

}  // namespace granfd::test
