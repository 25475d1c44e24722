#pragma once
// The rules every command follows for the files it writes: never one of its inputs, never an
// existing trajectory without --overwrite, and results written under a temporary name and
// renamed when complete, so that no half-written result ever sits under the final name.
#include <filesystem>
#include <string>
#include <vector>

namespace granfd::cli {

/// InputError (exit 2) when `output` is (the same file as) one of `inputs`.
void refuse_input_as_output(const std::string& option, const std::filesystem::path& output,
                            const std::vector<std::filesystem::path>& inputs);
/// One writer per output: an exclusive lock (flock) on "OUT.lock" beside it, held while the
/// output is written and removed after. A second granfd writing the same path — with or
/// without --overwrite — is refused in one line naming the holder's pid (InputError, exit 2).
/// The kernel drops the lock of a killed process; a stale OUT.lock is then taken over. Where no
/// lock file can be made (no such folder, read-only), none is held: writing the output fails next.
class OutputLock {
 public:
  OutputLock(const std::string& option, const std::filesystem::path& output);
  ~OutputLock();
  OutputLock(OutputLock&& other) noexcept;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  OutputLock& operator=(OutputLock&&) = delete;

 private:
  int m_fd = -1;
  std::filesystem::path m_path;
};

/// InputError when `output` exists and `overwrite` is false.
void refuse_existing(const std::string& option, const std::filesystem::path& output, bool overwrite);
/// "OUT.partial-<pid>" beside `output`: where a result is written before it is renamed.
[[nodiscard]] std::filesystem::path partial_path(const std::filesystem::path& output);
/// Renames the partial file onto `output`; WriteError (exit 4) with the system's reason.
void publish(const std::filesystem::path& partial, const std::filesystem::path& output);
/// Writes `text` to `output` through a partial file; every write error is a WriteError (exit 4)
/// naming the option, the file and the system's reason ("No space left on device").
void write_text(const std::string& option, const std::filesystem::path& output, const std::string& text);

}  // namespace granfd::cli
