// LAMMPS text dumps (`dump custom` / `dump atom`): any column order, any row order, wrapped,
// unwrapped or scaled positions, optional image flags, a z column in 2-D, one frame after another.
// A first pass records where each frame starts; frames are then parsed on demand, so memory is
// bounded by the block read.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <tuple>

#include "granfd/core/error.hpp"
#include "readers.hpp"
#include "text_parsing.hpp"

namespace granfd::detail {

namespace {

struct DumpFrame {
  std::streamoff atoms_offset = 0;  // first atom line
  std::size_t atoms_line = 0;       // its line number (1-based), for messages
  std::int64_t timestep = 0;
  std::size_t n_atoms = 0;
  double lo[3] = {0, 0, 0};
  double hi[3] = {0, 0, 0};
  bool periodic[3] = {false, false, false};
  std::string columns;
  std::optional<double> time;
};

// Where each quantity sits in an ATOMS line; -1 when absent.
struct Columns {
  int id = -1, type = -1, element = -1, mass = -1;
  int position[3] = {-1, -1, -1};
  int image[3] = {-1, -1, -1};
  int velocity[3] = {-1, -1, -1};
  bool scaled = false, unwrapped = false;
  std::size_t count = 0;
};

Columns parse_columns(const std::string& header, const std::string& where) {
  std::vector<std::string_view> words;
  split_words(header, words);
  Columns c;
  c.count = words.size();
  std::map<std::string, int> at;
  for (std::size_t k = 0; k < words.size(); ++k)
    if (!at.emplace(std::string(words[k]), static_cast<int>(k)).second)
      throw FormatError(where + ": ATOMS column '" + std::string(words[k]) + "' appears twice");
  auto find = [&](const char* name) {
    auto it = at.find(name);
    return it == at.end() ? -1 : it->second;
  };
  c.id = find("id");
  c.type = find("type");
  c.element = find("element");
  c.mass = find("mass");
  const char* axes[3] = {"x", "y", "z"};
  // Prefer what needs no reconstruction: unwrapped, then wrapped, then scaled.
  for (const auto& [suffix, scaled, unwrapped] : {std::tuple{"u", false, true}, std::tuple{"", false, false},
                                                  std::tuple{"su", true, true}, std::tuple{"s", true, false}}) {
    if (find((std::string("x") + suffix).c_str()) < 0) continue;
    for (int a = 0; a < 3; ++a) c.position[a] = find((std::string(axes[a]) + suffix).c_str());
    c.scaled = scaled;
    c.unwrapped = unwrapped;
    break;
  }
  for (int a = 0; a < 3; ++a) {
    c.image[a] = find((std::string("i") + axes[a]).c_str());
    c.velocity[a] = find((std::string("v") + axes[a]).c_str());
  }
  if (c.position[0] < 0 && c.velocity[0] < 0)
    throw FormatError(where + ": ATOMS columns '" + header +
                      "' hold neither positions (x, xu, xs, xsu) nor velocities");
  return c;
}

class LammpsDumpReader final : public TrajectoryReader {
 public:
  LammpsDumpReader(const std::filesystem::path& path, const ReaderOptions& options);

 private:
  void scan();
  using TrajectoryReader::read_frames;  // the particle-range read: the base's slicing default
  void read_frames(std::size_t first, std::size_t count, FieldSet fields, FrameBlock& out) override;
  std::size_t row_of(std::int64_t id, const std::string& where) const;

  std::string m_where;
  std::ifstream m_in;
  std::vector<DumpFrame> m_frames;
  std::vector<double> m_first_mass;  // per row, as the first frame gives it (before any --mass)
  std::vector<double> m_flat_z;      // per row: the z the first frame gives, when d = 2 drops a flat z column
  std::vector<std::int64_t> m_sorted_ids;
  std::vector<std::size_t> m_dense_row;  // id → row when ids are dense
  std::int64_t m_min_id = 0;
};

LammpsDumpReader::LammpsDumpReader(const std::filesystem::path& path, const ReaderOptions& options)
    : m_where(path.string()), m_in(path, std::ios::binary) {
  m_info.path = path;
  m_info.format = "LAMMPS dump";
  m_info.creator = "LAMMPS";
  if (!m_in) throw FormatError(m_where + ": cannot open for reading");
  scan();
  const DumpFrame& f0 = m_frames.front();
  const Columns c0 = parse_columns(f0.columns, m_where);

  // Particle identity and per-particle data from the first frame.
  m_in.clear();
  m_in.seekg(f0.atoms_offset);
  std::string line;
  std::vector<std::string_view> words;
  // Grown line by line, not sized by the header: memory follows the lines that parse (a header
  // claiming 10⁷ atoms over blank lines allocated 483 MB for a 9.8 MB file before refusing).
  std::vector<std::int64_t> ids;
  std::vector<std::string> labels;
  std::vector<double> masses, z;
  for (std::size_t k = 0; k < f0.n_atoms; ++k) {
    read_line(m_in, line);
    const std::string where = m_where + ":" + std::to_string(f0.atoms_line + k);
    split_words(line, words);
    if (words.size() != c0.count)
      throw FormatError(where + ": " + std::to_string(words.size()) + " columns, the ATOMS header names " +
                        std::to_string(c0.count));
    ids.push_back(c0.id >= 0 ? parse_int(words[static_cast<std::size_t>(c0.id)], where)
                             : static_cast<std::int64_t>(k + 1));
    labels.emplace_back(c0.type >= 0      ? std::string(words[static_cast<std::size_t>(c0.type)])
                        : c0.element >= 0 ? std::string(words[static_cast<std::size_t>(c0.element)])
                                          : std::string("all"));
    if (c0.mass >= 0) masses.push_back(parse_double(words[static_cast<std::size_t>(c0.mass)], where));
    const int zc = c0.position[2] >= 0 ? c0.position[2] : -1;
    z.push_back(zc >= 0 ? parse_double(words[static_cast<std::size_t>(zc)], where) : 0.0);
  }
  if (c0.id < 0) m_info.warnings.push_back(m_where + ": no id column; rows are taken in the same order in every frame");
  std::vector<std::size_t> order(ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
  m_sorted_ids.resize(ids.size());
  for (std::size_t r = 0; r < order.size(); ++r) m_sorted_ids[r] = ids[order[r]];
  for (std::size_t r = 1; r < m_sorted_ids.size(); ++r)
    if (m_sorted_ids[r] == m_sorted_ids[r - 1])
      throw FormatError(m_where + ": atom id " + std::to_string(m_sorted_ids[r]) + " appears twice in the first frame");
  m_min_id = m_sorted_ids.front();
  // The id range in unsigned arithmetic: ids from −2⁶³ to 2⁶³−1 span 2⁶⁴ − 1 without overflow.
  const std::uint64_t span_minus_one =
      static_cast<std::uint64_t>(m_sorted_ids.back()) - static_cast<std::uint64_t>(m_min_id);
  if (span_minus_one < 4 * m_sorted_ids.size() + 16) {
    const auto span = static_cast<std::size_t>(span_minus_one) + 1;
    m_dense_row.assign(span, SIZE_MAX);
    for (std::size_t r = 0; r < m_sorted_ids.size(); ++r)
      m_dense_row[static_cast<std::size_t>(m_sorted_ids[r] - m_min_id)] = r;
  }
  std::vector<std::string> sorted_labels(ids.size());
  std::vector<double> sorted_masses(masses.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    sorted_labels[r] = labels[order[r]];
    if (!masses.empty()) sorted_masses[r] = masses[order[r]];
  }
  m_info.id = m_sorted_ids;
  m_info.mass = sorted_masses;
  m_first_mass = sorted_masses;
  assign_species(m_info, sorted_labels);

  int d = 3;
  if (options.dimension)
    d = *options.dimension;
  else if (c0.position[2] < 0 || third_axis_is_flat(z))
    d = 2;
  if (d < 1 || d > 3) throw InputError(option_name("dimension") + " " + std::to_string(d) + " is outside [1, 3]");
  m_info.dimension = d;
  // A z column dropped as flat from the first frame is held to it in every frame read.
  if (d == 2 && !options.dimension && c0.position[2] >= 0) {
    m_flat_z.resize(order.size());
    for (std::size_t r = 0; r < order.size(); ++r) m_flat_z[r] = z[order[r]];
    m_info.warnings.push_back(flat_z_warning(m_where, z.front()));
  }
  m_info.n_particles = f0.n_atoms;
  m_info.n_frames = m_frames.size();
  m_info.box.dimension = d;
  for (int a = 0; a < d; ++a) {
    m_info.box.edges.push_back(f0.hi[a] - f0.lo[a]);
    m_info.box.periodic.push_back(f0.periodic[a]);
  }
  bool all_time = true;
  for (const auto& f : m_frames) {
    m_info.step.push_back(f.timestep);
    all_time = all_time && f.time.has_value();
    for (int a = 0; a < d; ++a)
      if (f.hi[a] - f.lo[a] != m_info.box.edges[static_cast<std::size_t>(a)]) m_info.box_varies = true;
  }
  if (all_time) {
    for (const auto& f : m_frames) m_info.time.push_back(*f.time);
  } else {
    const auto timed =
        std::count_if(m_frames.begin(), m_frames.end(), [](const DumpFrame& f) { return f.time.has_value(); });
    if (timed > 0)
      m_info.warnings.push_back(m_where + ": ITEM: TIME in " + std::to_string(timed) + " of " +
                                std::to_string(m_frames.size()) + " frames: the time is not read (give " +
                                option_name("dt") + ")");
  }

  // Fields present in every frame.
  bool position = true, image = true, velocity = true, unwrapped = true, wrapped = true;
  for (const auto& f : m_frames) {
    if (f.columns == f0.columns && &f != &f0) continue;
    const Columns c = parse_columns(f.columns, m_where);
    for (int a = 0; a < d; ++a) {
      position = position && c.position[a] >= 0;
      image = image && c.image[a] >= 0;
      velocity = velocity && c.velocity[a] >= 0;
    }
    unwrapped = unwrapped && c.unwrapped;
    wrapped = wrapped && !c.unwrapped;
  }
  if (position) m_info.fields |= Field::position;
  if (position && image) m_info.fields |= Field::image;
  if (velocity) m_info.fields |= Field::velocity;
  if (position && !unwrapped && !wrapped)
    throw FormatError(m_where + ": frames mix wrapped and unwrapped position columns");
  m_info.positions = !m_info.box.any_periodic() ? PositionConvention::open
                     : unwrapped                ? PositionConvention::unwrapped
                                                : PositionConvention::wrapped;
  apply_options(m_info, options);
}

void LammpsDumpReader::scan() {
  std::string line;
  std::size_t line_number = 0;
  auto next = [&](const char* expecting) -> std::string& {
    if (!read_line(m_in, line))
      throw FormatError(m_where + ":" + std::to_string(line_number) + ": file ends where " + expecting +
                        " was expected");
    ++line_number;
    return line;
  };
  std::vector<std::string_view> words;
  DumpFrame frame;
  bool in_frame = false;
  // LAMMPS writes ITEM: TIME (dump_modify time yes) before ITEM: TIMESTEP (dump_custom.cpp);
  // other writers put it after. Before a TIMESTEP it waits for the frame that TIMESTEP opens.
  std::optional<double> pending_time;
  while (true) {
    if (!read_line(m_in, line)) break;
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = m_where + ":" + std::to_string(line_number);
    if (line.rfind("ITEM:", 0) != 0)
      throw FormatError(where + ": expected an ITEM: line, got '" + line.substr(0, 40) + "'");
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      if (in_frame)
        throw FormatError(where + ": frame at timestep " + std::to_string(frame.timestep) + " has no ATOMS section");
      frame = DumpFrame{};
      frame.time = pending_time;
      pending_time.reset();
      in_frame = true;
      // The value line is read first, so that the message names its line, not the ITEM line
      // (the order in which a call's arguments are evaluated is unspecified).
      const std::string& value = next("a timestep");
      frame.timestep = parse_int(value, m_where + ":" + std::to_string(line_number));
    } else if (line.rfind("ITEM: TIME", 0) == 0) {
      const std::string& value = next("a time");
      const double t = parse_double(value, m_where + ":" + std::to_string(line_number));
      std::optional<double>& slot = in_frame ? frame.time : pending_time;
      if (slot) throw FormatError(where + ": a second ITEM: TIME for one frame");
      slot = t;
    } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      const std::string& value = next("an atom count");
      const auto n = parse_int(value, m_where + ":" + std::to_string(line_number));
      if (n <= 0)
        throw FormatError(m_where + ":" + std::to_string(line_number) + ": number of atoms " + std::to_string(n));
      frame.n_atoms = static_cast<std::size_t>(n);
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      split_words(std::string_view(line).substr(16), words);
      bool triclinic = false;
      std::vector<std::string> flags;
      for (auto w : words) {
        if (w == "xy" || w == "xz" || w == "yz")
          triclinic = true;
        else
          flags.emplace_back(w);
      }
      for (int a = 0; a < 3; ++a) {
        const std::string& bounds = next("box bounds");
        const std::string w = m_where + ":" + std::to_string(line_number);
        split_words(bounds, words);
        if (words.size() < 2) throw FormatError(w + ": box bounds line '" + bounds + "' needs lo and hi");
        frame.lo[a] = parse_double(words[0], w);
        frame.hi[a] = parse_double(words[1], w);
        if (triclinic && words.size() > 2 && parse_double(words[2], w) != 0.0)
          throw FormatError(w + ": triclinic box (tilt " + std::string(words[2]) +
                            "); only orthorhombic boxes are supported");
        if (!(frame.hi[a] > frame.lo[a])) throw FormatError(w + ": box bounds " + bounds + " have hi ≤ lo");
        // A box edge must be a usable length: finite bounds, and an edge neither infinite nor
        // below the smallest normal double (5e-324 would divide to infinity).
        const double edge = frame.hi[a] - frame.lo[a];
        if (!std::isfinite(frame.lo[a]) || !std::isfinite(frame.hi[a]) || !std::isfinite(edge) || !std::isnormal(edge))
          throw FormatError(w + ": box bounds " + bounds + " do not make a finite, positive edge");
        frame.periodic[a] = a < static_cast<int>(flags.size()) ? flags[static_cast<std::size_t>(a)] == "pp" : true;
      }
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      if (!in_frame || frame.n_atoms == 0) throw FormatError(where + ": ATOMS before TIMESTEP and NUMBER OF ATOMS");
      frame.columns = line.substr(11);
      frame.atoms_offset = m_in.tellg();
      frame.atoms_line = line_number + 1;
      for (std::size_t k = 0; k < frame.n_atoms; ++k) {
        if (!read_line(m_in, line) || line.rfind("ITEM:", 0) == 0)
          throw FormatError(m_where + ": frame " + std::to_string(m_frames.size()) + " (timestep " +
                            std::to_string(frame.timestep) + ") is cut after " + std::to_string(k) + " of " +
                            std::to_string(frame.n_atoms) + " atoms");
        ++line_number;
      }
      if (!m_frames.empty() && frame.n_atoms != m_frames.front().n_atoms)
        throw FormatError(m_where + ": frame " + std::to_string(m_frames.size()) + " (timestep " +
                          std::to_string(frame.timestep) + ") has " + std::to_string(frame.n_atoms) +
                          " atoms, the first frame " + std::to_string(m_frames.front().n_atoms) +
                          "; a fixed set of particles is required");
      m_frames.push_back(frame);
      in_frame = false;
    } else {
      // Unknown ITEM (e.g. UNITS): its one value line is skipped.
      next("a value");
    }
  }
  if (pending_time) throw FormatError(m_where + ": ITEM: TIME at the end of the file, with no frame after it");
  if (in_frame)
    throw FormatError(m_where + ": last frame (timestep " + std::to_string(frame.timestep) +
                      ") is cut before its ATOMS");
  if (m_frames.empty()) throw FormatError(m_where + ": no frame found");
}

std::size_t LammpsDumpReader::row_of(std::int64_t id, const std::string& where) const {
  if (!m_dense_row.empty()) {
    const std::uint64_t k = static_cast<std::uint64_t>(id) - static_cast<std::uint64_t>(m_min_id);
    if (id >= m_min_id && k < m_dense_row.size() && m_dense_row[static_cast<std::size_t>(k)] != SIZE_MAX)
      return m_dense_row[static_cast<std::size_t>(k)];
  } else {
    auto it = std::lower_bound(m_sorted_ids.begin(), m_sorted_ids.end(), id);
    if (it != m_sorted_ids.end() && *it == id) return static_cast<std::size_t>(it - m_sorted_ids.begin());
  }
  throw FormatError(where + ": atom id " + std::to_string(id) + " is not in the first frame");
}

void LammpsDumpReader::read_frames(std::size_t first, std::size_t count, FieldSet fields, FrameBlock& out) {
  const std::size_t N = m_info.n_particles;
  const auto d = static_cast<std::size_t>(m_info.dimension);
  const std::size_t stride = N * d;
  if (fields.contains(Field::position)) out.position.assign(count * stride, 0.0);
  if (fields.contains(Field::image)) out.image.assign(count * stride, 0);
  if (fields.contains(Field::velocity)) out.velocity.assign(count * stride, 0.0);
  out.box_edges.resize(count * d);
  std::string line;
  std::vector<std::string_view> words;
  std::vector<char> seen(N);
  for (std::size_t t = 0; t < count; ++t) {
    const DumpFrame& f = m_frames[first + t];
    const Columns c = parse_columns(f.columns, m_where);
    for (std::size_t a = 0; a < d; ++a) out.box_edges[t * d + a] = f.hi[a] - f.lo[a];
    m_in.clear();
    m_in.seekg(f.atoms_offset);
    std::fill(seen.begin(), seen.end(), 0);
    for (std::size_t k = 0; k < f.n_atoms; ++k) {
      read_line(m_in, line);
      const std::string where = m_where + ":" + std::to_string(f.atoms_line + k);
      split_words(line, words);
      if (words.size() != c.count)
        throw FormatError(where + ": " + std::to_string(words.size()) + " columns, the ATOMS header names " +
                          std::to_string(c.count));
      const std::size_t row = c.id >= 0 ? row_of(parse_int(words[static_cast<std::size_t>(c.id)], where), where) : k;
      if (seen[row])
        throw FormatError(where + ": atom id " + std::to_string(m_sorted_ids[row]) + " appears twice in one frame");
      seen[row] = 1;
      if (c.mass >= 0 && !m_first_mass.empty()) {
        const double m = parse_double(words[static_cast<std::size_t>(c.mass)], where);
        if (m != m_first_mass[row])
          throw FormatError(where + ": the mass of atom id " + std::to_string(m_sorted_ids[row]) + " is " +
                            number_text(m) + " in frame " + std::to_string(first + t) + ", " +
                            number_text(m_first_mass[row]) + " in the first");
      }
      const std::size_t at = t * stride + row * d;
      if (!m_flat_z.empty() && fields.contains(Field::position))
        require_flat_z(parse_double(words[static_cast<std::size_t>(c.position[2])], where), m_flat_z[row], where,
                       "atom id " + std::to_string(m_sorted_ids[row]), first + t);
      for (std::size_t a = 0; a < d; ++a) {
        if (fields.contains(Field::position)) {
          double x = parse_double(words[static_cast<std::size_t>(c.position[a])], where);
          if (c.scaled) x = f.lo[a] + x * (f.hi[a] - f.lo[a]);
          out.position[at + a] = x;
        }
        if (fields.contains(Field::image)) {
          const std::int64_t n = parse_int(words[static_cast<std::size_t>(c.image[a])], where);
          if (n < INT32_MIN || n > INT32_MAX)
            throw FormatError(where + ": image flag " + std::to_string(n) + " is outside the 32-bit range LAMMPS uses");
          out.image[at + a] = static_cast<std::int32_t>(n);
        }
        if (fields.contains(Field::velocity))
          out.velocity[at + a] = parse_double(words[static_cast<std::size_t>(c.velocity[a])], where);
      }
    }
  }
}

}  // namespace

std::string flat_z_warning(const std::string& where, double z0) {
  return where + ": the z column is flat (" + number_text(z0) +
         " in the first frame): analysed as d = 2 (every frame read is checked; " + option_name("dimension") +
         " 3 keeps it)";
}

void require_flat_z(double z, double first, const std::string& where, const std::string& who, std::size_t frame) {
  if (z != first)
    throw FormatError(where + ": z of " + who + " is " + number_text(z) + " in frame " + std::to_string(frame) + ", " +
                      number_text(first) + " in the first: z is not flat; give " + option_name("dimension") + " 3");
}

bool third_axis_is_flat(const std::vector<double>& z) {
  if (z.empty()) return true;
  const auto [lo, hi] = std::minmax_element(z.begin(), z.end());
  return *lo == *hi;
}

std::unique_ptr<TrajectoryReader> open_lammps_dump(const std::filesystem::path& path, const ReaderOptions& options) {
  return std::make_unique<LammpsDumpReader>(path, options);
}

}  // namespace granfd::detail
