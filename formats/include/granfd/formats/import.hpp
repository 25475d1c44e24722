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
/// needs (time without --dt, say).
ImportSummary import_trajectory(const std::filesystem::path& input, const std::filesystem::path& output,
                                const ReaderOptions& options);

}  // namespace granfd
