#include "granfd/formats/export.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>

#include "granfd/core/error.hpp"
#include "granfd/formats/unwrap.hpp"

namespace granfd {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const noexcept {
    if (f != nullptr) std::fclose(f);
  }
};

constexpr const char* element_symbols[] = {
    "X",  "H",  "He", "Li", "Be", "B",  "C",  "N",  "O",  "F",  "Ne", "Na", "Mg", "Al", "Si", "P",  "S",
    "Cl", "Ar", "K",  "Ca", "Sc", "Ti", "V",  "Cr", "Mn", "Fe", "Co", "Ni", "Cu", "Zn", "Ga", "Ge", "As",
    "Se", "Br", "Kr", "Rb", "Sr", "Y",  "Zr", "Nb", "Mo", "Tc", "Ru", "Rh", "Pd", "Ag", "Cd", "In", "Sn",
    "Sb", "Te", "I",  "Xe", "Cs", "Ba", "La", "Ce", "Pr", "Nd", "Pm", "Sm", "Eu", "Gd", "Tb", "Dy", "Ho",
    "Er", "Tm", "Yb", "Lu", "Hf", "Ta", "W",  "Re", "Os", "Ir", "Pt", "Au", "Hg", "Tl", "Pb", "Bi", "Po",
    "At", "Rn", "Fr", "Ra", "Ac", "Th", "Pa", "U",  "Np", "Pu", "Am", "Cm", "Bk", "Cf", "Es", "Fm", "Md",
    "No", "Lr", "Rf", "Db", "Sg", "Bh", "Hs", "Mt", "Ds", "Rg", "Cn", "Nh", "Fl", "Mc", "Lv", "Ts", "Og"};

// The dt for which time = step · dt holds to the last bit in every frame, if there is one: a
// dump then needs no ITEM: TIME (which MDAnalysis' reader does not parse).
std::optional<double> exact_dt(const TrajectoryInfo& info) {
  if (!info.has_time()) return std::nullopt;
  std::optional<double> dt;
  for (std::size_t t = info.n_frames; t-- > 0;)
    if (info.step[t] != 0) {
      dt = info.time[t] / static_cast<double>(info.step[t]);
      break;
    }
  if (!dt || !(*dt > 0)) return std::nullopt;
  for (std::size_t t = 0; t < info.n_frames; ++t)
    if (static_cast<double>(info.step[t]) * *dt != info.time[t]) return std::nullopt;
  return dt;
}

}  // namespace

std::vector<std::int64_t> lammps_ids(const TrajectoryInfo& info) {
  std::vector<std::int64_t> ids(info.n_particles);
  const bool own = !info.id.empty() && std::all_of(info.id.begin(), info.id.end(), [](auto id) { return id >= 1; });
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = own ? info.id[i] : static_cast<std::int64_t>(i + 1);
  return ids;
}

bool is_element_symbol(const std::string& symbol) {
  return std::any_of(std::begin(element_symbols), std::end(element_symbols),
                     [&](const char* e) { return symbol == e; });
}

ExportSummary export_trajectory(const std::filesystem::path& input, const std::filesystem::path& output,
                                ExportFormat format, const ReaderOptions& options, const ElementMap& elements) {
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
  ExportSummary summary{info.n_frames, info.n_particles, {}};
  // Extended XYZ: each species' chemical symbol (ASE refuses any other label).
  std::vector<std::string> symbol(info.n_species());
  for (const auto& [name, element] : elements) {
    if (std::find(info.species_names.begin(), info.species_names.end(), name) == info.species_names.end())
      throw InputError(option_name("element") + " " + name + "=" + element + ": " + where + " has no species '" + name +
                       "'");
    if (!is_element_symbol(element))
      throw InputError(option_name("element") + " " + name + "=" + element + ": '" + element +
                       "' is not a chemical symbol");
  }
  if (format == ExportFormat::extxyz) {
    std::string unmapped;
    for (std::size_t s = 0; s < info.n_species(); ++s) {
      const std::string& name = info.species_names[s];
      const auto it = elements.find(name);
      symbol[s] = it != elements.end() ? it->second : is_element_symbol(name) ? name : "X";
      if (it == elements.end() && !is_element_symbol(name)) unmapped += (unmapped.empty() ? "" : ", ") + name;
    }
    if (!unmapped.empty())
      summary.notes.push_back("species " + unmapped +
                              " are not chemical symbols: written as X (ASE's dummy atom), the names in the type "
                              "column; " +
                              option_name("element") + " NAME=SYMBOL chooses a symbol");
  }
  const std::optional<double> dt = format == ExportFormat::lammps_dump ? exact_dt(info) : std::nullopt;
  const bool time_items = format == ExportFormat::lammps_dump && info.has_time() && !dt;
  if (dt)
    summary.notes.push_back("time = step * dt with dt = " +
                            [&] {
                              char b[32];  // the shortest text that reads back as the same double
                              const auto end = std::to_chars(b, b + sizeof b, *dt).ptr;
                              return std::string(b, end);
                            }() +
                            " (no ITEM: TIME): give " + option_name("dt") + " with it to read the time back");
  if (time_items)
    summary.notes.push_back(
        "time is not step * dt: written as ITEM: TIME before each TIMESTEP (LAMMPS' order), which MDAnalysis' "
        "LAMMPSDUMP reader does not parse (" +
        option_name("to") + " h5md3 for MDAnalysis)");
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
  const std::vector<std::int64_t> ids = lammps_ids(info);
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
        if (time_items) std::snprintf(buffer, sizeof buffer, "ITEM: TIME\n%.17g\n", time), put(buffer);
        std::snprintf(buffer, sizeof buffer, "ITEM: TIMESTEP\n%lld\n", static_cast<long long>(info.step[frame]));
        put(buffer);
        // A 2-D box as LAMMPS writes one (dimension 2): z periodic, from −0.5 to 0.5.
        std::snprintf(buffer, sizeof buffer, "ITEM: NUMBER OF ATOMS\n%zu\nITEM: BOX BOUNDS %s %s %s\n",
                      info.n_particles, periodic[0] ? "pp" : "ff", periodic[1] ? "pp" : "ff",
                      periodic[2] || d < 3 ? "pp" : "ff");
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
                      "%zu\nLattice=\"%.17g 0 0 0 %.17g 0 0 0 %.17g\" "
                      "Properties=species:S:1:pos:R:3%s:masses:R:1:type:S:1",
                      info.n_particles, edges[0], edges[1], edges[2], velocities ? ":momenta:R:3" : "");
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
        const std::int64_t id = ids[i];
        auto c = [&](const std::vector<double>& v, std::size_t a) { return a < d ? v[a] : 0.0; };
        const double vx = velocities ? block.velocity[k] : 0.0, vy = velocities && d > 1 ? block.velocity[k + 1] : 0.0,
                     vz = velocities && d > 2 ? block.velocity[k + 2] : 0.0;
        int n = 0;
        if (format == ExportFormat::lammps_dump) {
          n = std::snprintf(buffer, sizeof buffer, "%lld %zu %s %.17g %.17g %.17g %.17g %d %d %d",
                            static_cast<long long>(id), s + 1, name.c_str(), mass, c(x, 0), c(x, 1), c(x, 2), image[0],
                            d > 1 ? image[1] : 0, d > 2 ? image[2] : 0);
        } else {
          n = std::snprintf(buffer, sizeof buffer, "%s %.17g %.17g %.17g", symbol[s].c_str(), c(x, 0), c(x, 1),
                            c(x, 2));
        }
        if (n < 0 || static_cast<std::size_t>(n) >= sizeof buffer)
          throw FormatError(where + ": species name '" + name + "' is too long to export");
        put(buffer);
        if (format == ExportFormat::lammps_dump) {
          if (velocities) std::snprintf(buffer, sizeof buffer, " %.17g %.17g %.17g", vx, vy, vz), put(buffer);
        } else {
          if (velocities)
            std::snprintf(buffer, sizeof buffer, " %.17g %.17g %.17g", mass * vx, mass * vy, mass * vz), put(buffer);
          n = std::snprintf(buffer, sizeof buffer, " %.17g %s", mass, name.c_str());
          if (n < 0 || static_cast<std::size_t>(n) >= sizeof buffer)
            throw FormatError(where + ": species name '" + name + "' is too long to export");
          put(buffer);
        }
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
