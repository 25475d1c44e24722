#pragma once
// Named arrays of numbers and texts: what a partial analysis hands to its merge (granfd analyze
// --partial, granfd merge, the ranks of mpirun). Keys are paths ("file/3/msd/weight"); in an HDF5
// file every key is a dataset under the archive's root group, float64 for numbers, int8 bytes
// (UTF-8) for texts, so that h5ls and h5py can look inside.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace granfd {

struct Archive {
  std::map<std::string, std::vector<double>> numbers;
  std::map<std::string, std::string> texts;

  /// The numbers under `key`; FormatError naming `where` and the key when there are none.
  [[nodiscard]] const std::vector<double>& number_array(const std::string& key, const std::string& where) const;
  [[nodiscard]] double number(const std::string& key, const std::string& where) const;
  [[nodiscard]] const std::string& text(const std::string& key, const std::string& where) const;
  [[nodiscard]] bool has(const std::string& key) const { return numbers.count(key) > 0 || texts.count(key) > 0; }
  /// Every entry of `other` under `prefix` + its key.
  void add(const Archive& other, const std::string& prefix = "");
  /// The entries whose keys start with `prefix`, the prefix removed.
  [[nodiscard]] Archive under(const std::string& prefix) const;
};

/// The archive as bytes and back (for MPI); from_bytes throws FormatError on truncated bytes.
[[nodiscard]] std::string to_bytes(const Archive& archive);
[[nodiscard]] Archive from_bytes(const std::string& bytes, const std::string& where);

/// Writes (truncates) `path` with the archive under the group `root`, with a `kind` attribute on
/// it; FormatError or WriteError naming the file when it cannot.
void write_archive(const std::filesystem::path& path, const std::string& root, const std::string& kind,
                   const Archive& archive);
/// Reads the archive under `root` of `path`; FormatError naming the file when it is not one of
/// `kind`.
[[nodiscard]] Archive read_archive(const std::filesystem::path& path, const std::string& root, const std::string& kind);

}  // namespace granfd
