#pragma once
// Small synthetic trajectories with known content, written by the granfd writer, for tests.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "granfd/formats/h5md_writer.hpp"

namespace granfd::test {

/// A unique path under the test's temporary folder, with nothing there (a stale file is removed).
std::filesystem::path temp_path(const std::string& name);

/// x_i(t) for the synthetic trajectory: particle i drifts with velocity (0.1 i, −0.05 i) from a
/// lattice point, in a box of side L = 10; images count the crossings.
struct Synthetic {
  std::size_t n_particles = 7;
  int dimension = 2;
  std::size_t n_frames = 25;
  double box = 10.0;
  double dt = 0.5;
  [[nodiscard]] double unwrapped(std::size_t t, std::size_t i, int a) const;
  [[nodiscard]] double velocity(std::size_t i, int a) const;
  [[nodiscard]] H5mdWriterConfig config() const;
  /// Writes n_frames frames (all three fields) and returns the path.
  void write(const std::filesystem::path& path, std::size_t block_frames = 4) const;
};

}  // namespace granfd::test
