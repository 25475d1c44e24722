#include "granfd/formats/import.hpp"

#include <algorithm>
#include <cmath>

#include "granfd/core/error.hpp"
#include "granfd/formats/h5md_writer.hpp"
#include "granfd/formats/unwrap.hpp"

namespace granfd {

ImportSummary import_trajectory(const std::filesystem::path& input, const std::filesystem::path& output,
                                const ReaderOptions& options, int padded_dimension) {
  if (std::filesystem::exists(output) && std::filesystem::equivalent(input, output))
    throw InputError("-o " + output.string() + " is the input file");
  auto reader = open_trajectory(input, options);
  const TrajectoryInfo& info = reader->info();
  const std::string where = input.string();
  if (!info.has_time()) throw FormatError(where + ": has no time; give " + option_name("dt") + " (time = step · dt)");
  if (!info.has_mass())
    throw FormatError(where + ": has no masses; give " + option_name("mass") + " LABEL=M for each species (" + [&] {
      std::string s;
      for (const auto& n : info.species_names) s += (s.empty() ? "" : ", ") + n;
      return s;
    }() + ")");
  if (info.box_varies) throw FormatError(where + ": the box changes in time; the granfd contract needs a fixed box");
  if (!info.box.any_periodic())
    throw FormatError(where + ": the box is open (no periodic axis); the granfd contract needs a periodic box");

  const auto d = static_cast<std::size_t>(info.dimension);
  const std::size_t D = std::max<std::size_t>(d, static_cast<std::size_t>(std::max(padded_dimension, 0)));
  H5mdWriterConfig config;
  config.author = info.author.empty() ? "granfd import" : info.author;
  config.n_particles = info.n_particles;
  config.dimension = static_cast<int>(D);
  config.box_edges = info.box.edges;
  config.periodic = info.box.periodic;
  if (D > d) {
    config.system_dimension = info.dimension;
    config.box_edges.resize(D, 1.0);
    config.periodic.resize(D, false);
  }
  config.species = info.species;
  config.species_names = info.species_names;
  config.mass = info.mass;
  const bool periodic = info.box.any_periodic();
  FieldSet fields;
  if (info.fields.contains(Field::position))
    fields |= periodic ? (Field::position | Field::image) : FieldSet(Field::position);
  if (info.fields.contains(Field::velocity)) fields |= Field::velocity;
  config.fields = fields;
  config.planned_frames = info.n_frames;
  config.method = "import";
  config.imported_from =
      info.format + (info.format_version.empty() ? "" : " " + info.format_version) + " file " + where +
      (info.creator.empty()
           ? ""
           : ", written by " + info.creator + (info.creator_version.empty() ? "" : " " + info.creator_version));
  config.scene_text = info.scene_text;
  config.seed = info.seed.value_or(0);
  config.run_id = info.run_id;
  config.drag = info.markers.has_drag;
  config.drag_tagged = info.markers.drag.tagged;
  config.drag_force = info.markers.drag.force;
  config.drag_force.resize(D, 0.0);
  config.kicks = info.markers.has_kicks;
  config.kick_axis = info.markers.kick.kick_axis;
  config.wave_axis = info.markers.kick.wave_axis;
  H5mdWriter writer(output, config);

  ImportSummary summary;
  summary.warnings = info.warnings;
  summary.n_particles = info.n_particles;
  const std::size_t stride = info.n_particles * d, padded_stride = info.n_particles * D;
  const std::size_t block = std::max<std::size_t>(1, (std::size_t{1} << 22U) / std::max<std::size_t>(stride, 1));
  // Positions are unwrapped as the analysis of the input would (images, or minimum image), then
  // folded into [0, L) with their image counts, so position + L·image is that unwrapped path.
  std::optional<Unwrapper> unwrapper;
  FieldSet read_fields = info.fields;
  if (fields.contains(Field::position) && periodic) {
    unwrapper.emplace(info, UnwrapMode::automatic);
    read_fields |= unwrapper->required_fields();
  }
  std::vector<double> wrapped(stride), padded(D > d ? padded_stride : 0), padded_velocity(padded.size());
  std::vector<std::int32_t> image(stride), padded_image(D > d ? padded_stride : 0);
  // Rows of d values spread into rows of D, the rest left 0 (as they are when D = d).
  auto pad = [&](auto from, auto& to) -> decltype(from) {
    if (D == d || from.empty()) return from;
    for (std::size_t i = 0; i < info.n_particles; ++i)
      for (std::size_t a = 0; a < d; ++a) to[i * D + a] = from[i * d + a];
    return to;
  };
  for (std::size_t first = 0; first < info.n_frames; first += block) {
    const std::size_t count = std::min(block, info.n_frames - first);
    FrameBlock b = reader->read(first, count, read_fields);
    std::span<const double> unwrapped;
    if (unwrapper) unwrapped = unwrapper->unwrap(b);
    for (std::size_t t = 0; t < count; ++t) {
      std::span<const double> position, velocity;
      std::span<const std::int32_t> images;
      if (fields.contains(Field::position)) {
        position = b.position_of(t);
        if (periodic) {
          const double* L = b.box_edges.data() + t * d;
          const double* u = unwrapped.data() + t * stride;
          for (std::size_t k = 0; k < stride; ++k) {
            const std::size_t a = k % d;
            if (!info.box.periodic[a]) {
              wrapped[k] = u[k];
              image[k] = 0;
            } else {
              // Folded afresh from the unwrapped position: LAMMPS' own wrapped coordinates may lie
              // slightly outside the box between re-neighbourings, which the contract forbids.
              const Folded folded = fold_into_box(u[k], L[a]);
              wrapped[k] = folded.x;
              image[k] = folded.image;
            }
          }
          position = wrapped;
          images = image;
        }
      }
      if (fields.contains(Field::velocity)) velocity = b.velocity_of(t);
      writer.append_frame(b.step[t], b.time[t], pad(position, padded), pad(images, padded_image),
                          pad(velocity, padded_velocity));
    }
  }
  for (const auto& seg : info.markers.drag.segments) {
    writer.drag_on(seg.step_on, seg.time_on, seg.sign);
    if (seg.step_off >= 0) writer.drag_off(seg.step_off, seg.time_off);
  }
  for (const auto& kick : info.markers.kick.kicks) writer.append_kick(kick);
  writer.close();
  if (unwrapper)
    for (auto& w : unwrapper->warnings()) summary.warnings.push_back(w);
  summary.n_frames = info.n_frames;
  return summary;
}

}  // namespace granfd
