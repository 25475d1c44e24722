#pragma once
// Perturbation protocols: what a run did to its particles that its trajectory does not record
// (a LAMMPS `fix addforce` on two groups, a velocity kick ξ cos(k x) at known steps), declared in
// a small TOML file and turned into the markers granfd's own runs carry (perturbation.hpp), so
// that the mobility, R_s, C_s and every FD check run on any trajectory. docs/protocol.md gives the
// format; in short, particles are named by the trajectory's ids (row + 1 where it has none):
//
//   [drag]                          # F_i = γ_i F on the tagged particles while a segment is on
//   force = [0.5, 0.0]              # F for γ = +1, one component per axis analysed
//                                   #   (or amplitude = 0.5 and axis = "x")
//   plus = [1, 3, 5]                # ids with γ = +1 …
//   minus = [2, 4, 6]               # … and γ = −1 (or particles = [...] with signs = [...])
//   [[drag.segment]]                # one per interval the force was on
//   on = 1000                       # the first step it acts: a frame at or after it is the origin
//   off = 21000                     # the first step it no longer acts (omit: to the end)
//   signs = [...]                   # optional: this segment's γ, in the order of the tagged ids
//
//   [kicks]                         # v_axis += γ_i ξ cos(2π mode x_wave / L) / m_i at each step
//   amplitude = 0.1                 # ξ
//   mode = 1                        # n_k
//   axis = "y"                      # kicked axis (default y), wave_axis (default x)
//   [[kicks.kick]]
//   step = 5000                     # a frame's step: the frame shows the velocities just after it
//   signs = [...]                   # γ of every particle in increasing id order (or sign = 1)
//                                   # amplitude and mode may be given per kick too
//
// Every mismatch with the trajectory (an id it does not hold, a step outside it, a kick between
// frames, a wrong count of signs) is an InputError of one line naming the key and the value.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "granfd/formats/perturbation.hpp"
#include "granfd/formats/trajectory.hpp"

namespace granfd {

/// The markers the protocol at `path` declares for the trajectory `info` (its ids, steps, times,
/// d and N). `info` must not carry markers of its own.
[[nodiscard]] PerturbationMarkers read_protocol(const std::filesystem::path& path, const TrajectoryInfo& info);

/// The protocol text that declares `info.markers`, naming particle row i by `ids[i]` (the ids of
/// the file the protocol goes with: granfd export writes lammps_ids()).
[[nodiscard]] std::string protocol_text(const TrajectoryInfo& info, const std::vector<std::int64_t>& ids);

}  // namespace granfd
