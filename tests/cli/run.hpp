#pragma once
// Runs the granfd binary as a user would, capturing exit code, stdout and stderr.
#include <string>

namespace granfd::test {

struct Run {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `granfd ARGS` through /bin/sh (ARGS quoted by the caller).
Run granfd(const std::string& args);

}  // namespace granfd::test
