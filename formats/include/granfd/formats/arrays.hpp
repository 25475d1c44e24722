#pragma once
// A trajectory held in memory — numpy arrays from Python, the frames of an MDAnalysis universe —
// registered under a name that open_trajectory() resolves before any file, so that every
// analysis, the ensemble and the command line's commands read it as they read a file, through
// the same options (dt, masses, species map, dimension, protocol) and the same checks.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace granfd {

struct TrajectoryArrays {
  std::size_t n_frames = 0;      ///< T
  std::size_t n_particles = 0;   ///< N
  int dimension = 0;             ///< d, the axes stored (flat ones are dropped as for a file)
  std::vector<double> position;  ///< [T][N][d], required
  std::vector<double> velocity;  ///< [T][N][d], or empty
  /// Species label of each particle ([N]; "1", "A", …); empty: one species, "0".
  std::vector<std::string> species;
  std::vector<double> mass;        ///< m_i ([N]), or empty (then --mass, or no mobility)
  std::vector<double> box;         ///< [d] edges of a periodic orthorhombic box, or empty: open
  std::vector<double> time;        ///< [T], or empty (then step · dt)
  std::vector<std::int64_t> step;  ///< [T], or empty: 0, 1, 2, …
  /// Positions continuous in time (true) or wrapped into the box (false); nullopt: wrapped when
  /// every frame's positions span at most the box on each axis (first, middle and last frame
  /// looked at), else unwrapped, with a warning that it was judged so.
  std::optional<bool> unwrapped;
  std::string origin = "arrays";  ///< what they came from, for info ("arrays", "MDAnalysis universe")
};

/// Checks the arrays (shapes, finite values, positive masses and edges, increasing time and
/// steps: InputError naming the argument and the value) and registers them. Returns the name
/// that stands for them wherever a trajectory path is taken, e.g. "<arrays 1>".
[[nodiscard]] std::filesystem::path register_arrays(TrajectoryArrays arrays, const std::string& label = "arrays");

/// Forgets registered arrays (readers still open keep their copy alive). Unknown names: nothing.
void release_arrays(const std::filesystem::path& name);

/// The arrays registered under a name, or null: how open_trajectory() tells them from a file.
[[nodiscard]] std::shared_ptr<const TrajectoryArrays> registered_arrays(const std::filesystem::path& name);

}  // namespace granfd
