#include "dsmc.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "granfd/core/error.hpp"
#include "granfd/simulate/collision.hpp"
#include "granfd/simulate/driving.hpp"

namespace granfd {

namespace {
constexpr std::int64_t adaptation_period = 50;  // steps between majorant adaptations
constexpr double majorant_margin = 1.2;         // g_max = margin · largest g seen (exceedances are counted)
// A pair's majorant is adapted only from the largest g of at least this many candidates: from a
// handful (a single tracer has a few per adaptation period) it fell below typical relative
// speeds, the faster pairs were accepted with probability 1 instead of g/g_max, and the tracer's
// collision rate and temperature came out wrong (examples/tracer-thermometer; docs/performance.md).
// The largest of 1000 relative speeds is about 3.7 of their spread, so margin · that is exceeded
// by about one candidate in 10⁵.
constexpr std::uint64_t majorant_sample = 1000;
}  // namespace

Dsmc::Dsmc(const Scene& scene, ParticleState state, std::uint64_t realization, bool cells)
    : Integrator(std::move(state), nullptr),
      m_dt(scene.dt),
      m_species(scene.species.size()),
      m_pairs(m_species * (m_species + 1) / 2),
      m_cells(cells),
      m_noise(scene.seed, StreamPurpose::thermostat, realization),
      m_position_noise(scene.seed, StreamPurpose::position_noise, realization),
      m_random(scene.seed, StreamPurpose::collisions, realization) {
  m_driving = std::make_unique<Driving>(scene, m_state);
  // Collisions in cells read the positions every step; otherwise only the run driver does,
  // after settle_positions().
  m_driving->stream_positions(!positions_needed(scene) ? Driving::PositionStreaming::off
                              : cells                  ? Driving::PositionStreaming::exact
                                                       : Driving::PositionStreaming::bridged);
  const int d = scene.dimension;
  const double beta = d == 2 ? 2.0 : std::numbers::pi;
  for (const auto& species : scene.species) m_species_mass.push_back(species.mass);
  m_alpha.resize(m_pairs);
  m_cross_section.resize(m_pairs);
  m_felt.resize(m_pairs);
  m_g_max.resize(m_pairs);
  m_g_seen.assign(m_pairs, 0.0);
  m_seen_count.assign(m_pairs, 0);
  double collision_density = 0.0;  // Σ_rs n_r n_s β σ^{d−1}, for the mean free path
  for (std::size_t r = 0; r < m_species; ++r)
    for (std::size_t s = r; s < m_species; ++s) {
      const std::size_t p = pair_index(r, s, m_species);
      const double sigma = 0.5 * (scene.species[r].diameter + scene.species[s].diameter);
      const bool test_r = scene.species[r].test_particles, test_s = scene.species[s].test_particles;
      m_alpha[p] = scene.alpha[r][s];
      m_cross_section[p] = test_r && test_s ? 0.0 : beta * std::pow(sigma, d - 1);
      m_felt[p] = test_r ? Felt::by_r_only : test_s ? Felt::by_s_only : Felt::by_both;
      // Start from a generous majorant: 5 standard deviations of the relative speed at T0.
      const double spread =
          std::sqrt(scene.initial_temperature * (1.0 / scene.species[r].mass + 1.0 / scene.species[s].mass));
      m_g_max[p] = 5.0 * spread;
      const double nr = static_cast<double>(scene.species[r].count) / scene.volume();
      const double ns = static_cast<double>(scene.species[s].count) / scene.volume();
      if (!test_r && !test_s) collision_density += (r == s ? 1.0 : 2.0) * nr * ns * m_cross_section[p];
    }
  const double n = scene.number_density();
  // Mean free path of the mixture at equal temperatures: λ = n / (√2 Σ n_r n_s β σ_rs^{d−1}).
  m_mean_free_path = collision_density > 0.0 ? n / (std::sqrt(2.0) * collision_density) : INFINITY;
  if (m_cells) {
    const double target = scene.cell_size > 0.0 ? scene.cell_size : m_mean_free_path;
    m_cells_per_axis = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(scene.box / target)));
    if (m_cells_per_axis > 4096) m_cells_per_axis = 4096;
    m_n_cells = 1;
    for (int a = 0; a < d; ++a) m_n_cells *= m_cells_per_axis;
  }
  m_cell_side = scene.box / static_cast<double>(m_cells_per_axis);
  m_cell_volume = std::pow(m_cell_side, d);
  m_remainder.assign(m_n_cells * m_pairs, 0.0);
  m_order.resize(m_state.n);
  m_key_of.resize(m_state.n);
  if (m_cells) {
    m_start.assign(m_n_cells * m_species + 1, 0);
    m_busy.assign(m_n_cells, 0);
  } else {
    for (std::size_t i = 0; i < m_state.n; ++i) m_order[i] = static_cast<std::uint32_t>(i);
    m_busy.assign(1, 0);
    m_busy_count = 1;
    m_start.resize(m_species + 1);
    for (std::size_t s = 0; s <= m_species; ++s) m_start[s] = static_cast<std::uint32_t>(m_state.species_begin[s]);
  }
  m_counters.collisions.assign(m_pairs, 0);
  if (m_cells) {
    m_avoid_repeats = scene.avoid_repeat_collisions;
    m_last_partner.resize(m_state.n);
    for (std::size_t i = 0; i < m_state.n; ++i) m_last_partner[i] = static_cast<std::uint32_t>(i);
  }
}

std::string Dsmc::describe() const {
  std::ostringstream o;
  o << (m_cells ? "DSMC with cells" : "homogeneous DSMC") << ", mean free path " << number_text(m_mean_free_path);
  if (m_cells) {
    o << ", " << m_n_cells << " cells of side " << number_text(m_cell_side) << " ("
      << number_text(m_cell_side / m_mean_free_path) << " mean free paths"
      << (m_cell_side > m_mean_free_path ? "; larger than the mean free path: refine [box] cell_size" : "") << "), "
      << number_text(static_cast<double>(m_state.n) / static_cast<double>(m_n_cells)) << " particles per cell";
  }
  if (m_driving->position_streaming() == Driving::PositionStreaming::off)
    o << ", positions not streamed (no measurement reads them)";
  o << ", majorant exceeded by " << m_counters.majorant_exceeded << " of " << m_counters.candidates << " candidates";
  if (m_cells) {
    std::uint64_t all = 0;
    for (auto c : m_counters.collisions) all += c;
    o << ", " << short_number(all > 0 ? 100.0 * static_cast<double>(m_counters.repeated_collisions) /
                                            static_cast<double>(all)
                                      : 0.0)
      << " % of collisions repeat the pair's last one" << (m_avoid_repeats ? " (repeats avoided where the cell allows)" : "");
  }
  return o.str();
}

void Dsmc::sort_into_cells() {
  // A counting sort by key = (cell, species): the counts, their running sum (each key's end),
  // and a scatter in reverse index order that leaves m_start[key] the first of its group and
  // every group in index order; then the cells holding two or more, in cell order, listed
  // without a branch. Cells hold about a particle each where they are used, so a branch on a
  // cell's count is a coin toss: a version that listed the busy cells as they filled, with
  // such branches, took three times as long (bench_dsmc). Four passes, over N and over the
  // cells; no allocation.
  const auto d = static_cast<std::size_t>(m_state.dimension);
  const double inverse = 1.0 / m_cell_side;
  const std::size_t keys = m_n_cells * m_species;
  std::uint32_t* start = m_start.data();
  std::fill_n(start, keys + 1, 0U);
  for (std::size_t i = 0; i < m_state.n; ++i) {
    std::size_t cell = 0;
    for (std::size_t a = d; a-- > 0;) {
      auto c = static_cast<std::size_t>(m_state.position[i * d + a] * inverse);
      if (c >= m_cells_per_axis) c = m_cells_per_axis - 1;
      cell = cell * m_cells_per_axis + c;
    }
    const auto key = static_cast<std::uint32_t>(cell * m_species + static_cast<std::size_t>(m_state.species[i]));
    m_key_of[i] = key;
    ++start[key];
  }
  std::uint32_t sum = 0;
  for (std::size_t k = 0; k <= keys; ++k) start[k] = sum += start[k];
  for (std::size_t i = m_state.n; i-- > 0;) m_order[--start[m_key_of[i]]] = static_cast<std::uint32_t>(i);
  std::size_t busy = 0;
  for (std::size_t c = 0; c < m_n_cells; ++c) {
    m_busy[busy] = static_cast<std::uint32_t>(c);
    busy += start[(c + 1) * m_species] - start[c * m_species] >= 2 ? 1 : 0;
  }
  m_busy_count = busy;
}

void Dsmc::collide_in_cell(std::size_t slot) {
  const std::size_t cell = m_busy[slot];
  for (std::size_t r = 0; r < m_species; ++r) {
    const std::uint32_t* list_r = m_order.data() + m_start[cell * m_species + r];
    const std::size_t n_r = m_start[cell * m_species + r + 1] - m_start[cell * m_species + r];
    if (n_r == 0) continue;
    for (std::size_t s = r; s < m_species; ++s) {
      const std::size_t p = pair_index(r, s, m_species);
      if (m_cross_section[p] == 0.0) continue;
      const std::uint32_t* list_s = m_order.data() + m_start[cell * m_species + s];
      const std::size_t n_s = m_start[cell * m_species + s + 1] - m_start[cell * m_species + s];
      const double pairs = r == s ? 0.5 * static_cast<double>(n_r) * static_cast<double>(n_r - 1)
                                  : static_cast<double>(n_r) * static_cast<double>(n_s);
      if (pairs <= 0.0) continue;
      const double expected = pairs * m_cross_section[p] * m_g_max[p] * m_dt / m_cell_volume;
      std::uint64_t candidates;
      if (m_cells) {
        double& remainder = m_remainder[cell * m_pairs + p];
        const double with_carry = expected + remainder;
        candidates = static_cast<std::uint64_t>(with_carry);
        remainder = with_carry - static_cast<double>(candidates);
      } else {
        // Rounded at random, not carried: with a carry, the candidates of a lone particle (a
        // single tracer) came at regular intervals, and a bath that changes its velocity between
        // them made its collisions lose their memorylessness: a coupled tracer's temperature came
        // out 2.5 % low against as many test particles (examples/paper/README.md, Fig. 6 A).
        candidates = static_cast<std::uint64_t>(expected + m_random.uniform());
      }
      m_counters.candidates += candidates;
      if (candidates == 0) continue;  // most (cell, pair) batches with cells of about a particle each
      const SpeciesPair pair{list_r, list_s, n_r, n_s, r == s, p, m_species_mass[r], m_species_mass[s], m_felt[p]};
      if (m_state.dimension == 2)
        collide_candidates<2>(pair, candidates);
      else
        collide_candidates<3>(pair, candidates);
    }
  }
}

template <std::size_t D>
void Dsmc::collide_candidates(const SpeciesPair& pair, std::uint64_t candidates) {
  double* velocity = m_state.velocity.data();
  const std::size_t p = pair.index;
  const double mi = pair.mass_r, mj = pair.mass_s;
  double g_max = m_g_max[p];
  double g2_seen = m_g_seen[p] * m_g_seen[p];
  m_seen_count[p] += candidates;
  const double alpha = m_alpha[p];
  // Four draws per candidate, made beforehand in one batch (fill_bits): the two indices
  // (Lemire's multiply-shift on 64 bits), the acceptance uniform and the uniform for σ̂, so
  // that the loop does not wait on the generator. (Recycling the acceptance uniform for σ̂,
  // u g_max / g given u g_max < g, saves a draw but puts a square root and a division on
  // the path of every accepted pair: bench_dsmc.)
  constexpr std::size_t draws = 4;
  if (m_bits.size() < draws * candidates) m_bits.resize(draws * candidates);
  m_random.fill_bits({m_bits.data(), draws * candidates});
  // The pairs first, their velocities prefetched as they are drawn: the loop would otherwise
  // wait on a cache miss per candidate, which a mispredicted acceptance cancels.
  std::uint64_t* bits = m_bits.data();
  for (std::uint64_t k = 0; k < candidates; ++k) {
    std::uint64_t* draw = bits + draws * k;
    const std::size_t a_index = RandomStream::below(draw[0], pair.n_r);
    std::size_t b_index;
    if (pair.same_species) {
      b_index = RandomStream::below(draw[1], pair.n_r - 1);
      b_index += b_index >= a_index ? 1 : 0;
    } else {
      b_index = RandomStream::below(draw[1], pair.n_s);
    }
    if (m_avoid_repeats) {
      // The two collided with each other last: take the next particle of the list for b, when
      // there is another (never a itself).
      const std::uint32_t a = pair.list_r[a_index];
      if (const std::uint32_t b = pair.list_s[b_index]; m_last_partner[a] == b && m_last_partner[b] == a) {
        if (pair.same_species && pair.n_r > 2) {
          b_index = (b_index + 1) % pair.n_r;
          if (b_index == a_index) b_index = (b_index + 1) % pair.n_r;
        } else if (!pair.same_species && pair.n_s > 1) {
          b_index = (b_index + 1) % pair.n_s;
        }
      }
    }
    draw[0] = pair.list_r[a_index], draw[1] = pair.list_s[b_index];
    __builtin_prefetch(velocity + draw[0] * D, 1);
    __builtin_prefetch(velocity + draw[1] * D, 1);
  }
  for (std::uint64_t k = 0; k < candidates; ++k) {
    const std::uint64_t* draw = bits + draws * k;
    const double u = RandomStream::uniform(draw[2]);
    double* vi = velocity + draw[0] * D;
    double* vj = velocity + draw[1] * D;
    double g[D], g2 = 0.0;
    for (std::size_t a = 0; a < D; ++a) {
      g[a] = vi[a] - vj[a];
      g2 += g[a] * g[a];
    }
    // Squared comparisons: no square root unless the majorant is exceeded.
    g2_seen = std::max(g2_seen, g2);
    const double ug = u * g_max;
    const bool exceeded = g2 > g_max * g_max;
    if (exceeded) {
      ++m_counters.majorant_exceeded;
      g_max = majorant_margin * std::sqrt(g2);
    } else if (ug * ug >= g2) {
      continue;
    }
    if (g2 == 0.0) continue;
    // A test particle's partner keeps its velocity: saved here, put back after the collision.
    double* unmoved = pair.felt == Felt::by_both ? nullptr : pair.felt == Felt::by_r_only ? vj : vi;
    double saved[D];
    if (unmoved) std::copy_n(unmoved, D, saved);
    // σ̂ from the kernel Θ(σ̂·ĝ)(σ̂·ĝ): at angle θ from ĝ with sin θ uniform in [−1, 1] (d = 2),
    // cos θ = √u (d = 3), u its own uniform.
    const double u_sigma = RandomStream::uniform(draw[3]);
    double dissipated;
    if constexpr (D == 2) {
      // Along n = |g| σ̂ = cos θ g + sin θ g⊥ (|n|² = g²): no square root of g² is needed.
      const double sine = 2.0 * u_sigma - 1.0;
      const double cosine = std::sqrt(1.0 - sine * sine);
      const double n[2] = {cosine * g[0] - sine * g[1], cosine * g[1] + sine * g[0]};
      dissipated = collide_along({vi, D}, {vj, D}, mi, mj, alpha, {n, D}, g2);
    } else {
      double sigma_hat[3];
      const double inverse_g = 1.0 / std::sqrt(g2);
      const double gx = g[0] * inverse_g, gy = g[1] * inverse_g, gz = g[2] * inverse_g;
      const double cosine = std::sqrt(u_sigma);
      const double sine = std::sqrt(1.0 - cosine * cosine);
      const double phi = 2.0 * std::numbers::pi * m_random.uniform();
      // An orthonormal pair (e1, e2) perpendicular to ĝ.
      double e1[3];
      if (std::abs(gx) < 0.9)
        e1[0] = 0.0, e1[1] = gz, e1[2] = -gy;
      else
        e1[0] = -gz, e1[1] = 0.0, e1[2] = gx;
      const double norm = 1.0 / std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
      for (double& e : e1) e *= norm;
      const double e2[3] = {gy * e1[2] - gz * e1[1], gz * e1[0] - gx * e1[2], gx * e1[1] - gy * e1[0]};
      const double c = std::cos(phi), sn = std::sin(phi);
      const double gh[3] = {gx, gy, gz};
      for (int a = 0; a < 3; ++a) sigma_hat[a] = cosine * gh[a] + sine * (c * e1[a] + sn * e2[a]);
      dissipated = collide({vi, D}, {vj, D}, mi, mj, alpha, {sigma_hat, D});
    }
    if (unmoved) {
      // ΔE of the pair less the partner's gain, restored: what the test particle lost.
      double partner = 0.0;
      for (std::size_t a = 0; a < D; ++a) partner += unmoved[a] * unmoved[a] - saved[a] * saved[a];
      dissipated += 0.5 * (unmoved == vi ? mi : mj) * partner;
      std::copy_n(saved, D, unmoved);
    }
    m_counters.energy_dissipated += dissipated;
    ++m_counters.collisions[p];
    if (!m_last_partner.empty()) {
      const auto a = static_cast<std::uint32_t>(draw[0]), b = static_cast<std::uint32_t>(draw[1]);
      m_counters.repeated_collisions += m_last_partner[a] == b && m_last_partner[b] == a ? 1 : 0;
      m_last_partner[a] = b, m_last_partner[b] = a;
    }
  }
  m_g_max[p] = g_max;
  m_g_seen[p] = std::sqrt(g2_seen);
}

void Dsmc::adapt_majorants() {
  for (std::size_t p = 0; p < m_pairs; ++p) {
    if (m_seen_count[p] < majorant_sample) continue;  // keep gathering
    m_g_max[p] = majorant_margin * m_g_seen[p];
    m_g_seen[p] = 0.0;
    m_seen_count[p] = 0;
  }
}

void Dsmc::collision_phase() {
  if (m_cells) sort_into_cells();
  for (std::size_t b = 0; b < m_busy_count; ++b) collide_in_cell(b);
}

void Dsmc::advance(std::int64_t steps) {
  for (std::int64_t k = 0; k < steps; ++k) {
    m_counters.energy_injected += m_driving->free_flight(m_state, m_dt, m_noise, m_position_noise);
    collision_phase();
    m_counters.energy_injected += m_driving->remove_com_velocity(m_state);
    ++m_state.step;
    m_state.time = static_cast<double>(m_state.step) * m_dt;
    if (++m_steps_since_adaptation == adaptation_period) {
      adapt_majorants();
      m_steps_since_adaptation = 0;
    }
  }
}

void Dsmc::settle_positions() { m_driving->settle_positions(m_state, m_position_noise); }

}  // namespace granfd
