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
