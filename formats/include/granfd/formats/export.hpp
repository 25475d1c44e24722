#pragma once
// `granfd export`: a trajectory as text the common toolkits read (ASE, MDAnalysis, LAMMPS'
// read_dump: tests/python/exports_open_in_their_tools.py; OVITO and VMD read the same layouts):
//   LAMMPS dump: ITEM: TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS, then
//                ATOMS id type element mass x y z ix iy iz vx vy vz (positions wrapped with their
//                image flags; type = species index + 1, element = the species name). No ITEM: TIME
//                when time = step · dt exactly (MDAnalysis' reader parses no TIME; the summary
//                names dt); otherwise ITEM: TIME before TIMESTEP, as LAMMPS writes it.
//   extended XYZ: Lattice, Properties=species:S:1:pos:R:3[:momenta:R:3]:masses:R:1:type:S:1,
//                Time, step, pbc; positions wrapped into the box. ASE's names: species are
//                element symbols (a name that is one, else the `elements` map, else X, ASE's
//                dummy atom), momenta m·v and masses land in Atoms' own arrays
//                (get_velocities, get_masses); `type` keeps granfd's species name.
// Numbers with 17 significant digits: `granfd import` of the export gives the same trajectory
// (velocities from extended XYZ's momenta to the last bit or two).
// A 2-D trajectory gets z = 0 (LAMMPS' 2-D box: periodic z bounds [−0.5, 0.5]; extxyz a
// non-periodic z of 1).
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "granfd/formats/trajectory.hpp"

namespace granfd {

enum class ExportFormat { lammps_dump, extxyz };

struct ExportSummary {
  std::size_t n_frames = 0;
  std::size_t n_particles = 0;
  std::vector<std::string> notes;  ///< what a reader of the output needs to know (dt, symbols)
};

/// Species name → chemical symbol for extended XYZ (ASE needs element symbols).
using ElementMap = std::map<std::string, std::string>;

/// Reads `input` block by block and writes `output` in `format`. Throws FormatError when the
/// input has no positions, no box edges (an open box) or a species name with spaces, InputError
/// for an output that is the input, WriteError when the disk refuses a write.
ExportSummary export_trajectory(const std::filesystem::path& input, const std::filesystem::path& output,
                                ExportFormat format, const ReaderOptions& options, const ElementMap& elements = {});

/// The particle ids a LAMMPS dump of this trajectory holds: the file's own when they are all ≥ 1
/// (LAMMPS ids are positive), else row + 1 (granfd's and most H5MD files count from 0).
[[nodiscard]] std::vector<std::int64_t> lammps_ids(const TrajectoryInfo& info);

/// Whether `symbol` is a chemical element's symbol as ASE spells it ("He", not "HE"), or X.
[[nodiscard]] bool is_element_symbol(const std::string& symbol);

}  // namespace granfd
