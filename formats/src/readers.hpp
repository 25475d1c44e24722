#pragma once
// The concrete readers behind open_trajectory(), private to formats/.
#include <filesystem>
#include <memory>
#include <string>

#include "granfd/formats/arrays.hpp"
#include "granfd/formats/trajectory.hpp"

namespace granfd::detail {

struct ReaderAccess {
  static TrajectoryInfo& info(TrajectoryReader& reader) { return reader.m_info; }
};

std::unique_ptr<TrajectoryReader> open_h5md(const std::filesystem::path& path, const ReaderOptions& options);
std::unique_ptr<TrajectoryReader> open_lammps_dump(const std::filesystem::path& path, const ReaderOptions& options);
std::unique_ptr<TrajectoryReader> open_extxyz(const std::filesystem::path& path, const ReaderOptions& options);
std::unique_ptr<TrajectoryReader> open_arrays(const std::filesystem::path& name,
                                              std::shared_ptr<const TrajectoryArrays> arrays,
                                              const ReaderOptions& options);

/// Labels → species indices in order of first appearance of the sorted distinct labels.
void assign_species(TrajectoryInfo& info, const std::vector<std::string>& labels_per_particle);

/// Fills what the file leaves out from the options (time from dt, masses, species map) and
/// checks the result. Every reader calls it last in its constructor.
void apply_options(TrajectoryInfo& info, const ReaderOptions& options);

/// The trajectory through the axes it is analysed in: those `--dimension d` keeps (the first d),
/// or, without it, all but the flat ones (positions constant and velocities zero in frames spread
/// over the file: a 2-D run in a 3-D file), with a warning; a flat axis that moves in a frame read
/// later is a FormatError naming the frame. Markers are mapped to the kept axes.
[[nodiscard]] std::unique_ptr<TrajectoryReader> select_axes(std::unique_ptr<TrajectoryReader> reader,
                                                            const ReaderOptions& options);

/// d = 2 when a 3-column file holds a flat third coordinate (LAMMPS and ASE write z for 2-D).
[[nodiscard]] bool third_axis_is_flat(const std::vector<double>& z);
/// A text reader that drops a z column flat in the first frame says so (z0: its value there) …
[[nodiscard]] std::string flat_z_warning(const std::string& where, double z0);
/// … and holds every later frame to it: FormatError when `who`'s z in `frame` is not `first`.
void require_flat_z(double z, double first, const std::string& where, const std::string& who, std::size_t frame);

}  // namespace granfd::detail
