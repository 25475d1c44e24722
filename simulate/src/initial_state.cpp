#include <algorithm>
#include <cmath>
#include <vector>

#include "granfd/core/error.hpp"
#include "granfd/core/method_traits.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/unwrap.hpp"
#include "granfd/simulate/engines.hpp"
#include "granfd/simulate/random.hpp"

namespace granfd {

namespace {

// Random non-overlapping positions in d = 2 (random sequential addition; a hexagonal lattice with
// random order when that jams), for φ ≤ 0.5.
void place_without_overlap(ParticleState& st, const std::vector<double>& diameter, RandomStream& rng) {
  const double L = st.box;
  double largest = 0;
  for (double s : diameter) largest = std::max(largest, s);
  const auto n_c = std::max<std::size_t>(1, static_cast<std::size_t>(L / largest));
  const double side = L / static_cast<double>(n_c);
  std::vector<std::vector<std::size_t>> cells(n_c * n_c);
  auto cell_of = [&](double x, double y) {
    return std::min(n_c - 1, static_cast<std::size_t>(y / side)) * n_c +
           std::min(n_c - 1, static_cast<std::size_t>(x / side));
  };
  auto fits = [&](std::size_t i, double x, double y) {
    const auto cx = static_cast<std::int64_t>(std::min(n_c - 1, static_cast<std::size_t>(x / side)));
    const auto cy = static_cast<std::int64_t>(std::min(n_c - 1, static_cast<std::size_t>(y / side)));
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const auto n = static_cast<std::int64_t>(n_c);
        const std::size_t c =
            static_cast<std::size_t>(((cy + dy) % n + n) % n) * n_c + static_cast<std::size_t>(((cx + dx) % n + n) % n);
        for (std::size_t j : cells[c]) {
          double rx = st.position[2 * j] - x, ry = st.position[2 * j + 1] - y;
          rx -= L * std::nearbyint(rx / L), ry -= L * std::nearbyint(ry / L);
          const double s = 0.5 * (diameter[static_cast<std::size_t>(st.species[i])] +
                                  diameter[static_cast<std::size_t>(st.species[j])]);
          if (rx * rx + ry * ry < s * s) return false;
        }
      }
    return true;
  };
  bool jammed = false;
  for (std::size_t i = 0; i < st.n && !jammed; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
      const double x = rng.uniform() * L, y = rng.uniform() * L;
      if (fits(i, x, y)) {
        st.position[2 * i] = x, st.position[2 * i + 1] = y;
        cells[cell_of(x, y)].push_back(i);
        placed = true;
      }
    }
    jammed = !placed;
  }
  if (!jammed) return;
  // Random sequential addition jammed: a hexagonal lattice, sites in random order.
  const auto rows = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(st.n) * 2.0 / std::sqrt(3.0))));
  const auto cols = (st.n + rows - 1) / rows;
  const double ax = L / static_cast<double>(cols), ay = L / static_cast<double>(rows);
  if (std::min(ax, ay) < largest)
    throw InputError("edmd: cannot place " + std::to_string(st.n) + " disks without overlap in a box of side " +
                     number_text(L));
  std::vector<std::size_t> site(rows * cols);
  for (std::size_t k = 0; k < site.size(); ++k) site[k] = k;
  for (std::size_t k = site.size(); k > 1; --k) std::swap(site[k - 1], site[rng.below(k)]);
  for (std::size_t i = 0; i < st.n; ++i) {
    const std::size_t r = site[i] / cols, c = site[i] % cols;
    st.position[2 * i] = std::fmod((static_cast<double>(c) + 0.5 * static_cast<double>(r % 2) + 0.25) * ax, L);
    st.position[2 * i + 1] = (static_cast<double>(r) + 0.5) * ay;
  }
}

}  // namespace

ParticleState initial_state(const Scene& scene, std::uint64_t realization) {
  ParticleState st;
  st.dimension = scene.dimension;
  st.n = scene.n_particles();
  st.box = scene.box;
  const auto d = static_cast<std::size_t>(scene.dimension);
  st.position.resize(st.n * d);
  st.image.assign(st.n * d, 0);
  st.velocity.resize(st.n * d);
  st.species_begin.push_back(0);
  for (std::size_t s = 0; s < scene.species.size(); ++s) {
    for (std::size_t k = 0; k < scene.species[s].count; ++k) {
      st.species.push_back(static_cast<std::int32_t>(s));
      st.mass.push_back(scene.species[s].mass);
    }
    st.species_begin.push_back(st.species.size());
  }
  RandomStream rng(scene.seed, StreamPurpose::initial_state, realization);
  for (double& x : st.position) x = rng.uniform() * scene.box;
  if (traits_of(scene.method).hard_core && scene.initial_state.empty()) {
    // Hard disks may not overlap: placed afresh, from their own stream.
    std::vector<double> diameter;
    for (const auto& sp : scene.species) diameter.push_back(sp.diameter);
    RandomStream placement(scene.seed, StreamPurpose::placement, realization);
    place_without_overlap(st, diameter, placement);
  }
  bool velocities_given = false;
  if (!scene.initial_state.empty()) {
    // The last frame of a trajectory: same N, d, box and species layout, positions (and
    // velocities, when it has them).
    // In the scene's d: a configuration may well have an axis on which nothing moves yet.
    ReaderOptions in_scene_dimension;
    in_scene_dimension.dimension = scene.dimension;
    auto reader = open_trajectory(scene.initial_state, in_scene_dimension);
    const auto& info = reader->info();
    const std::string where = scene.initial_state.string();
    if (info.n_particles != st.n || info.dimension != scene.dimension)
      throw InputError(where + ": initial_state has N = " + std::to_string(info.n_particles) +
                       ", d = " + std::to_string(info.dimension) + "; the scene has N = " + std::to_string(st.n) +
                       ", d = " + std::to_string(scene.dimension));
    if (!info.fields.contains(Field::position)) throw InputError(where + ": initial_state has no positions");
    for (std::size_t a = 0; a < d; ++a)
      if (info.box.edges.size() != d || std::abs(info.box.edges[a] - scene.box) > 1e-9 * scene.box)
        throw InputError(where + ": initial_state's box differs from the scene's side " + number_text(scene.box));
    for (std::size_t i = 0; i < st.n; ++i)
      if (info.species_names[static_cast<std::size_t>(info.species[i])] !=
          scene.species[static_cast<std::size_t>(st.species[i])].name)
        throw InputError(where + ": particle " + std::to_string(i) + " is of species " +
                         info.species_names[static_cast<std::size_t>(info.species[i])] + " in initial_state, " +
                         scene.species[static_cast<std::size_t>(st.species[i])].name + " in the scene");
    FieldSet fields = Field::position;
    if (info.fields.contains(Field::velocity)) fields |= Field::velocity;
    const auto frame = reader->read(info.n_frames - 1, 1, fields);
    for (std::size_t k = 0; k < st.position.size(); ++k) {
      const auto folded = fold_into_box(frame.position[k], scene.box);
      st.position[k] = folded.x;
    }
    if (fields.contains(Field::velocity)) {
      st.velocity = frame.velocity;
      velocities_given = true;
    }
  }
  if (velocities_given) return st;
  double momentum[3] = {0, 0, 0}, total_mass = 0.0;
  for (std::size_t i = 0; i < st.n; ++i) {
    const double sd = std::sqrt(scene.initial_temperature / st.mass[i]);
    for (std::size_t a = 0; a < d; ++a) {
      st.velocity[i * d + a] = sd * rng.normal();
      momentum[a] += st.mass[i] * st.velocity[i * d + a];
    }
    total_mass += st.mass[i];
  }
  if (st.n > 1)
    for (std::size_t i = 0; i < st.n; ++i)
      for (std::size_t a = 0; a < d; ++a) st.velocity[i * d + a] -= momentum[a] / total_mass;
  return st;
}

}  // namespace granfd
