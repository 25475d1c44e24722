#include "granfd/formats/export.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "granfd/formats/error.hpp"
#include "granfd/formats/unwrap.hpp"

namespace granfd {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const noexcept {
    if (f != nullptr) std::fclose(f);
  }
};

}  // namespace

ExportSummary export_trajectory(const std::filesystem::path& input, const std::filesystem::path& output,
                                ExportFormat format, const ReaderOptions& options) {
  if (std::filesystem::exists(output) && std::filesystem::equivalent(input, output))
    throw InputError("-o " + output.string() + " is the input file");
  auto reader = open_trajectory(input, options);
  const TrajectoryInfo& info = reader->info();
  const std::string where = input.string();
  if (!info.fields.contains(Field::position)) throw FormatError(where + ": has no positions to export");
  if (info.box_varies) throw FormatError(where + ": the box changes in time; export writes a fixed box");
  const auto d = static_cast<std::size_t>(info.dimension);
  // Both formats need the box: without edges (an open box) the bounds would be made up.
  if (info.box.edges.size() != d)
    throw FormatError(where + ": has no box edges (" + std::to_string(info.box.edges.size()) + " for d = " +
                      std::to_string(d) + "); export writes the box the viewers draw, and cannot invent one");
  // Species names are one whitespace-separated field of both formats.
  for (const auto& name : info.species_names)
    if (name.empty() || name.find_first_of(" \t\r\n\"") != std::string::npos)
      throw FormatError(where + ": species name '" + name + "' cannot be one field of a text line (spaces, quotes)");
  const bool velocities = info.fields.contains(Field::velocity);
  const bool stored_images = info.fields.contains(Field::image);
  // Wrapped positions with images as stored, or, without stored images, folded from the
  // unwrapped path (images, minimum image or as stored, as the analysis would unwrap).
  Unwrapper unwrapper(info, UnwrapMode::automatic);
  FieldSet fields = stored_images ? (Field::position | Field::image) : unwrapper.required_fields();
  if (velocities) fields |= Field::velocity;
  std::unique_ptr<std::FILE, FileCloser> out(std::fopen(output.c_str(), "w"));
  if (!out) throw WriteError(output.string() + ": cannot create the file: " + std::strerror(errno));
  auto put = [&](const char* text) {
    if (std::fputs(text, out.get()) < 0) throw WriteError(output.string() + ": cannot write: " + std::strerror(errno));
  };
  char buffer[512];
  std::vector<double> x(d), edges(3, 1.0);
  std::vector<std::int32_t> image(d);
  std::vector<bool> periodic(3, false);
  for (std::size_t a = 0; a < d && a < info.box.edges.size(); ++a) edges[a] = info.box.edges[a];
  for (std::size_t a = 0; a < d && a < info.box.periodic.size(); ++a) periodic[a] = info.box.periodic[a];
  ExportSummary summary{info.n_frames, info.n_particles};
  FrameBlock block;
  const std::size_t chunk = reader->preferred_block_frames();
  for (std::size_t first = 0; first < info.n_frames; first += chunk) {
    const std::size_t count = std::min(chunk, info.n_frames - first);
    block = reader->read(first, count, fields, std::move(block));
    const std::span<const double> unwrapped =
        stored_images ? std::span<const double>() : unwrapper.unwrap(block);
    for (std::size_t t = 0; t < count; ++t) {
      const std::size_t frame = first + t;
      const double time = info.has_time() ? info.time[frame] : std::nan("");
      if (format == ExportFormat::lammps_dump) {
        std::snprintf(buffer, sizeof buffer, "ITEM: TIMESTEP\n%lld\n", static_cast<long long>(info.step[frame]));
        put(buffer);
        if (info.has_time()) std::snprintf(buffer, sizeof buffer, "ITEM: TIME\n%.17g\n", time), put(buffer);
        std::snprintf(buffer, sizeof buffer, "ITEM: NUMBER OF ATOMS\n%zu\nITEM: BOX BOUNDS %s %s %s\n",
                      info.n_particles, periodic[0] ? "pp" : "ff", periodic[1] ? "pp" : "ff",
                      periodic[2] ? "pp" : "ff");
        put(buffer);
        for (std::size_t a = 0; a < 3; ++a) {
          if (a < d)
            std::snprintf(buffer, sizeof buffer, "0 %.17g\n", edges[a]);
          else
            std::snprintf(buffer, sizeof buffer, "-0.5 0.5\n");
          put(buffer);
        }
        put(velocities ? "ITEM: ATOMS id type element mass x y z ix iy iz vx vy vz\n"
                       : "ITEM: ATOMS id type element mass x y z ix iy iz\n");
      } else {
        std::snprintf(buffer, sizeof buffer,
                      "%zu\nLattice=\"%.17g 0 0 0 %.17g 0 0 0 %.17g\" Properties=species:S:1:pos:R:3%s:mass:R:1",
                      info.n_particles, edges[0], edges[1], edges[2], velocities ? ":velo:R:3" : "");
        put(buffer);
        if (info.has_time()) std::snprintf(buffer, sizeof buffer, " Time=%.17g", time), put(buffer);
        std::snprintf(buffer, sizeof buffer, " step=%lld pbc=\"%s %s %s\"\n", static_cast<long long>(info.step[frame]),
                      periodic[0] ? "T" : "F", periodic[1] ? "T" : "F", periodic[2] ? "T" : "F");
        put(buffer);
      }
      for (std::size_t i = 0; i < info.n_particles; ++i) {
        const std::size_t k = t * block.frame_stride() + i * d;
        for (std::size_t a = 0; a < d; ++a) {
          if (stored_images) {
            x[a] = block.position[k + a], image[a] = block.image[k + a];
          } else if (periodic[a]) {
            const Folded f = fold_into_box(unwrapped[k + a], edges[a]);
            x[a] = f.x, image[a] = f.image;
          } else {
            x[a] = unwrapped[k + a], image[a] = 0;
          }
        }
        const auto s = static_cast<std::size_t>(info.species[i]);
        const std::string& name = info.species_names[s];
        const double mass = info.has_mass() ? info.mass[i] : 1.0;
        const std::int64_t id = info.id.empty() ? static_cast<std::int64_t>(i + 1) : info.id[i];
        auto c = [&](const std::vector<double>& v, std::size_t a) { return a < d ? v[a] : 0.0; };
        const double vx = velocities ? block.velocity[k] : 0.0, vy = velocities && d > 1 ? block.velocity[k + 1] : 0.0,
                     vz = velocities && d > 2 ? block.velocity[k + 2] : 0.0;
        int n = 0;
        if (format == ExportFormat::lammps_dump) {
          n = std::snprintf(buffer, sizeof buffer, "%lld %zu %s %.17g %.17g %.17g %.17g %d %d %d",
                            static_cast<long long>(id), s + 1, name.c_str(), mass, c(x, 0), c(x, 1), c(x, 2), image[0],
                            d > 1 ? image[1] : 0, d > 2 ? image[2] : 0);
        } else {
          n = std::snprintf(buffer, sizeof buffer, "%s %.17g %.17g %.17g", name.c_str(), c(x, 0), c(x, 1), c(x, 2));
        }
        if (n < 0 || static_cast<std::size_t>(n) >= sizeof buffer)
          throw FormatError(where + ": species name '" + name + "' is too long to export");
        put(buffer);
        if (velocities) std::snprintf(buffer, sizeof buffer, " %.17g %.17g %.17g", vx, vy, vz), put(buffer);
        if (format == ExportFormat::extxyz) std::snprintf(buffer, sizeof buffer, " %.17g", mass), put(buffer);
        put("\n");
      }
    }
  }
  if (std::fflush(out.get()) != 0 || std::ferror(out.get()) != 0)
    throw WriteError(output.string() + ": cannot write: " + std::strerror(errno));
  std::FILE* f = out.release();
  if (std::fclose(f) != 0) throw WriteError(output.string() + ": cannot close: " + std::strerror(errno));
  return summary;
}

}  // namespace granfd
