#pragma once
// What every command checks before it opens a file it was given: that it is a regular file.
// A FIFO would block the reader forever and a device such as /dev/zero would feed it an endless
// line; both are refused by name instead.
#include <filesystem>
#include <string>

namespace granfd {

/// Empty when `path` names a regular file (after symbolic links), else why not, e.g.
/// "run.h5: no such file", "runs: is a directory", "/dev/zero: is not a regular file (a device)".
[[nodiscard]] inline std::string not_a_regular_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  const std::string where = path.string();
  if (ec || st.type() == std::filesystem::file_type::not_found) return where + ": no such file";
  switch (st.type()) {
    case std::filesystem::file_type::regular:
      return {};
    case std::filesystem::file_type::directory:
      return where + ": is a directory";
    case std::filesystem::file_type::fifo:
      return where + ": is not a regular file (a FIFO)";
    case std::filesystem::file_type::socket:
      return where + ": is not a regular file (a socket)";
    case std::filesystem::file_type::block:
    case std::filesystem::file_type::character:
      return where + ": is not a regular file (a device)";
    default:
      return where + ": is not a regular file";
  }
}

}  // namespace granfd
