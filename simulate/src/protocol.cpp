#include "granfd/simulate/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granfd {

namespace {

// ±1 signs with Σγ = 0 (one extra +1 or −1, at random, for an odd count), in random order.
std::vector<std::int8_t> balanced_signs(std::size_t n, RandomStream& rng) {
  std::vector<std::int8_t> sign(n);
  for (std::size_t k = 0; k < n; ++k) sign[k] = k < n / 2 ? std::int8_t{1} : std::int8_t{-1};
  if (n % 2 == 1) sign[n - 1] = static_cast<std::int8_t>(rng.sign());
  for (std::size_t k = n; k > 1; --k) std::swap(sign[k - 1], sign[rng.below(k)]);
  return sign;
}

// The first step after c of the schedule offset, offset + every, … (or `last`).
std::int64_t next_of_schedule(std::int64_t c, std::int64_t every, std::int64_t offset, std::int64_t last) {
  if (every <= 0) return last;
  if (c < offset) return std::min(offset, last);
  return std::min(offset + ((c - offset) / every + 1) * every, last);
}

}  // namespace

std::int64_t steps_of(double duration, double dt) { return static_cast<std::int64_t>(std::llround(duration / dt)); }

DragProtocol::DragProtocol(const Scene& scene, const ParticleState& state, std::size_t realization,
                           std::int64_t production)
    : m_enabled(scene.drag.enabled),
      m_amplitude(scene.drag.amplitude),
      m_production(production),
      m_rng(scene.seed, StreamPurpose::drag_signs, realization) {
  if (!m_enabled) return;
  m_segment = scene.drag.segment > 0.0 ? steps_of(scene.drag.segment, scene.dt) : production + 1;
  m_per_species = scene.drag.tagged;
  for (std::size_t s = 0; s < scene.species.size(); ++s) {
    std::vector<std::size_t> members;
    for (std::size_t i = state.species_begin[s]; i < state.species_begin[s + 1]; ++i) members.push_back(i);
    for (std::size_t k = 0; k < scene.drag.tagged[s]; ++k) {
      std::swap(members[k], members[k + m_rng.below(members.size() - k)]);
      m_tagged.push_back(members[k]);
    }
  }
  std::sort(m_tagged.begin(), m_tagged.end());
}

std::int64_t DragProtocol::next_after(std::int64_t c) const {
  return m_enabled ? next_of_schedule(c, m_segment, 0, m_production) : m_production;
}

std::optional<std::vector<std::int8_t>> DragProtocol::signs_at(std::int64_t c) {
  if (!m_enabled || c % m_segment != 0 || c >= m_production) return std::nullopt;
  // Per species, in species order: the tagged rows are sorted and rows are grouped by species,
  // so the signs line up with tagged().
  std::vector<std::int8_t> signs;
  for (const std::size_t n : m_per_species) {
    const auto part = balanced_signs(n, m_rng);
    signs.insert(signs.end(), part.begin(), part.end());
  }
  return signs;
}

KickProtocol::KickProtocol(const Scene& scene, std::size_t realization, std::int64_t production)
    : m_every(scene.kick.enabled ? steps_of(scene.kick.interval, scene.dt) : 0),
      m_production(production),
      m_amplitude(scene.kick.amplitude),
      m_k_x(2.0 * std::numbers::pi * scene.kick.mode / scene.box),
      m_mode(scene.kick.mode),
      m_rng(scene.seed, StreamPurpose::kick_signs, realization) {}

std::int64_t KickProtocol::next_after(std::int64_t c) const {
  return next_of_schedule(c, m_every, m_every / 2, m_production);
}

bool KickProtocol::due_at(std::int64_t c) const {
  return m_every > 0 && c >= m_every / 2 && (c - m_every / 2) % m_every == 0 && c < m_production;
}

std::optional<Kick> KickProtocol::apply_at(std::int64_t c, double t, ParticleState& state) {
  if (!due_at(c)) return std::nullopt;
  const auto d = static_cast<std::size_t>(state.dimension);
  Kick kick{c, t, m_amplitude, m_mode, std::vector<std::int8_t>(state.n)};
  for (std::size_t i = 0; i < state.n; ++i) {
    kick.sign[i] = static_cast<std::int8_t>(m_rng.sign());
    state.velocity[i * d + 1] += kick.sign[i] * m_amplitude * std::cos(m_k_x * state.position[i * d]) / state.mass[i];
  }
  return kick;
}

}  // namespace granfd
