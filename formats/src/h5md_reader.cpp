// Reads H5MD 1.0 and 1.1 files as written in the wild (docs/file-format.md, "Reading").
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <type_traits>

#include "granfd/core/error.hpp"
#include "granfd_schema.hpp"
#include "hdf5.hpp"
#include "readers.hpp"

namespace granfd::detail {

namespace {

// A time-dependent H5MD element: value [T][…] with step (array, or scalar interval + offset).
struct Element {
  std::string path;  // "/particles/all/position"
  hdf5::Handle value;
  std::vector<hsize_t> shape;
  std::vector<std::int64_t> step;
  std::vector<double> time;
};

std::vector<std::int64_t> read_steps(hid_t group, std::size_t n, const std::string& where) {
  auto ds = hdf5::open_dataset(group, "step", where);
  const auto shape = hdf5::shape(ds.id());
  if (shape.empty()) {  // fixed interval: step_i = offset + i · step
    const auto interval = hdf5::read_all<std::int64_t>(ds.id(), where + "/step").at(0);
    std::int64_t offset = 0;
    if (hdf5::has_attribute(ds.id(), "offset"))
      offset = hdf5::read_int_attribute(ds.id(), "offset", where + "/step").at(0);
    std::vector<std::int64_t> steps(n);
    for (std::size_t i = 0; i < n; ++i) steps[i] = offset + static_cast<std::int64_t>(i) * interval;
    return steps;
  }
  return hdf5::read_all<std::int64_t>(ds.id(), where + "/step");
}

std::vector<double> read_times(hid_t group, std::size_t n, const std::string& where) {
  if (!hdf5::is_dataset(group, "time")) return {};
  auto ds = hdf5::open_dataset(group, "time", where);
  const auto shape = hdf5::shape(ds.id());
  if (shape.empty()) {
    const double interval = hdf5::read_all<double>(ds.id(), where + "/time").at(0);
    double offset = 0.0;
    if (hdf5::has_attribute(ds.id(), "offset"))
      offset = hdf5::read_double_attribute(ds.id(), "offset", where + "/time").at(0);
    std::vector<double> times(n);
    for (std::size_t i = 0; i < n; ++i) times[i] = offset + static_cast<double>(i) * interval;
    return times;
  }
  return hdf5::read_all<double>(ds.id(), where + "/time");
}

class H5mdReader final : public TrajectoryReader {
 public:
  H5mdReader(const std::filesystem::path& path, const ReaderOptions& options);

 private:
  void read_frames(std::size_t first, std::size_t count, FieldSet fields, FrameBlock& out) override {
    read_frames(first, count, fields, 0, m_info.n_particles, out);
  }
  void read_frames(std::size_t first, std::size_t count, FieldSet fields, std::size_t first_particle,
                   std::size_t n_particles, FrameBlock& out) override;
  [[nodiscard]] std::size_t preferred_block_frames() const override;
  void read_h5md_header(hid_t file);  // /h5md: that it is H5MD, its version, creator and author
  /// The particle group to read (the options', the only one, or "all"); its path.
  std::string choose_particle_group(hid_t file, const ReaderOptions& options);
  /// The per-frame fields of the group: frames are those of position (else velocity); a field
  /// sampled at other steps is left out with a warning; a granfd run's interrupted write is cut
  /// to the frames complete in every dataset.
  void open_frame_fields(hid_t file, const std::string& base);
  Element open_element(hid_t file, const std::string& path, bool required_value);
  void read_box(hid_t file, const std::string& group);
  void read_fixed_particle_data(hid_t file, const std::string& group);
  void detect_unwrapped_positions();

  std::string m_where;
  hdf5::Handle m_file;
  hdf5::Handle m_position, m_image, m_velocity, m_weight;
  std::vector<double> m_edges;  // [T][d] when the box varies, else [d]
  std::size_t m_frames_in_value = 0;
};

Element H5mdReader::open_element(hid_t file, const std::string& path, bool required_value) {
  Element e;
  e.path = path;
  const std::string where = m_where + ": " + path;
  if (!hdf5::is_dataset(file, path + "/value")) {
    if (required_value) throw FormatError(m_where + ": " + path + "/value is missing");
    return e;
  }
  hdf5::Handle dapl = hdf5::checked(H5Pcreate(H5P_DATASET_ACCESS), where, "property list");
  // No chunk cache: blocks of whole chunks (preferred_block_frames) are then read straight into
  // the caller's buffer instead of through the cache and a copy.
  H5Pset_chunk_cache(dapl.id(), 0, 0, 1.0);
  e.value = hdf5::checked(H5Dopen2(file, (path + "/value").c_str(), dapl.id()), where, "cannot open value");
  hdf5::require_available_filters(e.value.id(), m_where + ": " + path + "/value");
  hdf5::require_stored(e.value.id(), m_where + ": " + path + "/value");
  e.shape = hdf5::shape(e.value.id());
  const H5T_class_t cls = hdf5::type_class(e.value.id());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) throw FormatError(m_where + ": " + path + "/value is not numeric");
  if (e.shape.empty()) throw FormatError(m_where + ": " + path + "/value is a scalar, expected [frames][…]");
  auto group = hdf5::open_group(file, path, m_where);
  if (!hdf5::is_dataset(group.id(), "step")) throw FormatError(m_where + ": " + path + "/step is missing");
  e.step = read_steps(group.id(), e.shape[0], where);
  e.time = read_times(group.id(), e.step.size(), where);
  return e;
}

H5mdReader::H5mdReader(const std::filesystem::path& path, const ReaderOptions& options) : m_where(path.string()) {
  m_info.path = path;
  m_info.format = "H5MD";
  m_file = hdf5::open_file(path);
  const hid_t f = m_file.id();
  read_h5md_header(f);
  const std::string base = choose_particle_group(f, options);
  open_frame_fields(f, base);
  read_box(f, base);
  read_fixed_particle_data(f, base);
  if (m_info.fields.contains(Field::image) && !m_info.fields.contains(Field::position))
    m_info.fields = m_info.fields & (Field::velocity | Field::malliavin_weight);
  if (!m_info.box.any_periodic())
    m_info.positions = PositionConvention::open;
  else if (m_info.creator != "granfd")
    detect_unwrapped_positions();  // our writer refuses unwrapped positions
  read_granfd_part(f, m_where, m_info);
  apply_options(m_info, options);
}

void H5mdReader::read_h5md_header(hid_t f) {
  if (!hdf5::is_group(f, "/h5md")) {
    auto root = hdf5::open_group(f, "/", m_where);
    auto names = hdf5::members(root.id());
    std::string listing;
    for (std::size_t i = 0; i < names.size() && i < 4; ++i) listing += (i ? ", /" : "/") + names[i];
    throw FormatError(m_where + ": HDF5 file but not H5MD (no /h5md group" +
                      (listing.empty() ? std::string(")") : "; it holds " + listing + ")"));
  }
  auto h5md = hdf5::open_group(f, "/h5md", m_where);
  if (hdf5::has_attribute(h5md.id(), "version")) {
    const auto v = hdf5::read_int_attribute(h5md.id(), "version", m_where + ": /h5md");
    if (v.size() != 2)
      throw FormatError(m_where + ": /h5md version has " + std::to_string(v.size()) + " entries, expected 2");
    if (v[0] != 1)
      throw FormatError(m_where + ": H5MD version " + std::to_string(v[0]) + "." + std::to_string(v[1]) +
                        " is not supported (1.0 and 1.1 are)");
    m_info.format_version = std::to_string(v[0]) + "." + std::to_string(v[1]);
  } else {
    m_info.warnings.push_back(m_where + ": /h5md has no version attribute; read as H5MD 1.1");
    m_info.format_version = "1.1";
  }
  auto read_name = [&](const char* group, const char* attr, std::string& out) {
    if (!hdf5::is_group(f, group)) return;
    auto g = hdf5::open_group(f, group, m_where);
    if (hdf5::has_attribute(g.id(), attr)) out = hdf5::read_string_attribute(g.id(), attr, m_where + ": " + group);
  };
  read_name("/h5md/creator", "name", m_info.creator);
  read_name("/h5md/creator", "version", m_info.creator_version);
  read_name("/h5md/author", "name", m_info.author);
}

std::string H5mdReader::choose_particle_group(hid_t f, const ReaderOptions& options) {
  // Particle groups: the members of /particles that hold a box or a time-dependent element.
  if (!hdf5::is_group(f, "/particles")) throw FormatError(m_where + ": /particles is missing (no particle group)");
  auto particles = hdf5::open_group(f, "/particles", m_where);
  for (const auto& name : hdf5::members(particles.id())) {
    const std::string p = "/particles/" + name;
    if (hdf5::is_group(f, p) &&
        (hdf5::is_group(f, p + "/box") || hdf5::is_group(f, p + "/position") || hdf5::is_group(f, p + "/velocity")))
      m_info.particle_groups.push_back(name);
  }
  if (m_info.particle_groups.empty()) throw FormatError(m_where + ": /particles holds no particle group");
  std::string group;
  if (!options.particle_group.empty()) {
    if (std::find(m_info.particle_groups.begin(), m_info.particle_groups.end(), options.particle_group) ==
        m_info.particle_groups.end())
      throw InputError(m_where + ": particle group '" + options.particle_group + "' does not exist");
    group = options.particle_group;
  } else if (m_info.particle_groups.size() == 1) {
    group = m_info.particle_groups.front();
  } else if (std::find(m_info.particle_groups.begin(), m_info.particle_groups.end(), "all") !=
             m_info.particle_groups.end()) {
    group = "all";
  } else {
    throw InputError(m_where + ": several particle groups and none named 'all'; choose one with " +
                     option_name("group"));
  }
  m_info.particle_group = "/particles/" + group;
  return m_info.particle_group;
}

void H5mdReader::open_frame_fields(hid_t f, const std::string& base) {
  // Per-frame fields. Frames are those of position (else velocity); a field sampled at other
  // steps is left out with a warning.
  const bool has_position_group = hdf5::is_group(f, base + "/position");
  Element position = open_element(f, base + "/position", has_position_group);
  Element image = hdf5::is_group(f, base + "/image") ? open_element(f, base + "/image", true) : Element{};
  Element velocity = hdf5::is_group(f, base + "/velocity") ? open_element(f, base + "/velocity", true) : Element{};
  Element weight = hdf5::is_group(f, base + "/granfd_malliavin_weight")
                       ? open_element(f, base + "/granfd_malliavin_weight", true)
                       : Element{};
  Element* lead = position.value.valid() ? &position : (velocity.value.valid() ? &velocity : nullptr);
  if (lead == nullptr)
    throw FormatError(m_where + ": " + base + "/position/value is missing (and there is no velocity)");
  if (lead->shape.size() != 3)
    throw FormatError(m_where + ": " + lead->path + "/value has rank " + std::to_string(lead->shape.size()) +
                      ", expected [frames][particles][dimension]");
  m_frames_in_value = lead->shape[0];
  std::size_t frames = lead->step.size();
  if (m_info.creator == "granfd") {
    // A granfd run killed in the middle of writing a block may leave some of the block's
    // datasets extended and others not (HDF5 orders metadata writes within a dataset, not
    // across datasets). The frames complete in every dataset are the common prefix.
    std::size_t complete = std::min(frames, m_frames_in_value);
    if (!lead->time.empty()) complete = std::min(complete, lead->time.size());
    for (const Element* e : {&position, &image, &velocity, &weight})
      if (e->value.valid() && !e->shape.empty())
        complete = std::min(complete, std::min<std::size_t>(e->shape[0], e->step.size()));
    if (complete < std::max(frames, m_frames_in_value))
      m_info.warnings.push_back(m_where + ": " + std::to_string(std::max(frames, m_frames_in_value) - complete) +
                                " frames of an interrupted write are incomplete and not read");
    frames = complete;
    lead->step.resize(frames);
    if (!lead->time.empty()) lead->time.resize(frames);
  } else if (frames != m_frames_in_value) {
    throw FormatError(m_where + ": " + lead->path + "/value has " + std::to_string(m_frames_in_value) +
                      " frames but step has " + std::to_string(frames));
  }
  if (!lead->time.empty() && lead->time.size() != frames)
    throw FormatError(m_where + ": " + lead->path + "/time has " + std::to_string(lead->time.size()) +
                      " entries but step has " + std::to_string(frames));
  m_info.n_frames = frames;
  m_info.n_particles = lead->shape[1];
  m_info.dimension = static_cast<int>(lead->shape[2]);
  m_info.step = lead->step;
  m_info.time = lead->time;
  if (m_info.dimension < 1 || m_info.dimension > 3)
    throw FormatError(m_where + ": " + lead->path + "/value has dimension " + std::to_string(m_info.dimension));

  auto adopt = [&](Element& e, Field field, hdf5::Handle& into) {
    if (!e.value.valid()) return;
    if (e.shape.size() != 3 || e.shape[1] != m_info.n_particles || e.shape[2] != lead->shape[2])
      throw FormatError(m_where + ": " + e.path + "/value has a shape that differs from " + lead->path + "/value");
    const bool same_steps =
        e.step.size() >= frames && e.shape[0] >= frames &&
        std::equal(lead->step.begin(), lead->step.begin() + static_cast<std::ptrdiff_t>(frames), e.step.begin());
    if (!same_steps) {
      if (e.step.size() != e.shape[0] && m_info.creator != "granfd")
        throw FormatError(m_where + ": " + e.path + "/value has " + std::to_string(e.shape[0]) +
                          " frames but step has " + std::to_string(e.step.size()));
      m_info.warnings.push_back(m_where + ": " + e.path + " is sampled at other steps than " + lead->path +
                                "; it is not read");
      return;
    }
    into = std::move(e.value);
    m_info.fields |= field;
  };
  if (position.value.valid()) {
    m_position = std::move(position.value);
    m_info.fields |= Field::position;
  }
  adopt(image, Field::image, m_image);
  if (lead == &velocity) {
    m_velocity = std::move(velocity.value);
    m_info.fields |= Field::velocity;
  } else {
    adopt(velocity, Field::velocity, m_velocity);
  }

  adopt(weight, Field::malliavin_weight, m_weight);
}

void H5mdReader::read_box(hid_t file, const std::string& group) {
  const std::string box_path = group + "/box";
  const int d = m_info.dimension;
  m_info.box.dimension = d;
  m_info.box.periodic.assign(static_cast<std::size_t>(d), false);
  if (!hdf5::is_group(file, box_path)) {
    m_info.warnings.push_back(m_where + ": " + box_path + " is missing; the box is taken as open");
    return;
  }
  auto box = hdf5::open_group(file, box_path, m_where);
  const std::string where = m_where + ": " + box_path;
  int stored_dimension = d;
  if (hdf5::has_attribute(box.id(), "dimension"))
    stored_dimension = static_cast<int>(hdf5::read_int_attribute(box.id(), "dimension", where).at(0));
  if (stored_dimension != d)
    m_info.warnings.push_back(where + ": dimension " + std::to_string(stored_dimension) + " but position/value has " +
                              std::to_string(d) + " components; d = " + std::to_string(d) + " is used");
  std::vector<std::string> boundary;
  if (hdf5::has_attribute(box.id(), "boundary")) boundary = hdf5::read_strings_attribute(box.id(), "boundary", where);
  bool any_periodic = false;
  for (int a = 0; a < d; ++a) {
    const std::string b = a < static_cast<int>(boundary.size()) ? boundary[static_cast<std::size_t>(a)] : "none";
    if (b != "periodic" && b != "none")
      throw FormatError(where + ": boundary '" + b + "' is neither periodic nor none");
    m_info.box.periodic[static_cast<std::size_t>(a)] = b == "periodic";
    any_periodic = any_periodic || b == "periodic";
  }
  if (!hdf5::exists(box.id(), "edges")) {
    if (any_periodic) throw FormatError(where + "/edges is missing for a periodic box");
    return;
  }
  // edges: [D] or [D][D] fixed, or {step, time, value [T][D] or [T][D][D]} time-dependent.
  std::vector<double> raw;
  std::vector<hsize_t> shape;
  std::size_t rows = 1;
  std::string edges_where = where + "/edges";
  if (hdf5::is_dataset(box.id(), "edges")) {
    auto ds = hdf5::open_dataset(box.id(), "edges", where);
    shape = hdf5::shape(ds.id());
    raw = hdf5::read_all<double>(ds.id(), edges_where);
  } else {
    auto g = hdf5::open_group(box.id(), "edges", where);
    auto ds = hdf5::open_dataset(g.id(), "value", edges_where);
    edges_where += "/value";
    auto full_shape = hdf5::shape(ds.id());
    if (full_shape.empty()) throw FormatError(edges_where + " is a scalar");
    rows = full_shape[0];
    shape.assign(full_shape.begin() + 1, full_shape.end());
    raw = hdf5::read_all<double>(ds.id(), edges_where);
    const auto steps = read_steps(g.id(), rows, edges_where);
    if (rows != m_info.n_frames && rows < m_frames_in_value) {
      if (steps.size() < m_info.n_frames || !std::equal(m_info.step.begin(), m_info.step.end(), steps.begin()))
        throw FormatError(edges_where + " has " + std::to_string(rows) + " frames but positions have " +
                          std::to_string(m_info.n_frames));
    }
  }
  const std::size_t D = shape.empty() ? 1 : shape[0];
  const bool matrix = shape.size() == 2;
  if (shape.size() > 2 || (matrix && shape[1] != shape[0]))
    throw FormatError(edges_where + " has an unsupported shape");
  if (D < static_cast<std::size_t>(d))
    throw FormatError(edges_where + " has " + std::to_string(D) + " edges for d = " + std::to_string(d));
  const std::size_t per_row = matrix ? D * D : D;
  if (rows == 0 || raw.size() < rows * per_row) {
    // A time-dependent box with no row: a run stopped before its first frame (there is nothing
    // to measure, and the box is not known), or a damaged file.
    if (m_info.n_frames > 0 || rows > 0) throw FormatError(edges_where + " holds fewer rows than the frames");
    m_info.warnings.push_back(edges_where + " holds no row: the box is not known (the file holds no frame)");
    return;
  }
  std::vector<double> edges(rows * static_cast<std::size_t>(d));
  for (std::size_t r = 0; r < rows; ++r) {
    const double* row = raw.data() + r * per_row;
    if (matrix) {
      for (std::size_t i = 0; i < D; ++i)
        for (std::size_t j = 0; j < D; ++j)
          if (i != j && row[i * D + j] != 0.0)
            throw FormatError(edges_where + " is triclinic (off-diagonal element [" + std::to_string(i) + "][" +
                              std::to_string(j) + "] = " + number_text(row[i * D + j]) +
                              "); only orthorhombic boxes are supported");
    }
    for (int a = 0; a < d; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const double l = matrix ? row[ua * D + ua] : row[ua];
      if (m_info.box.periodic[ua] && (!std::isfinite(l) || l <= 0.0))
        throw FormatError(edges_where + " has edge " + number_text(l) + " on periodic axis " + std::to_string(a));
      edges[r * static_cast<std::size_t>(d) + ua] = l;
    }
  }
  m_info.box.edges.assign(edges.begin(), edges.begin() + d);
  m_info.box_varies = false;
  for (std::size_t r = 1; r < rows && r < m_info.n_frames; ++r)
    if (!std::equal(m_info.box.edges.begin(), m_info.box.edges.end(),
                    edges.begin() + static_cast<std::ptrdiff_t>(r) * d))
      m_info.box_varies = true;
  m_edges = m_info.box_varies ? std::move(edges) : m_info.box.edges;
}

void H5mdReader::read_fixed_particle_data(hid_t file, const std::string& group) {
  const std::size_t N = m_info.n_particles;
  // A per-particle property: fixed dataset [N] or time-dependent element with value [T][N];
  // time-dependent ones must not change in time (checked block by block).
  auto read_property = [&](const std::string& name, auto tag) {
    using T = decltype(tag);
    const std::string path = group + "/" + name;
    const std::string where = m_where + ": " + path;
    std::vector<T> out;
    // Ids and species are integers: HDF5 would truncate floats (0.8 → 0) without a word.
    auto require_integers = [&](hid_t ds, const std::string& at) {
      if (std::is_integral_v<T> && hdf5::type_class(ds) != H5T_INTEGER)
        throw FormatError(at + " is not integer-valued (an id or species index must be an integer)");
    };
    if (hdf5::is_dataset(file, path)) {
      auto ds = hdf5::open_dataset(file, path, m_where);
      require_integers(ds.id(), where);
      out = hdf5::read_all<T>(ds.id(), where);
      if (out.size() != N)
        throw FormatError(where + " has " + std::to_string(out.size()) + " entries for N = " + std::to_string(N));
    } else if (hdf5::is_group(file, path)) {
      auto ds = hdf5::open_dataset(file, path + "/value", m_where);
      require_integers(ds.id(), where + "/value");
      hdf5::require_stored(ds.id(), where + "/value");  // every frame is read below
      const auto shape = hdf5::shape(ds.id());
      if (shape.size() != 2 || shape[1] != N) throw FormatError(where + "/value is not [frames][N]");
      if (shape[0] == 0) throw FormatError(where + "/value has no frames");
      out.resize(N);
      hdf5::read_slab(ds.id(), {0, 0}, {1, N}, hdf5::native_type<T>(), out.data(), where + "/value");
      const std::size_t block = std::max<std::size_t>(1, (1U << 22U) / std::max<std::size_t>(N, 1));
      std::vector<T> rows;
      for (std::size_t t = 1; t < shape[0]; t += block) {
        const std::size_t n = std::min<std::size_t>(block, shape[0] - t);
        rows.resize(n * N);
        hdf5::read_slab(ds.id(), {t, 0}, {n, N}, hdf5::native_type<T>(), rows.data(), where + "/value");
        for (std::size_t r = 0; r < n; ++r)
          for (std::size_t i = 0; i < N; ++i)
            if (rows[r * N + i] != out[i])
              throw FormatError(where + " changes in time (frame " + std::to_string(t + r) + ", particle " +
                                std::to_string(i) + "); a fixed " + name + " per particle is required");
      }
    }
    return out;
  };
  const auto species = read_property("species", std::int64_t{});
  m_info.mass = read_property("mass", double{});
  m_info.id = read_property("id", std::int64_t{});

  std::vector<std::string> our_names;
  if (m_info.creator == "granfd" && hdf5::is_group(file, "/parameters/granfd")) {
    auto params = hdf5::open_group(file, "/parameters/granfd", m_where);
    if (hdf5::has_attribute(params.id(), "species_names"))
      our_names = hdf5::read_strings_attribute(params.id(), "species_names", m_where + ": /parameters/granfd");
  }
  std::vector<std::string> labels(N);
  for (std::size_t i = 0; i < N; ++i) {
    if (species.empty()) {
      labels[i] = "all";
    } else {
      const auto s = species[i];
      labels[i] = (s >= 0 && static_cast<std::size_t>(s) < our_names.size()) ? our_names[static_cast<std::size_t>(s)]
                                                                             : std::to_string(s);
    }
  }
  assign_species(m_info, labels);
  if (!our_names.empty() && species.empty())  // a dangling link or a missing dataset: not one species
    throw FormatError(m_where + ": " + group + "/species is missing or unreadable, and /parameters/granfd names " +
                      std::to_string(our_names.size()) + " species");
  if (!our_names.empty()) {
    // Keep our own species order (index = stored value), even for a species with no particle.
    m_info.species_names = our_names;
    for (std::size_t i = 0; i < N; ++i) {
      // A value past 32 bits would wrap in the cast (2^32 to species 0); the others are judged,
      // with every other content problem, by check_content.
      if (species[i] < INT32_MIN || species[i] > INT32_MAX)
        throw FormatError(m_where + ": " + group + "/species of particle " + std::to_string(i) + " is " +
                          std::to_string(species[i]) + ", outside the " + std::to_string(our_names.size()) +
                          " species /parameters/granfd names");
      m_info.species[i] = static_cast<std::int32_t>(species[i]);
    }
  }
}

void H5mdReader::detect_unwrapped_positions() {
  m_info.positions = PositionConvention::wrapped;
  if (!m_info.fields.contains(Field::position) || m_info.n_frames == 0) return;
  if (!m_info.fields.contains(Field::image)) {
    // Without images, positions that span more than an edge are not wrapped: they are continuous
    // paths (MDAnalysis and pyh5md write them so), used as they are.
    const std::size_t T = m_info.n_frames;
    const auto d = static_cast<std::size_t>(m_info.dimension);
    for (std::size_t frame : {T - 1, T / 2, std::size_t{0}}) {
      FrameBlock b = read(frame, 1, Field::position);
      const auto x = b.position_of(0);
      const auto edges = b.box_edges_of(0);
      for (std::size_t a = 0; a < d; ++a) {
        if (!m_info.box.periodic[a]) continue;
        double lo = INFINITY, hi = -INFINITY;
        for (std::size_t i = 0; i < m_info.n_particles; ++i)
          lo = std::min(lo, x[i * d + a]), hi = std::max(hi, x[i * d + a]);
        if (hi - lo > edges[a] * (1 + 1e-9) + 1e-12) {
          m_info.positions = PositionConvention::unwrapped;
          m_info.warnings.push_back(m_where + ": positions span " + number_text(lo) + " to " + number_text(hi) +
                                    " on axis " + std::to_string(a) + ", more than the edge " + number_text(edges[a]) +
                                    ", and no images are stored: they are taken as unwrapped");
          return;
        }
      }
    }
    return;
  }
  // LAMMPS' `dump_modify unwrap yes` stores unwrapped positions and the true images. In a frame
  // with non-zero images exactly one of these holds: the positions span at most L (wrapped), or
  // position − L·image does (unwrapped). Look at the last frame first: images grow with time.
  const std::size_t T = m_info.n_frames;
  for (std::size_t frame : {T - 1, T / 2, std::size_t{0}}) {
    FrameBlock b = read(frame, 1, Field::position | Field::image);
    const auto x = b.position_of(0);
    const auto n = b.image_of(0);
    const auto edges = b.box_edges_of(0);
    const auto d = static_cast<std::size_t>(m_info.dimension);
    bool any_image = false, wrapped = true, unwrapped = true;
    for (std::size_t a = 0; a < d; ++a) {
      if (!m_info.box.periodic[a]) continue;
      const double L = edges[a];
      double lo_w = INFINITY, hi_w = -INFINITY, lo_u = INFINITY, hi_u = -INFINITY;
      for (std::size_t i = 0; i < m_info.n_particles; ++i) {
        const double xi = x[i * d + a];
        const double ui = xi - L * n[i * d + a];
        any_image = any_image || n[i * d + a] != 0;
        lo_w = std::min(lo_w, xi), hi_w = std::max(hi_w, xi);
        lo_u = std::min(lo_u, ui), hi_u = std::max(hi_u, ui);
      }
      const double slack = 1e-9 * L + 1e-12;
      wrapped = wrapped && hi_w - lo_w <= L + slack;
      unwrapped = unwrapped && hi_u - lo_u <= L + slack;
    }
    if (!any_image || wrapped == unwrapped) continue;
    if (unwrapped) {
      m_info.positions = PositionConvention::unwrapped;
      m_info.warnings.push_back(m_where +
                                ": positions are already unwrapped although images are stored "
                                "(LAMMPS dump_modify unwrap yes); images are not applied again");
    }
    return;
  }
}

std::size_t H5mdReader::preferred_block_frames() const {
  const std::size_t base = TrajectoryReader::preferred_block_frames();
  const hdf5::Handle& lead = m_position.valid() ? m_position : m_velocity;
  hdf5::Handle dcpl(H5Dget_create_plist(lead.id()));
  if (!dcpl.valid() || H5Pget_layout(dcpl.id()) != H5D_CHUNKED) return base;
  std::vector<hsize_t> chunk(3);
  if (H5Pget_chunk(dcpl.id(), 3, chunk.data()) != 3 || chunk[0] == 0) return base;
  // Whole chunks only: a block that splits a chunk makes HDF5 read that chunk twice.
  const auto rows = static_cast<std::size_t>(chunk[0]);
  return rows * std::max<std::size_t>(1, (base + rows / 2) / rows);
}

void H5mdReader::read_frames(std::size_t first, std::size_t count, FieldSet fields, std::size_t first_particle,
                             std::size_t n_particles, FrameBlock& out) {
  const hsize_t N = n_particles;
  const auto d = static_cast<hsize_t>(m_info.dimension);
  const std::vector<hsize_t> start{first, first_particle, 0};
  const std::vector<hsize_t> extent{count, N, d};
  const std::size_t values = count * N * d;
  if (fields.contains(Field::position)) {
    out.position.resize(values);
    hdf5::read_slab(m_position.id(), start, extent, H5T_NATIVE_DOUBLE, out.position.data(),
                    m_where + ": " + m_info.particle_group + "/position/value");
  }
  if (fields.contains(Field::image)) {
    out.image.resize(values);
    hdf5::read_slab(m_image.id(), start, extent, H5T_NATIVE_INT32, out.image.data(),
                    m_where + ": " + m_info.particle_group + "/image/value");
  }
  if (fields.contains(Field::velocity)) {
    out.velocity.resize(values);
    hdf5::read_slab(m_velocity.id(), start, extent, H5T_NATIVE_DOUBLE, out.velocity.data(),
                    m_where + ": " + m_info.particle_group + "/velocity/value");
  }
  if (fields.contains(Field::malliavin_weight)) {
    out.malliavin_weight.resize(values);
    hdf5::read_slab(m_weight.id(), start, extent, H5T_NATIVE_DOUBLE, out.malliavin_weight.data(),
                    m_where + ": " + m_info.particle_group + "/granfd_malliavin_weight/value");
  }
  if (!m_info.box.edges.empty()) {
    out.box_edges.resize(count * d);
    for (std::size_t t = 0; t < count; ++t)
      for (std::size_t a = 0; a < d; ++a)
        out.box_edges[t * d + a] = m_info.box_varies ? m_edges[(first + t) * d + a] : m_edges[a];
  }
}

}  // namespace

std::unique_ptr<TrajectoryReader> open_h5md(const std::filesystem::path& path, const ReaderOptions& options) {
  return std::make_unique<H5mdReader>(path, options);
}

}  // namespace granfd::detail
