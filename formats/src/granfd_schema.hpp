#pragma once
// granfd's own part of an H5MD file, read and written in one place (granfd_schema.cpp): the
// schema version (granfd/formats/schema.hpp says what each means), /parameters/granfd (scene,
// seed, method, provenance, completion), the run parameters (/parameters/granfd/physics), the
// perturbation markers and the system's temperatures for a file holding part of it. The writer
// appends the markers as they happen (h5md_writer.cpp: drag_on, drag_off, append_kick) in the
// layout read here.
#include <hdf5.h>

#include <string>

#include "granfd/formats/run_parameters.hpp"
#include "granfd/formats/trajectory.hpp"

namespace granfd::detail {

/// Everything of granfd's own part that `file` holds, into `info` (its particle group, box and
/// frames already read); `where` names the file in messages. FormatError naming the dataset or
/// attribute and the value on anything malformed.
void read_granfd_part(hid_t file, const std::string& where, TrajectoryInfo& info);

/// /parameters/granfd/physics, in the current schema.
void write_run_parameters(hid_t file, const RunParameters& p, const std::string& where);

}  // namespace granfd::detail
