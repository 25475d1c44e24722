#pragma once
// The one reader interface over every trajectory format granfd reads: H5MD 1.0/1.1 files (ours and
// foreign), LAMMPS text dumps and extended XYZ. The analysis sees only this.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granfd/formats/box.hpp"
#include "granfd/formats/fields.hpp"
#include "granfd/formats/frame_block.hpp"
#include "granfd/formats/perturbation.hpp"
#include "granfd/formats/run_parameters.hpp"

namespace granfd {

/// What the stored positions are.
enum class PositionConvention {
  wrapped,    ///< inside the box; unwrap with images, or by minimum image between frames
  unwrapped,  ///< already continuous in time (LAMMPS xu, or `dump_modify unwrap yes`)
  open,       ///< no periodic axis: nothing to unwrap
};

/// Everything about a trajectory that is fixed in time, read once at open.
struct TrajectoryInfo {
  std::filesystem::path path;
  std::string format;          ///< "H5MD", "LAMMPS dump", "extended XYZ"
  std::string format_version;  ///< "1.1" for H5MD, "" otherwise
  std::string creator;         ///< program that wrote the file, when known
  std::string creator_version;
  std::string author;
  std::string particle_group;                ///< "/particles/all" (H5MD), "" for text formats
  std::vector<std::string> particle_groups;  ///< all particle groups found (H5MD)

  std::size_t n_particles = 0;  ///< N
  int dimension = 0;            ///< d: the axes analysed (the stored ones but flat ones, or --dimension)
  int stored_dimension = 0;     ///< the axes the file stores (d, or more when some are flat or left out)
  /// granfd files padded to more axes than the system has (/parameters/granfd/system_dimension).
  std::optional<int> system_dimension;
  std::size_t n_frames = 0;     ///< T
  Box box;                      ///< the box of the first frame
  bool box_varies = false;      ///< edges differ between frames

  std::vector<std::int64_t> step;  ///< [T]
  std::vector<double> time;        ///< [T]; empty when the file has no time and no dt was given
  bool time_from_dt = false;       ///< time = step · dt from the command line

  FieldSet fields;  ///< per-frame fields present in the file
  PositionConvention positions = PositionConvention::wrapped;

  /// Species: index s of each particle into species_names / species_mass.
  std::vector<std::int32_t> species;
  std::vector<std::string> species_names;  ///< the file's labels ("1", "2", "H", or our names)
  std::vector<double> mass;                ///< m_i per particle; empty when the file has none
  std::vector<std::int64_t> id;            ///< particle ids; empty when the file has none

  PerturbationMarkers markers;
  std::string scene_text;                ///< /parameters/granfd/scene (our files)
  std::optional<std::uint64_t> seed;     ///< /parameters/granfd/seed (our files)
  std::string method;                    ///< /parameters/granfd/method (our files)
  std::string run_id;                    ///< /parameters/granfd/run_id (our files): one id per run
  std::optional<std::uint64_t> realization;  ///< /parameters/granfd/realization (simulated runs)
  /// granfd files: whether the writer closed normally (nullopt: a file that does not say).
  std::optional<bool> complete;
  std::optional<std::size_t> planned_frames;  ///< the frames the run meant to write
  std::optional<RunParameters> physics;  ///< /parameters/granfd/physics (simulated runs)
  /// T_s(t) of the whole simulated system, time [K] and value [K][S] (/observables/temperature):
  /// read only when the particle group holds part of the system ([output] particles), whose
  /// temperatures then come from it.
  std::vector<double> system_temperature_time, system_temperature;

  std::vector<std::string> warnings;  ///< things the reader guessed or fixed, one line each

  [[nodiscard]] std::size_t n_species() const { return species_names.size(); }
  [[nodiscard]] bool has_time() const { return !time.empty(); }
  [[nodiscard]] bool has_mass() const { return !mass.empty(); }
  /// N_s, the number of particles of species s in the particle group.
  [[nodiscard]] std::size_t count(std::int32_t s) const;
  /// N_s of the simulated system: physics count when the file has it, else count(s).
  [[nodiscard]] std::size_t system_count(std::int32_t s) const;
  /// The particle group holds fewer particles than the simulated system ([output] particles).
  [[nodiscard]] bool holds_part_of_the_system() const;
  /// m_s when all particles of species s have one mass (for a species the group does not hold,
  /// the run's physics mass); NaN when masses are unknown or differ.
  [[nodiscard]] double species_mass(std::int32_t s) const;
};

/// "incomplete: 812 of 2001 frames (the writer did not close the file: …)" for a granfd file
/// whose run did not finish; empty for a complete file or one that does not say.
[[nodiscard]] std::string incompleteness(const TrajectoryInfo& info);

/// Which file format to read; `automatic` looks at the file's first bytes, never its name.
enum class FileFormat { automatic, h5md, lammps_dump, extxyz };

/// Options that fill what a file leaves out. All optional.
struct ReaderOptions {
  FileFormat format = FileFormat::automatic;
  std::optional<double> dt;                        ///< time = step · dt when the file has no time
  std::map<std::string, double> masses;            ///< species label → mass, for files without mass
  std::map<std::string, std::string> species_map;  ///< file label → species name (merges labels)
  std::string particle_group;                      ///< H5MD group name; "" = the only / the "all" group
  std::optional<int> dimension;                    ///< d: the first d stored axes, instead of dropping flat ones
  /// A perturbation protocol (protocol_file.hpp): the drag and kicks a foreign run applied,
  /// declared beside its trajectory, become its markers. Empty: none.
  std::filesystem::path protocol;
  /// `validate`: content problems (species ids, time, masses, markers, run parameters) are
  /// collected here, one line each, instead of stopping at the first. Analyses never set it.
  std::vector<std::string>* content_problems = nullptr;
};

namespace detail {
struct ReaderAccess;  // open_trajectory's access to a reader's info (a protocol's markers)
}

/// Streams a trajectory in blocks of frames. Implementations read only the fields asked for.
class TrajectoryReader {
 public:
  virtual ~TrajectoryReader() = default;
  TrajectoryReader(const TrajectoryReader&) = delete;
  TrajectoryReader& operator=(const TrajectoryReader&) = delete;

  [[nodiscard]] const TrajectoryInfo& info() const { return m_info; }
  /// Frames [first, first + count) with the fields asked for (a subset of info().fields).
  /// Throws InputError for a field the file lacks or a range past the end. Pass the previous
  /// block back as `recycled` to reuse its storage: a streaming loop then allocates nothing,
  ///   block = reader.read(first, n, fields, std::move(block));
  [[nodiscard]] FrameBlock read(std::size_t first, std::size_t count, FieldSet fields, FrameBlock recycled = {});
  /// The same for particles [first_particle, first_particle + n_particles) only: what a batch of
  /// per-particle time series needs, without reading the other particles (H5MD: a hyperslab).
  [[nodiscard]] FrameBlock read_particles(std::size_t first, std::size_t count, FieldSet fields,
                                          std::size_t first_particle, std::size_t n_particles,
                                          FrameBlock recycled = {});
  /// A block length (frames) that matches the file's storage, for streaming loops.
  [[nodiscard]] virtual std::size_t preferred_block_frames() const;

 protected:
  TrajectoryReader() = default;
  virtual void read_frames(std::size_t first, std::size_t count, FieldSet fields, FrameBlock& out) = 0;
  /// Particle-range read; the default reads all particles and keeps the range.
  virtual void read_frames(std::size_t first, std::size_t count, FieldSet fields, std::size_t first_particle,
                           std::size_t n_particles, FrameBlock& out);
  TrajectoryInfo m_info;
  friend struct detail::ReaderAccess;
};

/// Opens any supported trajectory, applies the options (dt, masses, species map) and checks the
/// result (finite values, positive masses). Throws FormatError naming the file on bad input.
[[nodiscard]] std::unique_ptr<TrajectoryReader> open_trajectory(const std::filesystem::path& path,
                                                                const ReaderOptions& options = {});

/// "H5MD 1.1", "LAMMPS dump", …
[[nodiscard]] FileFormat detect_format(const std::filesystem::path& path);

}  // namespace granfd
