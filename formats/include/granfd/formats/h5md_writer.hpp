#pragma once
// Writes a trajectory in the granfd file contract (docs/file-format.md): H5MD 1.1, float64,
// chunked extensible datasets, step/time hard-linked between fields sampled together. Frames are
// buffered in blocks; each full block is written and the file flushed, so a run killed at any
// moment leaves a file whose flushed frames all read back.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "granfd/formats/fields.hpp"
#include "granfd/formats/perturbation.hpp"
#include "granfd/formats/run_parameters.hpp"

namespace granfd {

/// One time series under /observables/<name>: `width` values per sample (1 = scalar series),
/// with its H5MD `unit` string in reduced units (units.hpp; empty for a count).
struct ObservableSpec {
  std::string name;
  std::size_t width = 1;
  std::string unit;
};

struct H5mdWriterConfig {
  std::string author = "granfd";
  std::size_t n_particles = 0;  ///< N written (the particle group's size)
  /// The particles written, as indices into the frames passed to append_frame (which then hold
  /// `system_particles` rows), increasing; empty: all, the frames hold N rows. The group's `id`
  /// holds these indices.
  std::vector<std::size_t> selection;
  std::size_t system_particles = 0;
  int dimension = 2;                                                   ///< d
  std::vector<double> box_edges;                                       ///< L_a; empty when no axis is periodic
  std::vector<bool> periodic;                                          ///< per axis; empty = all periodic
  std::vector<std::int32_t> species;                                   ///< s_i ∈ [0, n_species), [N]
  std::vector<std::string> species_names;                              ///< name of each species
  std::vector<double> mass;                                            ///< m_i, [N]
  FieldSet fields = Field::position | Field::image | Field::velocity;  ///< per-frame fields
  std::size_t block_frames = 0;  ///< frames per write block and chunk; 0 = about 4 MiB
  int deflate = 0;               ///< per-frame fields: 0 = stored as is, 1–9 = shuffle + deflate at that level
  std::vector<ObservableSpec> observables;
  bool drag = false;  ///< declare the drag markers (tagged set below)
  std::vector<std::int64_t> drag_tagged;
  std::vector<double> drag_force;  ///< [d]
  bool kicks = false;              ///< declare the kick markers
  int kick_axis = 1, wave_axis = 0;  ///< the kicked axis and the wave vector's (KickMarkers)
  // /parameters/granfd
  std::string scene_text;
  std::uint64_t seed = 0;
  std::optional<std::uint64_t> realization;  ///< simulated runs: writes scene_digest, realization and run_id
  std::string run_id;                        ///< imports: the source's run id, kept (empty: none)
  std::string method;
  std::string thermostat;
  std::string imported_from;             ///< `granfd import`: the source file, format and creator
  /// The system's dimension when it is less than `dimension`: the axes beyond it are flat padding
  /// (z = 0, v_z = 0: `granfd export --to h5md3` of a 2-D run, for readers that need three axes).
  /// Written as /parameters/granfd/system_dimension; 0: the system has `dimension` axes.
  int system_dimension = 0;
  std::optional<std::size_t> planned_frames;  ///< frames the run will write (/parameters/granfd/planned_frames)
  std::optional<RunParameters> physics;  ///< /parameters/granfd/physics (simulated runs)
};

class H5mdWriter {
 public:
  /// Creates (truncates) `path`. Throws FormatError naming the file when it cannot.
  H5mdWriter(const std::filesystem::path& path, H5mdWriterConfig config);
  ~H5mdWriter();  ///< flushes what is buffered, without marking the file complete; never throws
  H5mdWriter(H5mdWriter&&) noexcept;
  H5mdWriter& operator=(H5mdWriter&&) noexcept;

  /// Appends one frame. Spans hold [N][d] values of the fields in config.fields (others empty),
  /// or [system_particles][d] with a selection, of which the selected rows are written.
  void append_frame(std::int64_t step, double time, std::span<const double> position,
                    std::span<const std::int32_t> image, std::span<const double> velocity,
                    std::span<const double> malliavin_weight = {});
  /// Appends one sample of a declared observable.
  void append_observable(std::size_t observable, std::int64_t step, double time, std::span<const double> values);
  /// Records a drag segment switched on (signs γ_i for the tagged particles).
  void drag_on(std::int64_t step, double time, std::span<const std::int8_t> sign);
  /// Records the end of the drag segment that is on.
  void drag_off(std::int64_t step, double time);
  /// Records a kick (signs γ_i for all N particles).
  void append_kick(const Kick& kick);

  /// Writes every buffered frame, sample and marker and flushes the file.
  void flush();
  /// flush(), mark the file complete (one row in /parameters/granfd/complete) and close. A file
  /// the writer did not close (a killed or failed run) keeps every flushed frame and reads as
  /// incomplete.
  void close();

  [[nodiscard]] std::size_t frames_written() const;

  struct Impl;  // opaque

 private:
  std::unique_ptr<Impl> m_impl;
};

}  // namespace granfd
