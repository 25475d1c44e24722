#pragma once
// `granfd import`: any supported trajectory to an H5MD file of the granfd contract.
#include <filesystem>

#include "granfd/formats/trajectory.hpp"

namespace granfd {

struct ImportSummary {
  std::size_t n_frames = 0;
  std::size_t n_particles = 0;
  std::vector<std::string> warnings;
};

/// Reads `input` block by block and writes `output`: every per-frame field, species, masses,
/// ids, box and the source's creator. Throws FormatError when the input lacks what the contract
/// needs (time without --dt, say). With `padded_dimension` above the input's d, the file stores
/// that many axes, the extra ones flat (positions and velocities 0, image 0, an open edge of 1)
/// and /parameters/granfd/system_dimension = d, so that granfd reads it back in d dimensions and
/// readers that need three axes (MDAnalysis) open it: `granfd export --to h5md3`.
ImportSummary import_trajectory(const std::filesystem::path& input, const std::filesystem::path& output,
                                const ReaderOptions& options, int padded_dimension = 0);

}  // namespace granfd
