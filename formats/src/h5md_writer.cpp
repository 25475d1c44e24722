#include "granfd/formats/h5md_writer.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "granfd/core/digest.hpp"
#include "granfd/core/error.hpp"
#include "granfd/formats/schema.hpp"
#include "granfd/formats/units.hpp"
#include "granfd/version.hpp"
#include "granfd_schema.hpp"
#include "hdf5.hpp"

namespace granfd {

namespace {

// One time-dependent H5MD element: /…/<name>/{step,time,value}, buffered for a block of rows.
struct Series {
  hdf5::Handle group, step, time, value;
  std::vector<hsize_t> inner;  // shape of one row of value
  std::size_t row_size = 1;
  void release() noexcept { group.release(), step.release(), time.release(), value.release(); }
};

constexpr std::size_t target_chunk_bytes = 4U << 20U;

std::string host_name() {
  char buffer[256] = {};
  if (gethostname(buffer, sizeof buffer - 1) != 0) return "unknown";
  return buffer;
}

}  // namespace

struct H5mdWriter::Impl {
  std::string where;
  H5mdWriterConfig config;
  hdf5::Handle file;
  hdf5::Handle step_ds, time_ds;  // shared by every per-frame field (hard links)
  hdf5::Handle position_ds, image_ds, velocity_ds, weight_ds;
  hdf5::Handle edges_ds;  // box edges as a time-dependent element, one row per frame
  std::vector<Series> observables;
  std::vector<std::vector<std::int64_t>> obs_step;
  std::vector<std::vector<double>> obs_time, obs_value;
  hdf5::Handle drag_sign, drag_step_on, drag_time_on, drag_step_off, drag_time_off;
  hdf5::Handle kick_step, kick_time, kick_amplitude, kick_mode, kick_sign;
  hdf5::Handle complete;  // int8 rows: none while the run goes on, one when it closed normally
  bool failed = false;    // a write failed: the file is abandoned (guarded)
  void abandon() noexcept {
    failed = true;
    for (auto* h : {&step_ds, &time_ds, &position_ds, &image_ds, &velocity_ds, &weight_ds, &edges_ds, &drag_sign,
                    &drag_step_on, &drag_time_on, &drag_step_off, &drag_time_off, &kick_step, &kick_time,
                    &kick_amplitude, &kick_mode, &kick_sign, &complete, &file})
      h->release();
    for (auto& o : observables) o.release();
  }
  std::size_t drag_segments = 0;
  bool drag_is_on = false;
  std::size_t block = 1;
  std::size_t stride = 0;
  std::size_t buffered = 0;
  std::size_t written = 0;
  std::vector<std::int64_t> step_buf;
  std::vector<double> time_buf, position_buf, velocity_buf, weight_buf, edges_buf;
  std::vector<std::int32_t> image_buf;
  bool closed = false;

  void write_block();
  void write_observables();
};

static void validate_config(const H5mdWriterConfig& c, const std::string& where) {
  if (c.dimension < 1 || c.dimension > 3)
    throw InputError(where + ": dimension " + std::to_string(c.dimension) + " is outside [1, 3]");
  if (c.n_particles == 0) throw InputError(where + ": no particles to write");
  if (!c.periodic.empty() && c.periodic.size() != static_cast<std::size_t>(c.dimension))
    throw InputError(where + ": box has " + std::to_string(c.periodic.size()) +
                     " boundaries for d = " + std::to_string(c.dimension));
  const bool any_periodic =
      c.periodic.empty() || std::find(c.periodic.begin(), c.periodic.end(), true) != c.periodic.end();
  if (any_periodic && c.box_edges.size() != static_cast<std::size_t>(c.dimension))
    throw InputError(where + ": box has " + std::to_string(c.box_edges.size()) +
                     " edges for d = " + std::to_string(c.dimension));
  for (std::size_t a = 0; a < c.box_edges.size(); ++a)
    if ((c.periodic.empty() || c.periodic[a]) && (!(c.box_edges[a] > 0.0) || !std::isfinite(c.box_edges[a])))
      throw InputError(where + ": box edge " + number_text(c.box_edges[a]) + " is not positive");
  if (c.species.size() != c.n_particles || c.mass.size() != c.n_particles)
    throw InputError(where + ": species and mass need one entry per particle");
  for (auto s : c.species)
    if (s < 0 || static_cast<std::size_t>(s) >= c.species_names.size())
      throw InputError(where + ": species index " + std::to_string(s) + " has no name");
  for (double m : c.mass)
    if (!(m > 0.0) || !std::isfinite(m)) throw InputError(where + ": mass " + number_text(m) + " is not positive");
  if (!c.selection.empty()) {
    if (c.selection.size() != c.n_particles)
      throw InputError(where + ": the selection has " + std::to_string(c.selection.size()) +
                       " particles for N = " + std::to_string(c.n_particles));
    for (std::size_t k = 0; k < c.selection.size(); ++k)
      if (c.selection[k] >= c.system_particles || (k > 0 && c.selection[k] <= c.selection[k - 1]))
        throw InputError(where + ": the selection is not increasing within the " + std::to_string(c.system_particles) +
                         " particles of the system");
  }
  if (c.fields.empty()) throw InputError(where + ": no per-frame field to write");
  if (c.deflate < 0 || c.deflate > 9)
    throw InputError(where + ": deflate level " + std::to_string(c.deflate) + " is outside [0, 9]");
  if (c.fields.contains(Field::image) && !c.fields.contains(Field::position))
    throw InputError(where + ": image without position");
  if (c.drag && c.drag_force.size() != static_cast<std::size_t>(c.dimension))
    throw InputError(where + ": drag force needs d components");
}

namespace {

// /h5md: the version, author, creator (granfd and its version), the units module and the perturbation module when there
// are markers.
void write_h5md_header(H5mdWriter::Impl& w, hid_t f) {
  const auto& c = w.config;
  auto h5md = hdf5::create_group(f, "/h5md", w.where);
  hdf5::write_int_attribute(h5md.id(), "version", {1, 1}, false, w.where);
  auto author = hdf5::create_group(f, "/h5md/author", w.where);
  hdf5::write_string_attribute(author.id(), "name", c.author, w.where);
  auto creator = hdf5::create_group(f, "/h5md/creator", w.where);
  hdf5::write_string_attribute(creator.id(), "name", "granfd", w.where);
  hdf5::write_string_attribute(creator.id(), "version", code_version, w.where);
  auto units = hdf5::create_group(f, "/h5md/modules/units", w.where);
  hdf5::write_int_attribute(units.id(), "version", {1, 0}, false, w.where);
  hdf5::write_string_attribute(units.id(), "system", "reduced", w.where);
  if (c.drag || c.kicks) {
    auto pert = hdf5::create_group(f, "/h5md/modules/granfd_perturbation", w.where);
    hdf5::write_int_attribute(pert.id(), "version", {1, 0}, false, w.where);
  }
}

// /particles/all: the box, species, masses and ids, and the per-frame fields (the first owns step/time, the others
// hard-link them), the box edges sampled with the frames.
void create_particle_group(H5mdWriter::Impl& w, hid_t f) {
  const auto& c = w.config;
  const auto N = static_cast<hsize_t>(c.n_particles);
  const auto d = static_cast<hsize_t>(c.dimension);
  auto box = hdf5::create_group(f, "/particles/all/box", w.where);
  hdf5::write_int_attribute(box.id(), "dimension", {c.dimension}, true, w.where);
  std::vector<std::string> boundary(d, "periodic");
  for (std::size_t a = 0; a < c.periodic.size(); ++a) boundary[a] = c.periodic[a] ? "periodic" : "none";
  hdf5::write_strings_attribute(box.id(), "boundary", boundary, w.where);

  auto all_group = hdf5::open_group(f, "/particles/all", w.where);
  const hid_t all = all_group.id();
  hdf5::write_fixed(all, "species", H5T_NATIVE_INT32, H5T_STD_I32LE, {N}, c.species.data(), w.where);
  auto mass = hdf5::write_fixed(all, "mass", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {N}, c.mass.data(), w.where);
  hdf5::write_unit(mass.id(), units::mass, w.where);
  std::vector<std::int64_t> ids(c.n_particles);
  for (std::size_t i = 0; i < ids.size(); ++i)
    ids[i] = static_cast<std::int64_t>(c.selection.empty() ? i : c.selection[i]);
  hdf5::write_fixed(all, "id", H5T_NATIVE_INT64, H5T_STD_I64LE, {N}, ids.data(), w.where);

  // The first field owns step/time; the others hard-link them (they are sampled together).
  std::string owner;
  auto make_field = [&](const char* name, hid_t type, hdf5::Handle& value) {
    const std::string base = std::string("/particles/all/") + name;
    value = hdf5::create_extensible(f, base + "/value", type, {N, d}, w.block, w.where, c.deflate);
    if (owner.empty()) {
      owner = base;
      w.step_ds =
          hdf5::create_extensible(f, base + "/step", H5T_STD_I64LE, {}, std::max<std::size_t>(w.block, 64), w.where);
      w.time_ds =
          hdf5::create_extensible(f, base + "/time", H5T_IEEE_F64LE, {}, std::max<std::size_t>(w.block, 64), w.where);
    } else {
      hdf5::checked(H5Lcreate_hard(f, (owner + "/step").c_str(), f, (base + "/step").c_str(), H5P_DEFAULT, H5P_DEFAULT),
                    w.where, "cannot link " + base + "/step");
      hdf5::checked(H5Lcreate_hard(f, (owner + "/time").c_str(), f, (base + "/time").c_str(), H5P_DEFAULT, H5P_DEFAULT),
                    w.where, "cannot link " + base + "/time");
    }
  };
  if (c.fields.contains(Field::position)) make_field("position", H5T_IEEE_F64LE, w.position_ds);
  if (c.fields.contains(Field::image)) make_field("image", H5T_STD_I32LE, w.image_ds);
  if (c.fields.contains(Field::velocity)) make_field("velocity", H5T_IEEE_F64LE, w.velocity_ds);
  if (c.fields.contains(Field::malliavin_weight)) {
    make_field("granfd_malliavin_weight", H5T_IEEE_F64LE, w.weight_ds);
    hdf5::write_unit(w.weight_ds.id(), "m-1 sigma-1 tau+2", w.where);  // an inverse force
  }
  // The box edges as a time-dependent element sampled with the frames, although they never
  // change, and as the d × d matrix of the box vectors (diagonal): MDAnalysis' H5MD reader (2.4)
  // reads box/edges/value[frame] as box vectors and fails on the fixed [d] dataset that H5MD
  // also allows. d² doubles a frame.
  if (!c.box_edges.empty()) {
    const std::string base = "/particles/all/box/edges";
    w.edges_ds = hdf5::create_extensible(f, base + "/value", H5T_IEEE_F64LE, {d, d}, std::max<std::size_t>(w.block, 64),
                                         w.where);
    for (const char* link : {"step", "time"})
      hdf5::checked(
          H5Lcreate_hard(f, (owner + "/" + link).c_str(), f, (base + "/" + link).c_str(), H5P_DEFAULT, H5P_DEFAULT),
          w.where, "cannot link " + base + "/" + link);
  }
}

// /observables/<name>: step, time and value, extensible.
void create_observables(H5mdWriter::Impl& w, hid_t f) {
  const auto& c = w.config;
  for (const auto& spec : c.observables) {
    Series s;
    const std::string base = "/observables/" + spec.name;
    s.row_size = spec.width;
    if (spec.width > 1) s.inner = {static_cast<hsize_t>(spec.width)};
    s.step = hdf5::create_extensible(f, base + "/step", H5T_STD_I64LE, {}, 256, w.where);
    s.time = hdf5::create_extensible(f, base + "/time", H5T_IEEE_F64LE, {}, 256, w.where);
    s.value = hdf5::create_extensible(f, base + "/value", H5T_IEEE_F64LE, s.inner, 256, w.where);
    hdf5::write_unit(s.time.id(), units::time, w.where);
    if (!spec.unit.empty()) hdf5::write_unit(s.value.id(), spec.unit.c_str(), w.where);
    w.observables.push_back(std::move(s));
  }
  w.obs_step.resize(c.observables.size());
  w.obs_time.resize(c.observables.size());
  w.obs_value.resize(c.observables.size());
}

// /parameters/granfd: the scene, seed, realization and run id, method, versions, host; the planned frames and the
// completion mark.
void write_provenance(H5mdWriter::Impl& w, hid_t f) {
  const auto& c = w.config;
  auto params = hdf5::create_group(f, "/parameters/granfd", w.where);
  hdf5::write_string_attribute(params.id(), "scene", c.scene_text, w.where);
  hdf5::write_string_attribute(params.id(), "seed", std::to_string(c.seed), w.where);
  if (c.realization) {
    const std::string scene_digest = Digest().add(c.scene_text).hex();
    hdf5::write_string_attribute(params.id(), "scene_digest", scene_digest, w.where);
    hdf5::write_string_attribute(params.id(), "realization", std::to_string(*c.realization), w.where);
    hdf5::write_string_attribute(params.id(), "run_id", run_id(scene_digest, c.seed, *c.realization), w.where);
  } else if (!c.run_id.empty()) {
    hdf5::write_string_attribute(params.id(), "run_id", c.run_id, w.where);
  }
  hdf5::write_string_attribute(params.id(), "method", c.method, w.where);
  hdf5::write_string_attribute(params.id(), "thermostat", c.thermostat, w.where);
  hdf5::write_string_attribute(params.id(), "code_version", code_version, w.where);
  hdf5::write_int_attribute(params.id(), "schema_version", {granfd_schema_version}, true, w.where);
  hdf5::write_string_attribute(params.id(), "host", host_name(), w.where);
  hdf5::write_strings_attribute(params.id(), "species_names", c.species_names, w.where);
  if (!c.imported_from.empty()) hdf5::write_string_attribute(params.id(), "imported_from", c.imported_from, w.where);
  if (c.system_dimension > 0)
    hdf5::write_int_attribute(params.id(), "system_dimension", {c.system_dimension}, true, w.where);
  if (c.planned_frames) {
    const auto planned = static_cast<std::int64_t>(*c.planned_frames);
    hdf5::write_fixed(f, "/parameters/granfd/planned_frames", H5T_NATIVE_INT64, H5T_STD_I64LE, {1}, &planned, w.where);
  }
  // Extensible, so that the SWMR writer (which cannot create objects) can mark completion at close.
  w.complete = hdf5::create_extensible(f, "/parameters/granfd/complete", H5T_STD_I8LE, {}, 1, w.where);
}

// /parameters/granfd/perturbation: the drag's tagged particles, force and segments; the kicks' amplitude, mode and
// signs.
void create_perturbation_markers(H5mdWriter::Impl& w, hid_t f) {
  const auto& c = w.config;
  const auto N = static_cast<hsize_t>(c.n_particles);
  const auto d = static_cast<hsize_t>(c.dimension);
  // The perturbation markers under /parameters, not /observables: they are sampled at their own
  // times, and MDAnalysis' H5MD reader reads every /observables/<name>/value[frame].
  if (c.drag) {
    const std::string base = "/parameters/granfd/perturbation/drag";
    const auto n_tag = static_cast<hsize_t>(c.drag_tagged.size());
    auto tagged =
        hdf5::write_fixed(f, base + "/tagged", H5T_NATIVE_INT64, H5T_STD_I64LE, {n_tag}, c.drag_tagged.data(), w.where);
    hobj_ref_t ref;
    hdf5::checked(H5Rcreate(&ref, f, "/particles/all", H5R_OBJECT, -1), w.where, "cannot reference /particles/all");
    hdf5::Handle ref_space = hdf5::checked(H5Screate(H5S_SCALAR), w.where, "dataspace");
    hdf5::Handle ref_attr = hdf5::checked(
        H5Acreate2(tagged.id(), "particles_group", H5T_STD_REF_OBJ, ref_space.id(), H5P_DEFAULT, H5P_DEFAULT), w.where,
        "cannot create particles_group");
    hdf5::checked(H5Awrite(ref_attr.id(), H5T_STD_REF_OBJ, &ref), w.where, "cannot write particles_group");
    auto force =
        hdf5::write_fixed(f, base + "/force", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, {d}, c.drag_force.data(), w.where);
    hdf5::write_unit(force.id(), units::force, w.where);
    w.drag_sign = hdf5::create_extensible(f, base + "/sign", H5T_STD_I8LE, {std::max<hsize_t>(n_tag, 1)}, 16, w.where);
    w.drag_step_on = hdf5::create_extensible(f, base + "/step_on", H5T_STD_I64LE, {}, 64, w.where);
    w.drag_time_on = hdf5::create_extensible(f, base + "/time_on", H5T_IEEE_F64LE, {}, 64, w.where);
    w.drag_step_off = hdf5::create_extensible(f, base + "/step_off", H5T_STD_I64LE, {}, 64, w.where);
    w.drag_time_off = hdf5::create_extensible(f, base + "/time_off", H5T_IEEE_F64LE, {}, 64, w.where);
    hdf5::write_unit(w.drag_time_on.id(), units::time, w.where);
    hdf5::write_unit(w.drag_time_off.id(), units::time, w.where);
  }
  if (c.kicks) {
    const std::string base = "/parameters/granfd/perturbation/kick";
    auto amp = hdf5::create_group(f, base + "/amplitude", w.where);
    hdf5::write_int_attribute(amp.id(), "kick_axis", {c.kick_axis}, true, w.where);
    hdf5::write_int_attribute(amp.id(), "wave_axis", {c.wave_axis}, true, w.where);
    w.kick_step = hdf5::create_extensible(f, base + "/amplitude/step", H5T_STD_I64LE, {}, 64, w.where);
    w.kick_time = hdf5::create_extensible(f, base + "/amplitude/time", H5T_IEEE_F64LE, {}, 64, w.where);
    w.kick_amplitude = hdf5::create_extensible(f, base + "/amplitude/value", H5T_IEEE_F64LE, {}, 64, w.where);
    w.kick_mode = hdf5::create_extensible(f, base + "/mode/value", H5T_STD_I32LE, {}, 64, w.where);
    hdf5::write_unit(w.kick_time.id(), units::time, w.where);
    hdf5::write_unit(w.kick_amplitude.id(), units::velocity, w.where);
    w.kick_sign = hdf5::create_extensible(f, "/particles/all/kick_sign/value", H5T_STD_I8LE, {N}, 1, w.where);
    for (const char* link : {"step", "time"}) {
      const std::string from = base + "/amplitude/" + link;
      for (const std::string& to : {base + "/mode/" + link, std::string("/particles/all/kick_sign/") + link})
        hdf5::checked(H5Lcreate_hard(f, from.c_str(), f, to.c_str(), H5P_DEFAULT, H5P_DEFAULT), w.where,
                      "cannot link " + to);
    }
  }
}

// The block buffers of the per-frame fields (the edges: the same diagonal matrix every frame).
void allocate_buffers(H5mdWriter::Impl& w) {
  const auto& c = w.config;
  w.step_buf.resize(w.block);
  w.time_buf.resize(w.block);
  if (c.fields.contains(Field::position)) w.position_buf.resize(w.block * w.stride);
  if (c.fields.contains(Field::image)) w.image_buf.resize(w.block * w.stride);
  if (c.fields.contains(Field::velocity)) w.velocity_buf.resize(w.block * w.stride);
  if (c.fields.contains(Field::malliavin_weight)) w.weight_buf.resize(w.block * w.stride);
  if (w.edges_ds.valid()) {  // the same diagonal matrix every frame
    const auto D = static_cast<std::size_t>(c.dimension);
    w.edges_buf.assign(w.block * D * D, 0.0);
    for (std::size_t k = 0; k < w.block; ++k)
      for (std::size_t a = 0; a < D; ++a) w.edges_buf[k * D * D + a * D + a] = c.box_edges[a];
  }
}

}  // namespace

H5mdWriter::H5mdWriter(const std::filesystem::path& path, H5mdWriterConfig config) : m_impl(std::make_unique<Impl>()) {
  Impl& w = *m_impl;
  w.where = path.string();
  validate_config(config, w.where);
  w.config = std::move(config);
  const auto& c = w.config;
  w.stride = c.n_particles * static_cast<std::size_t>(c.dimension);
  w.block = c.block_frames > 0 ? c.block_frames
                               : std::clamp<std::size_t>(target_chunk_bytes / (w.stride * sizeof(double)), 1, 1024);
  // A short run's chunks no longer than the run: HDF5 allocates whole chunks.
  if (c.block_frames == 0 && c.planned_frames && *c.planned_frames > 0) w.block = std::min(w.block, *c.planned_frames);

  hdf5::silence_library_errors();
  // The 1.10 file format, for single-writer/multiple-reader mode: HDF5 then orders its metadata
  // writes so that the file on disk is readable at any instant, which is what keeps a killed
  // run's flushed frames.
  w.file = hdf5::create_file(path, H5F_LIBVER_V110);
  const hid_t f = w.file.id();

  write_h5md_header(w, f);
  create_particle_group(w, f);
  create_observables(w, f);
  write_provenance(w, f);
  create_perturbation_markers(w, f);
  if (w.config.physics) detail::write_run_parameters(f, *w.config.physics, w.where);
  allocate_buffers(w);

  hdf5::checked(H5Fstart_swmr_write(f), w.where, "cannot start single-writer mode");
}

namespace {
// Runs a writer call; after a WriteError (disk full, file size limit) the file is abandoned: its
// handles are released unclosed, so that HDF5 writes no metadata that points at the refused data
// and the file keeps what the last flush wrote. Later calls fail at once.
template <class F>
void guarded(H5mdWriter::Impl& w, F&& f) {
  if (w.failed) throw StateError(w.where + ": an earlier write failed; nothing more is written");
  try {
    f();
  } catch (const WriteError&) {
    w.abandon();
    throw;
  }
}
}  // namespace

H5mdWriter::~H5mdWriter() {
  if (!m_impl || m_impl->closed || m_impl->failed) return;
  try {
    flush();       // not complete: a writer destroyed without close() is a run that did not finish
  } catch (...) {  // a destructor never throws; the flushed blocks are on disk
  }
}

H5mdWriter::H5mdWriter(H5mdWriter&&) noexcept = default;
H5mdWriter& H5mdWriter::operator=(H5mdWriter&&) noexcept = default;

// Index of the first coordinate outside [0, L_a) on a periodic axis (NaN included), or size().
// Written as a branch-free OR over the frame so that it vectorises; the search runs only on failure.
static std::size_t first_outside_box(std::span<const double> x, const H5mdWriterConfig& c) {
  const auto d = static_cast<std::size_t>(c.dimension);
  bool outside = false;
  for (std::size_t a = 0; a < d; ++a) {
    if (!c.periodic.empty() && !c.periodic[a]) continue;
    const double L = c.box_edges[a];
    for (std::size_t k = a; k < x.size(); k += d) outside |= (x[k] < 0.0) | !(x[k] < L);
  }
  if (!outside) return x.size();
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::size_t a = k % d;
    if ((c.periodic.empty() || c.periodic[a]) && !(x[k] >= 0.0 && x[k] < c.box_edges[a])) return k;
  }
  return x.size();
}

static void require_span(std::size_t got, std::size_t want, const char* name, const std::string& where) {
  if (got != want)
    throw InputError(where + ": " + name + " frame has " + std::to_string(got) + " values, expected " +
                     std::to_string(want));
}

void H5mdWriter::append_frame(std::int64_t step, double time, std::span<const double> position,
                              std::span<const std::int32_t> image, std::span<const double> velocity,
                              std::span<const double> malliavin_weight) {
  guarded(*m_impl, [&] {
    Impl& w = *m_impl;
    if (w.closed) throw StateError(w.where + ": append after close");
    const auto& f = w.config.fields;
    const std::size_t row = w.buffered;
    w.step_buf[row] = step;
    w.time_buf[row] = time;
    const auto d = static_cast<std::size_t>(w.config.dimension);
    const auto& selection = w.config.selection;
    const std::size_t rows_given = selection.empty() ? w.stride : w.config.system_particles * d;
    // The frame's selected rows into row `row` of a block buffer.
    auto take = [&](auto source, auto& buffer, const char* name) {
      require_span(source.size(), rows_given, name, w.where);
      auto* out = buffer.data() + static_cast<std::ptrdiff_t>(row * w.stride);
      if (selection.empty()) {
        std::copy(source.begin(), source.end(), out);
        return;
      }
      for (std::size_t k = 0; k < selection.size(); ++k)
        std::copy_n(source.begin() + static_cast<std::ptrdiff_t>(selection[k] * d), d, out + k * d);
    };
    if (f.contains(Field::position)) {
      take(position, w.position_buf, "position");
      // The contract stores wrapped positions, so a reader never has to guess (the LAMMPS
      // `unwrap yes` trap); a position outside [0, L) is a bug in the caller.
      const std::span<const double> stored(w.position_buf.data() + row * w.stride, w.stride);
      if (const std::size_t k = first_outside_box(stored, w.config); k != stored.size()) {
        const std::size_t i = selection.empty() ? k / d : selection[k / d];
        throw StateError(w.where + ": position " + number_text(stored[k]) + " of particle " + std::to_string(i) +
                         " at step " + std::to_string(step) + " is outside the box [0, " +
                         number_text(w.config.box_edges[k % d]) + ")");
      }
    }
    if (f.contains(Field::image)) take(image, w.image_buf, "image");
    if (f.contains(Field::velocity)) take(velocity, w.velocity_buf, "velocity");
    if (f.contains(Field::malliavin_weight)) take(malliavin_weight, w.weight_buf, "granfd_malliavin_weight");
    if (++w.buffered == w.block) flush();
  });
}

void H5mdWriter::Impl::write_block() {
  if (buffered == 0) return;
  const auto rows = static_cast<hsize_t>(buffered);
  const std::vector<hsize_t> inner{config.n_particles, static_cast<hsize_t>(config.dimension)};
  // Field values first, step/time last: a reader sizes the trajectory by step, so a kill between
  // the two leaves frames that are complete or not counted, never half-written ones.
  if (position_ds.valid())
    hdf5::append_rows(position_ds.id(), rows, inner, H5T_NATIVE_DOUBLE, position_buf.data(), where);
  if (image_ds.valid()) hdf5::append_rows(image_ds.id(), rows, inner, H5T_NATIVE_INT32, image_buf.data(), where);
  if (velocity_ds.valid())
    hdf5::append_rows(velocity_ds.id(), rows, inner, H5T_NATIVE_DOUBLE, velocity_buf.data(), where);
  if (weight_ds.valid()) hdf5::append_rows(weight_ds.id(), rows, inner, H5T_NATIVE_DOUBLE, weight_buf.data(), where);
  if (edges_ds.valid())
    hdf5::append_rows(edges_ds.id(), rows,
                      {static_cast<hsize_t>(config.dimension), static_cast<hsize_t>(config.dimension)},
                      H5T_NATIVE_DOUBLE, edges_buf.data(), where);
  hdf5::append_rows(time_ds.id(), rows, {}, H5T_NATIVE_DOUBLE, time_buf.data(), where);
  hdf5::append_rows(step_ds.id(), rows, {}, H5T_NATIVE_INT64, step_buf.data(), where);
  written += buffered;
  buffered = 0;
}

void H5mdWriter::Impl::write_observables() {
  for (std::size_t k = 0; k < observables.size(); ++k) {
    auto& s = observables[k];
    const auto rows = static_cast<hsize_t>(obs_step[k].size());
    if (rows == 0) continue;
    hdf5::append_rows(s.value.id(), rows, s.inner, H5T_NATIVE_DOUBLE, obs_value[k].data(), where);
    hdf5::append_rows(s.time.id(), rows, {}, H5T_NATIVE_DOUBLE, obs_time[k].data(), where);
    hdf5::append_rows(s.step.id(), rows, {}, H5T_NATIVE_INT64, obs_step[k].data(), where);
    obs_step[k].clear();
    obs_time[k].clear();
    obs_value[k].clear();
  }
}

void H5mdWriter::append_observable(std::size_t observable, std::int64_t step, double time,
                                   std::span<const double> values) {
  guarded(*m_impl, [&] {
    Impl& w = *m_impl;
    if (observable >= w.observables.size())
      throw InputError(w.where + ": observable " + std::to_string(observable) + " was not declared");
    require_span(values.size(), w.observables[observable].row_size, w.config.observables[observable].name.c_str(),
                 w.where);
    w.obs_step[observable].push_back(step);
    w.obs_time[observable].push_back(time);
    w.obs_value[observable].insert(w.obs_value[observable].end(), values.begin(), values.end());
  });
}

void H5mdWriter::drag_on(std::int64_t step, double time, std::span<const std::int8_t> sign) {
  guarded(*m_impl, [&] {
    Impl& w = *m_impl;
    if (!w.drag_sign.valid()) throw StateError(w.where + ": drag markers were not declared");
    if (w.drag_is_on) drag_off(step, time);
    require_span(sign.size(), w.config.drag_tagged.size(), "drag sign", w.where);
    const std::vector<hsize_t> inner{std::max<hsize_t>(sign.size(), 1)};
    std::vector<std::int8_t> row(sign.begin(), sign.end());
    row.resize(inner[0], 0);
    hdf5::append_rows(w.drag_sign.id(), 1, inner, H5T_NATIVE_INT8, row.data(), w.where);
    const std::int64_t never = -1;
    const double zero = 0.0;
    hdf5::append_rows(w.drag_time_on.id(), 1, {}, H5T_NATIVE_DOUBLE, &time, w.where);
    hdf5::append_rows(w.drag_step_off.id(), 1, {}, H5T_NATIVE_INT64, &never, w.where);
    hdf5::append_rows(w.drag_time_off.id(), 1, {}, H5T_NATIVE_DOUBLE, &zero, w.where);
    hdf5::append_rows(w.drag_step_on.id(), 1, {}, H5T_NATIVE_INT64, &step, w.where);
    ++w.drag_segments;
    w.drag_is_on = true;
  });
}

void H5mdWriter::drag_off(std::int64_t step, double time) {
  guarded(*m_impl, [&] {
    Impl& w = *m_impl;
    if (!w.drag_is_on) return;
    const std::vector<hsize_t> start{w.drag_segments - 1};
    const std::vector<hsize_t> one{1};
    auto overwrite = [&](hid_t ds, hid_t type, const void* value) {
      hdf5::Handle space = hdf5::checked(H5Dget_space(ds), w.where, "dataspace");
      H5Sselect_hyperslab(space.id(), H5S_SELECT_SET, start.data(), nullptr, one.data(), nullptr);
      hdf5::Handle mem = hdf5::checked(H5Screate_simple(1, one.data(), nullptr), w.where, "dataspace");
      hdf5::checked(H5Dwrite(ds, type, mem.id(), space.id(), H5P_DEFAULT, value), w.where, "cannot write drag_off");
    };
    overwrite(w.drag_time_off.id(), H5T_NATIVE_DOUBLE, &time);
    overwrite(w.drag_step_off.id(), H5T_NATIVE_INT64, &step);
    w.drag_is_on = false;
  });
}

void H5mdWriter::append_kick(const Kick& kick) {
  guarded(*m_impl, [&] {
    Impl& w = *m_impl;
    if (!w.kick_sign.valid()) throw StateError(w.where + ": kick markers were not declared");
    require_span(kick.sign.size(), w.config.n_particles, "kick sign", w.where);
    hdf5::append_rows(w.kick_sign.id(), 1, {w.config.n_particles}, H5T_NATIVE_INT8, kick.sign.data(), w.where);
    hdf5::append_rows(w.kick_mode.id(), 1, {}, H5T_NATIVE_INT32, &kick.mode, w.where);
    hdf5::append_rows(w.kick_amplitude.id(), 1, {}, H5T_NATIVE_DOUBLE, &kick.amplitude, w.where);
    hdf5::append_rows(w.kick_time.id(), 1, {}, H5T_NATIVE_DOUBLE, &kick.time, w.where);
    hdf5::append_rows(w.kick_step.id(), 1, {}, H5T_NATIVE_INT64, &kick.step, w.where);
  });
}

void H5mdWriter::flush() {
  guarded(*m_impl, [&] {
    Impl& w = *m_impl;
    if (w.closed) return;
    w.write_block();
    w.write_observables();
    hdf5::written([&] { return H5Fflush(w.file.id(), H5F_SCOPE_LOCAL); }, w.where, "cannot flush");
  });
}

void H5mdWriter::close() {
  guarded(*m_impl, [&] {
    Impl& w = *m_impl;
    if (w.closed) return;
    flush();
    const std::int8_t one = 1;
    hdf5::append_rows(w.complete.id(), 1, {}, H5T_NATIVE_INT8, &one, w.where);
    hdf5::written([&] { return H5Fflush(w.file.id(), H5F_SCOPE_LOCAL); }, w.where, "cannot flush");
    w.closed = true;
    w.complete.reset();
    w.position_ds.reset();
    w.image_ds.reset();
    w.velocity_ds.reset();
    w.weight_ds.reset();
    w.step_ds.reset();
    w.time_ds.reset();
    w.observables.clear();
    for (auto* h : {&w.drag_sign, &w.drag_step_on, &w.drag_time_on, &w.drag_step_off, &w.drag_time_off, &w.kick_step,
                    &w.kick_time, &w.kick_amplitude, &w.kick_mode, &w.kick_sign})
      h->reset();
    w.file.reset();
  });
}

std::size_t H5mdWriter::frames_written() const { return m_impl->written + m_impl->buffered; }

}  // namespace granfd
