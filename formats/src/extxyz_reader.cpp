// Extended XYZ (ASE, OVITO, QUIP): per frame an atom count, a comment line of key=value pairs
// (Lattice, Properties, pbc, time/Time, step), then one line per atom. Velocities come from
// `vel`/`velo`/`velocities`, or from `momenta` divided by the mass (no unit conversion).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>

#include "granfd/core/error.hpp"
#include "readers.hpp"
#include "text_parsing.hpp"

namespace granfd::detail {

namespace {

struct XyzFrame {
  std::streamoff atoms_offset = 0;
  std::size_t atoms_line = 0;
  std::size_t n_atoms = 0;
  double edges[3] = {0, 0, 0};
  bool periodic[3] = {false, false, false};
  std::optional<double> time;
  std::optional<std::int64_t> step;
  std::string properties;
  bool extended = false;  // the comment line has Properties or Lattice (else plain XYZ)
};

struct Layout {
  int species = -1, mass = -1, id = -1;
  bool species_from_type = false;
  int position = -1, velocity = -1, momenta = -1;
  std::size_t count = 0;
};

// key=value pairs; values may be "double quoted" and hold spaces.
std::map<std::string, std::string> parse_comment(const std::string& line) {
  std::map<std::string, std::string> kv;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != '=' && line[i] != ' ' && line[i] != '\t') ++i;
    std::string key = line.substr(start, i - start);
    std::string value;
    if (i < line.size() && line[i] == '=') {
      ++i;
      if (i < line.size() && line[i] == '"') {
        const std::size_t end = line.find('"', i + 1);
        value = line.substr(i + 1, (end == std::string::npos ? line.size() : end) - i - 1);
        i = end == std::string::npos ? line.size() : end + 1;
      } else {
        const std::size_t s2 = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        value = line.substr(s2, i - s2);
      }
    }
    if (!key.empty()) kv[key] = value;
  }
  return kv;
}

Layout parse_properties(const std::string& properties, const std::string& where) {
  Layout l;
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= properties.size()) {
    const std::size_t end = properties.find(':', start);
    parts.push_back(properties.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (parts.size() % 3 != 0)
    throw FormatError(where + ": Properties=" + properties + " is not name:type:count triples");
  int column = 0;
  for (std::size_t k = 0; k < parts.size(); k += 3) {
    const std::string& name = parts[k];
    const std::string& type = parts[k + 1];
    if (type != "S" && type != "R" && type != "I" && type != "L")
      throw FormatError(where + ": Properties " + name + " has type '" + type + "' (extxyz types: S, R, I, L)");
    const std::int64_t count = parse_int(parts[k + 2], where + ": Properties " + name);
    if (count < 1 || count > 1024)
      throw FormatError(where + ": Properties " + name + " has " + std::to_string(count) +
                        " columns (at least 1, at most 1024)");
    const int n = static_cast<int>(count);
    if ((name == "species" || name == "element") && !l.species_from_type)
      l.species = column;
    else if (name == "type" && type == "S" && n == 1)  // granfd's export: the species name beside its symbol
      l.species = column, l.species_from_type = true;
    else if (name == "pos")
      l.position = column;
    else if (name == "vel" || name == "velo" || name == "velocities")
      l.velocity = column;
    else if (name == "momenta")
      l.momenta = column;
    else if (name == "masses" || name == "mass")
      l.mass = column;
    else if (name == "id")
      l.id = column;
    if ((name == "pos" || name == "vel" || name == "velo" || name == "momenta") && n != 3)
      throw FormatError(where + ": Properties " + name + " has " + std::to_string(n) + " columns, expected 3");
    column += n;
  }
  l.count = static_cast<std::size_t>(column);
  if (l.position < 0) throw FormatError(where + ": Properties=" + properties + " has no pos");
  return l;
}

class ExtxyzReader final : public TrajectoryReader {
 public:
  ExtxyzReader(const std::filesystem::path& path, const ReaderOptions& options);

 private:
  void scan();
  using TrajectoryReader::read_frames;  // the particle-range read: the base's slicing default
  void read_frames(std::size_t first, std::size_t count, FieldSet fields, FrameBlock& out) override;

  std::string m_where;
  std::ifstream m_in;
  std::vector<XyzFrame> m_frames;
  Layout m_layout;
  bool m_from_momenta = false;
  std::vector<double> m_flat_z;  // per particle: the first frame's z, when d = 2 drops a flat z
};

void ExtxyzReader::scan() {
  std::string line;
  std::size_t line_number = 0;
  std::vector<std::string_view> words;
  while (read_line(m_in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = m_where + ":" + std::to_string(line_number);
    split_words(line, words);
    if (words.size() != 1)
      throw FormatError(where + ": expected the atom count of frame " + std::to_string(m_frames.size()) + ", got '" +
                        line.substr(0, 40) + "'");
    const auto n = parse_int(words[0], where);
    if (n <= 0) throw FormatError(where + ": atom count " + std::to_string(n));
    XyzFrame f;
    f.n_atoms = static_cast<std::size_t>(n);
    if (!read_line(m_in, line))
      throw FormatError(where + ": file ends before the comment line of frame " + std::to_string(m_frames.size()));
    ++line_number;
    const std::string cwhere = m_where + ":" + std::to_string(line_number);
    const auto kv = parse_comment(line);
    f.properties = kv.count("Properties") ? kv.at("Properties") : "species:S:1:pos:R:3";
    f.extended = kv.count("Properties") > 0 || kv.count("Lattice") > 0;
    if (kv.count("Lattice")) {
      split_words(kv.at("Lattice"), words);
      if (words.size() != 9)
        throw FormatError(cwhere + ": Lattice has " + std::to_string(words.size()) + " numbers, expected 9");
      double h[9];
      for (int k = 0; k < 9; ++k) h[k] = parse_double(words[static_cast<std::size_t>(k)], cwhere + ": Lattice");
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (i != j && h[3 * i + j] != 0.0)
            throw FormatError(cwhere + ": Lattice is triclinic (element " + std::to_string(3 * i + j) + " = " +
                              number_text(h[3 * i + j]) + "); only orthorhombic boxes are supported");
      for (int a = 0; a < 3; ++a) {
        if (!(h[4 * a] > 0) || !std::isfinite(h[4 * a]))
          throw FormatError(cwhere + ": Lattice edge " + std::to_string(a) + " is " + number_text(h[4 * a]) +
                            " (must be positive and finite)");
        f.edges[a] = h[4 * a];
        f.periodic[a] = true;
      }
    }
    if (kv.count("pbc")) {
      split_words(kv.at("pbc"), words);
      for (std::size_t a = 0; a < 3 && a < words.size(); ++a)
        f.periodic[a] = words[a] == "T" || words[a] == "True" || words[a] == "1";
    }
    for (const char* key : {"time", "Time"})
      if (kv.count(key)) f.time = parse_double(kv.at(key), cwhere + ": " + key);
    for (const char* key : {"step", "Step", "timestep"})
      if (kv.count(key)) f.step = parse_int(kv.at(key), cwhere + ": " + key);
    f.atoms_offset = m_in.tellg();
    f.atoms_line = line_number + 1;
    const Layout layout = parse_properties(f.properties, cwhere);
    for (std::size_t k = 0; k < f.n_atoms; ++k) {
      if (!read_line(m_in, line))
        throw FormatError(m_where + ": frame " + std::to_string(m_frames.size()) + " is cut after " +
                          std::to_string(k) + " of " + std::to_string(f.n_atoms) + " atoms");
      ++line_number;
      split_words(line, words);
      if (words.size() != layout.count)
        throw FormatError(m_where + ":" + std::to_string(line_number) + ": frame " + std::to_string(m_frames.size()) +
                          " has " + std::to_string(words.size()) + " columns where Properties names " +
                          std::to_string(layout.count) + " (wrong atom count " + std::to_string(f.n_atoms) + "?)");
    }
    if (!m_frames.empty() && f.n_atoms != m_frames.front().n_atoms)
      throw FormatError(m_where + ": frame " + std::to_string(m_frames.size()) + " has " + std::to_string(f.n_atoms) +
                        " atoms, the first frame " + std::to_string(m_frames.front().n_atoms));
    if (!m_frames.empty() && f.properties != m_frames.front().properties)
      throw FormatError(m_where + ": frame " + std::to_string(m_frames.size()) + " has Properties=" + f.properties +
                        ", the first frame " + m_frames.front().properties);
    m_frames.push_back(f);
  }
  if (m_frames.empty()) throw FormatError(m_where + ": no frame found");
}

ExtxyzReader::ExtxyzReader(const std::filesystem::path& path, const ReaderOptions& options)
    : m_where(path.string()), m_in(path, std::ios::binary) {
  m_info.path = path;
  m_info.format = "extended XYZ";  // or plain XYZ, once the frames are scanned
  if (!m_in) throw FormatError(m_where + ": cannot open for reading");
  scan();
  const XyzFrame& f0 = m_frames.front();
  if (std::none_of(m_frames.begin(), m_frames.end(), [](const XyzFrame& f) { return f.extended; }))
    m_info.format = "XYZ";
  m_layout = parse_properties(f0.properties, m_where);
  m_in.clear();
  m_in.seekg(f0.atoms_offset);
  std::string line;
  std::vector<std::string_view> words;
  std::vector<std::string> labels(f0.n_atoms, "all");
  std::vector<double> z(f0.n_atoms), masses;
  for (std::size_t k = 0; k < f0.n_atoms; ++k) {
    read_line(m_in, line);
    const std::string where = m_where + ":" + std::to_string(f0.atoms_line + k);
    split_words(line, words);
    if (m_layout.species >= 0) labels[k] = std::string(words[static_cast<std::size_t>(m_layout.species)]);
    z[k] = parse_double(words[static_cast<std::size_t>(m_layout.position + 2)], where);
    if (m_layout.mass >= 0) masses.push_back(parse_double(words[static_cast<std::size_t>(m_layout.mass)], where));
    if (m_layout.id >= 0) m_info.id.push_back(parse_int(words[static_cast<std::size_t>(m_layout.id)], where));
  }
  assign_species(m_info, labels);
  m_info.mass = masses;
  int d = options.dimension ? *options.dimension : (third_axis_is_flat(z) ? 2 : 3);
  if (d < 1 || d > 3) throw InputError(option_name("dimension") + " " + std::to_string(d) + " is outside [1, 3]");
  m_info.dimension = d;
  if (d == 2 && !options.dimension) {
    m_flat_z = z;
    m_info.warnings.push_back(flat_z_warning(m_where, z.front()));
  }
  m_info.n_particles = f0.n_atoms;
  m_info.n_frames = m_frames.size();
  m_info.box.dimension = d;
  bool any_lattice = false;
  for (int a = 0; a < d; ++a) {
    m_info.box.periodic.push_back(f0.periodic[a] && f0.edges[a] > 0.0);
    any_lattice = any_lattice || f0.edges[a] > 0.0;
  }
  if (any_lattice)
    for (int a = 0; a < d; ++a) m_info.box.edges.push_back(f0.edges[a]);
  bool all_time = true, all_step = true;
  for (std::size_t t = 0; t < m_frames.size(); ++t) {
    const auto& f = m_frames[t];
    all_time = all_time && f.time.has_value();
    all_step = all_step && f.step.has_value();
    for (int a = 0; a < d; ++a)
      if (any_lattice && f.edges[a] != m_info.box.edges[static_cast<std::size_t>(a)]) m_info.box_varies = true;
  }
  for (std::size_t t = 0; t < m_frames.size(); ++t) {
    m_info.step.push_back(all_step ? *m_frames[t].step : static_cast<std::int64_t>(t));
    if (all_time) m_info.time.push_back(*m_frames[t].time);
  }
  if (!all_step) m_info.warnings.push_back(m_where + ": no step in the comment lines; frames are numbered 0, 1, …");
  m_info.fields = Field::position;
  m_info.positions = m_info.box.any_periodic() ? PositionConvention::wrapped : PositionConvention::open;
  apply_options(m_info, options);
  if (m_layout.velocity >= 0) {
    m_info.fields |= Field::velocity;
  } else if (m_layout.momenta >= 0) {
    if (m_info.has_mass()) {
      m_info.fields |= Field::velocity;
      m_from_momenta = true;
    } else {
      m_info.warnings.push_back(m_where + ": momenta are not converted to velocities without masses (give " +
                                option_name("mass") + ")");
    }
  }
}

void ExtxyzReader::read_frames(std::size_t first, std::size_t count, FieldSet fields, FrameBlock& out) {
  const std::size_t N = m_info.n_particles;
  const auto d = static_cast<std::size_t>(m_info.dimension);
  const std::size_t stride = N * d;
  if (fields.contains(Field::position)) out.position.resize(count * stride);
  if (fields.contains(Field::velocity)) out.velocity.resize(count * stride);
  if (!m_info.box.edges.empty()) out.box_edges.resize(count * d);
  std::string line;
  std::vector<std::string_view> words;
  const int vcol = m_from_momenta ? m_layout.momenta : m_layout.velocity;
  for (std::size_t t = 0; t < count; ++t) {
    const XyzFrame& f = m_frames[first + t];
    if (!m_info.box.edges.empty())
      for (std::size_t a = 0; a < d; ++a) out.box_edges[t * d + a] = f.edges[a];
    m_in.clear();
    m_in.seekg(f.atoms_offset);
    for (std::size_t i = 0; i < N; ++i) {
      read_line(m_in, line);
      const std::string where = m_where + ":" + std::to_string(f.atoms_line + i);
      split_words(line, words);
      if (!m_flat_z.empty() && fields.contains(Field::position))
        require_flat_z(parse_double(words[static_cast<std::size_t>(m_layout.position) + 2], where), m_flat_z[i], where,
                       "particle " + std::to_string(i), first + t);
      for (std::size_t a = 0; a < d; ++a) {
        if (fields.contains(Field::position))
          out.position[t * stride + i * d + a] =
              parse_double(words[static_cast<std::size_t>(m_layout.position) + a], where);
        if (fields.contains(Field::velocity)) {
          double v = parse_double(words[static_cast<std::size_t>(vcol) + a], where);
          if (m_from_momenta) v /= m_info.mass[i];
          out.velocity[t * stride + i * d + a] = v;
        }
      }
    }
  }
}

}  // namespace

std::unique_ptr<TrajectoryReader> open_extxyz(const std::filesystem::path& path, const ReaderOptions& options) {
  return std::make_unique<ExtxyzReader>(path, options);
}

}  // namespace granfd::detail
