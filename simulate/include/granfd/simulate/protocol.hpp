#pragma once
// The perturbation protocols of a run, as the scene defines them ([perturbation.drag] and
// [perturbation.kick]): when each acts, with which random signs, and what it does. The run driver
// asks each for its next step and lets it act there; the engine is told through its interface.
//
// Drag: tagged particles chosen once per species (their own stream), a force ξ e_x γ_i on each,
// fresh balanced signs (Σγ = 0, ±1 for an odd count) at the start of each segment.
// Kicks: v_y,i += γ_i ξ cos(k_x x_i)/m_i, k_x = 2π n_k/L, fresh signs γ_i = ±1 for every particle,
// every `interval` starting at interval/2.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "granfd/formats/perturbation.hpp"
#include "granfd/simulate/particle_state.hpp"
#include "granfd/simulate/random.hpp"
#include "granfd/simulate/scene.hpp"

namespace granfd {

/// Steps of `duration` at time step dt (both multiples of dt, as the scene checks).
[[nodiscard]] std::int64_t steps_of(double duration, double dt);

class DragProtocol {
 public:
  /// Chooses the tagged particles of `state` (species-contiguous rows) for production steps [0, production].
  DragProtocol(const Scene& scene, const ParticleState& state, std::size_t realization, std::int64_t production);
  [[nodiscard]] bool enabled() const { return m_enabled; }
  [[nodiscard]] double amplitude() const { return m_amplitude; }
  /// The tagged rows, increasing.
  [[nodiscard]] const std::vector<std::size_t>& tagged() const { return m_tagged; }
  /// The first step after c at which a segment starts (or `production`).
  [[nodiscard]] std::int64_t next_after(std::int64_t c) const;
  /// At production step c: the signs γ of the tagged particles when a segment starts there.
  [[nodiscard]] std::optional<std::vector<std::int8_t>> signs_at(std::int64_t c);

 private:
  bool m_enabled = false;
  double m_amplitude = 0;
  std::int64_t m_segment = 0, m_production = 0;
  std::vector<std::size_t> m_tagged, m_per_species;
  RandomStream m_rng;
};

class KickProtocol {
 public:
  KickProtocol(const Scene& scene, std::size_t realization, std::int64_t production);
  [[nodiscard]] bool enabled() const { return m_every > 0; }
  /// The first step after c at which a kick is due (or `production`).
  [[nodiscard]] std::int64_t next_after(std::int64_t c) const;
  /// Whether a kick is due at production step c (it reads the positions: cos k_x x).
  [[nodiscard]] bool due_at(std::int64_t c) const;
  /// At production step c (time t): when a kick is due, applies it to the velocities of `state`
  /// and returns its record (signs for every particle).
  [[nodiscard]] std::optional<Kick> apply_at(std::int64_t c, double t, ParticleState& state);

 private:
  std::int64_t m_every = 0, m_production = 0;
  double m_amplitude = 0, m_k_x = 0;
  int m_mode = 0;
  RandomStream m_rng;
};

}  // namespace granfd
