// A trajectory seen through fewer axes than it stores: a 2-D run in a 3-D file (z and v_z
// constant, as MDAnalysis and many LAMMPS set-ups write it), or the axes `--dimension` keeps.
#include <algorithm>
#include <cmath>

#include "granfd/core/error.hpp"
#include "readers.hpp"

namespace granfd::detail {

namespace {

constexpr const char* axis_name[] = {"x", "y", "z"};

// The stored axes that are flat in a few frames spread over the file: positions one value per
// particle and velocities zero. With one frame, or without velocities, "never changes" says
// nothing, so the positions must then also be one value for every particle (the z = 0 of a 2-D
// run). flat_position[a] is each particle's position on a flat axis a.
std::vector<bool> flat_axes(TrajectoryReader& reader, std::vector<std::vector<double>>& flat_position) {
  const auto& info = reader.info();
  const auto D = static_cast<std::size_t>(info.dimension);
  const std::size_t N = info.n_particles, T = info.n_frames;
  const bool positions = info.fields.contains(Field::position), velocities = info.fields.contains(Field::velocity);
  if (T == 0 || N == 0 || (!positions && !velocities)) return std::vector<bool>(D, false);
  FieldSet fields;
  if (positions) fields |= Field::position;
  if (velocities) fields |= Field::velocity;
  std::vector<std::size_t> frames{0, T / 4, T / 2, (3 * T) / 4, T - 1};
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  std::vector<bool> flat(D, true), common(D, true);
  flat_position.assign(D, std::vector<double>(N, 0.0));
  FrameBlock b;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    b = reader.read(frames[k], 1, fields, std::move(b));
    for (std::size_t a = 0; a < D; ++a) {
      auto& reference = flat_position[a];
      for (std::size_t i = 0; i < N && flat[a]; ++i) {
        if (velocities && b.velocity[i * D + a] != 0.0) flat[a] = false;
        if (!positions) continue;
        const double x = b.position[i * D + a];
        if (k == 0) reference[i] = x;
        if (x != reference[i]) flat[a] = false;
        common[a] = common[a] && x == reference[0];
      }
    }
  }
  for (std::size_t a = 0; a < D; ++a)
    if (positions && (frames.size() == 1 || !velocities) && !common[a]) flat[a] = false;
  return flat;
}

class AxisSelection final : public TrajectoryReader {
 public:
  AxisSelection(std::unique_ptr<TrajectoryReader> inner, std::vector<int> kept, std::vector<int> flat,
                std::vector<std::vector<double>> flat_position, const std::string& warning)
      : m_inner(std::move(inner)),
        m_kept(std::move(kept)),
        m_flat(std::move(flat)),
        m_flat_position(std::move(flat_position)) {
    m_info = m_inner->info();
    if (!warning.empty()) m_info.warnings.push_back(warning);
    const TrajectoryInfo& full = m_inner->info();
    const int d = static_cast<int>(m_kept.size());
    m_info.dimension = d;
    m_info.box.dimension = d;
    m_info.box.periodic.clear();
    m_info.box.edges.clear();
    for (int a : m_kept) {
      const auto ua = static_cast<std::size_t>(a);
      m_info.box.periodic.push_back(full.box.periodic[ua]);
      if (!full.box.edges.empty()) m_info.box.edges.push_back(full.box.edges[ua]);
    }
    if (!m_info.box.any_periodic() && m_info.positions == PositionConvention::wrapped)
      m_info.positions = PositionConvention::open;
    auto& markers = m_info.markers;
    const std::string where = full.path.string() + ": " + markers.location;
    if (markers.has_drag) {
      for (int a = 0; a < full.dimension; ++a)
        if (std::find(m_kept.begin(), m_kept.end(), a) == m_kept.end() &&
            markers.drag.force[static_cast<std::size_t>(a)] != 0.0)
          throw FormatError(where + "/drag/force acts along " + axis_name[a] + ", an axis that is not analysed");
      std::vector<double> force;
      for (int a : m_kept) force.push_back(markers.drag.force[static_cast<std::size_t>(a)]);
      markers.drag.force = force;
    }
    if (markers.has_kicks) {
      auto position_of = [&](int a, const char* what) {
        const auto it = std::find(m_kept.begin(), m_kept.end(), a);
        if (it == m_kept.end())
          throw FormatError(where + "/kick: the " + what + " is " + axis_name[a] + ", an axis that is not analysed");
        return static_cast<int>(it - m_kept.begin());
      };
      markers.kick.kick_axis = position_of(markers.kick.kick_axis, "kicked axis");
      markers.kick.wave_axis = position_of(markers.kick.wave_axis, "wave vector's axis");
    }
  }

  [[nodiscard]] std::size_t preferred_block_frames() const override { return m_inner->preferred_block_frames(); }

 private:
  void read_frames(std::size_t first, std::size_t count, FieldSet fields, FrameBlock& out) override {
    read_frames(first, count, fields, 0, m_info.n_particles, out);
  }
  void read_frames(std::size_t first, std::size_t count, FieldSet fields, std::size_t first_particle,
                   std::size_t n_particles, FrameBlock& out) override {
    // The flat axes are checked in what is read (positions constant, velocities zero): a moving
    // particle shows in either, and nothing more is read for the check.
    m_block = m_inner->read_particles(first, count, fields, first_particle, n_particles, std::move(m_block));
    check_flat(m_block, first_particle);
    const auto D = static_cast<std::size_t>(m_inner->info().dimension);
    const std::size_t d = m_kept.size(), values = count * n_particles;
    auto keep = [&](const auto& from, auto& to) {
      to.resize(values * d);
      for (std::size_t k = 0; k < values; ++k)
        for (std::size_t a = 0; a < d; ++a) to[k * d + a] = from[k * D + static_cast<std::size_t>(m_kept[a])];
    };
    if (fields.contains(Field::position)) keep(m_block.position, out.position);
    if (fields.contains(Field::image)) keep(m_block.image, out.image);
    if (fields.contains(Field::velocity)) keep(m_block.velocity, out.velocity);
    if (fields.contains(Field::malliavin_weight)) keep(m_block.malliavin_weight, out.malliavin_weight);
    out.box_edges.clear();
    if (!m_block.box_edges.empty()) {
      out.box_edges.resize(count * d);
      for (std::size_t t = 0; t < count; ++t)
        for (std::size_t a = 0; a < d; ++a)
          out.box_edges[t * d + a] = m_block.box_edges[t * D + static_cast<std::size_t>(m_kept[a])];
    }
  }

  // A flat axis was judged from a few frames: every frame read afterwards is held to it.
  void check_flat(const FrameBlock& b, std::size_t first_particle) const {
    const auto D = static_cast<std::size_t>(b.dimension);
    for (std::size_t f = 0; f < m_flat.size(); ++f) {
      const auto a = static_cast<std::size_t>(m_flat[f]);
      for (std::size_t t = 0; t < b.n_frames; ++t)
        for (std::size_t i = 0; i < b.n_particles; ++i) {
          const std::size_t k = (t * b.n_particles + i) * D + a;
          const bool moved = !b.position.empty() && b.position[k] != m_flat_position[f][first_particle + i];
          const bool moving = !b.velocity.empty() && b.velocity[k] != 0.0;
          if (moved || moving)
            throw FormatError(m_info.path.string() + ": axis " + axis_name[a] +
                              ", taken as flat from the frames checked when the file was opened, " +
                              (moved ? "moves" : "has a velocity") + " at frame " + std::to_string(b.first_frame + t) +
                              " (particle " + std::to_string(first_particle + i) + "); give " +
                              option_name("dimension") + " " + std::to_string(D) + " to analyse every axis");
        }
    }
  }

  std::unique_ptr<TrajectoryReader> m_inner;
  std::vector<int> m_kept, m_flat;
  std::vector<std::vector<double>> m_flat_position;  // per flat axis: each particle's position on it
  FrameBlock m_block;
};

}  // namespace

std::unique_ptr<TrajectoryReader> select_axes(std::unique_ptr<TrajectoryReader> reader, const ReaderOptions& options) {
  const TrajectoryInfo& info = reader->info();
  const int D = info.dimension;
  if (options.dimension) {
    const int d = *options.dimension;
    if (d < 1 || d > 3) throw InputError(option_name("dimension") + " " + std::to_string(d) + " is outside [1, 3]");
    if (d > D)
      throw InputError(option_name("dimension") + " " + std::to_string(d) + ": " + info.path.string() + " stores " +
                       std::to_string(D) + " axes");
    if (d == D) return reader;
    std::vector<int> kept;
    std::string names;
    for (int a = 0; a < d; ++a) {
      kept.push_back(a);
      names += std::string(names.empty() ? "" : ", ") + axis_name[a];
    }
    const std::string note = info.path.string() + ": " + option_name("dimension") + " " + std::to_string(d) +
                             ": axes " + names + " of the " + std::to_string(D) + " stored are analysed";
    return std::make_unique<AxisSelection>(std::move(reader), kept, std::vector<int>{},
                                           std::vector<std::vector<double>>{}, note);
  }
  // granfd's own files store the system's axes, no more (unless they say so): a run whose disks
  // happen not to move along an axis keeps it.
  if (D < 2 || (info.creator == "granfd" && !info.system_dimension)) return reader;
  std::vector<std::vector<double>> reference;
  const std::vector<bool> is_flat = flat_axes(*reader, reference);
  if (info.system_dimension) {
    // A file padded to more axes than its system has: the padding must be flat, and is dropped
    // without a warning (it is no guess).
    const int d = *info.system_dimension;
    std::vector<int> kept, flat;
    std::vector<std::vector<double>> flat_position;
    for (int a = 0; a < D; ++a) {
      if (a < d) {
        kept.push_back(a);
        continue;
      }
      if (!is_flat[static_cast<std::size_t>(a)])
        throw FormatError(info.path.string() + ": /parameters/granfd/system_dimension is " + std::to_string(d) +
                          " but axis " + axis_name[a] + " is not flat");
      flat.push_back(a);
      flat_position.push_back(std::move(reference[static_cast<std::size_t>(a)]));
    }
    return std::make_unique<AxisSelection>(std::move(reader), kept, flat, flat_position, std::string());
  }
  std::vector<int> kept, flat;
  std::vector<std::vector<double>> flat_position;
  std::string names;
  for (int a = 0; a < D; ++a) {
    if (!is_flat[static_cast<std::size_t>(a)]) {
      kept.push_back(a);
      continue;
    }
    flat.push_back(a);
    flat_position.push_back(std::move(reference[static_cast<std::size_t>(a)]));
    names += std::string(names.empty() ? "" : ", ") + axis_name[a];
  }
  if (flat.empty() || kept.empty()) return reader;
  const std::string warning =
      info.path.string() + ": axis " + names + " is flat (" +
      (info.fields.contains(Field::velocity) ? "positions constant, velocities zero" : "positions constant") +
      " in the frames checked): analysed as d = " + std::to_string(kept.size()) + " (every frame read is checked; " +
      option_name("dimension") + " " + std::to_string(D) + " keeps every axis)";
  return std::make_unique<AxisSelection>(std::move(reader), kept, flat, flat_position, warning);
}

}  // namespace granfd::detail
