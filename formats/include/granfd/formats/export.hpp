#pragma once
// `granfd export`: a trajectory as text the common viewers and toolkits read (OVITO, VMD, ASE):
//   LAMMPS dump: ITEM: TIMESTEP, TIME, NUMBER OF ATOMS, BOX BOUNDS, then
//                ATOMS id type element mass x y z ix iy iz vx vy vz (positions wrapped with their
//                image flags; type = species index + 1, element = the species name)
//   extended XYZ: Lattice, Properties=species:S:1:pos:R:3[:velo:R:3]:mass:R:1, Time, step, pbc,
//                positions wrapped into the box (ASE's convention)
// Numbers with 17 significant digits: `granfd import` of the export gives the same trajectory.
// A 2-D trajectory gets z = 0 (LAMMPS bounds [−0.5, 0.5], extxyz a non-periodic z of 1).
#include <filesystem>

#include "granfd/formats/trajectory.hpp"

namespace granfd {

enum class ExportFormat { lammps_dump, extxyz };

struct ExportSummary {
  std::size_t n_frames = 0;
  std::size_t n_particles = 0;
};

/// Reads `input` block by block and writes `output` in `format`. Throws FormatError when the
/// input has no positions, no box edges (an open box) or a species name with spaces, InputError
/// for an output that is the input, WriteError when the disk refuses a write.
ExportSummary export_trajectory(const std::filesystem::path& input, const std::filesystem::path& output,
                                ExportFormat format, const ReaderOptions& options);

}  // namespace granfd
