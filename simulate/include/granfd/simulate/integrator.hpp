#pragma once
// The interface every engine implements (DSMC homogeneous, DSMC with cells, event-driven MD),
// so that scenes, driving, perturbations and output never depend on the engine.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "granfd/simulate/particle_state.hpp"
#include "granfd/simulate/scene.hpp"

namespace granfd {

class Driving;

/// What an engine counts while it runs.
struct EngineCounters {
  std::vector<std::uint64_t> collisions;  ///< per species pair (r ≤ s), in pair_index order
  double energy_injected = 0.0;           ///< by the driving (including centre-of-mass removal)
  double energy_dissipated = 0.0;         ///< by inelastic collisions
  std::uint64_t majorant_exceeded = 0;    ///< DSMC: candidate pairs with g above the majorant
  std::uint64_t candidates = 0;           ///< DSMC: candidate pairs tried
  /// DSMC with cells: collisions of two particles whose last collisions were with each other.
  std::uint64_t repeated_collisions = 0;
};

/// Index of the species pair (r, s), r ≤ s, in S(S+1)/2 pair tables.
[[nodiscard]] inline std::size_t pair_index(std::size_t r, std::size_t s, std::size_t n_species) {
  if (r > s) std::swap(r, s);
  return r * n_species - r * (r + 1) / 2 + s;
}

class Integrator {
 public:
  virtual ~Integrator();
  /// Advances the state by `steps` steps of the scene's dt.
  virtual void advance(std::int64_t steps) = 0;
  /// Tells the engine that velocities were changed from outside (a kick).
  virtual void velocities_changed() {}
  /// Makes the positions (and Malliavin weights) of state() exact. An engine may stream them
  /// lazily between reads (homogeneous DSMC's bridge, driving.hpp): whoever reads them after
  /// advance() calls this first; the run driver does before a frame and a kick.
  virtual void settle_positions() {}
  /// One line describing the engine's set-up (cells, majorants, …) for the run summary.
  [[nodiscard]] virtual std::string describe() const = 0;

  [[nodiscard]] ParticleState& state() { return m_state; }
  [[nodiscard]] const ParticleState& state() const { return m_state; }
  [[nodiscard]] const EngineCounters& counters() const { return m_counters; }
  [[nodiscard]] Driving& driving() { return *m_driving; }

 protected:
  Integrator(ParticleState state, std::unique_ptr<Driving> driving);
  ParticleState m_state;
  std::unique_ptr<Driving> m_driving;
  EngineCounters m_counters;
};

// The engines themselves and the factory that picks one: granfd/simulate/engines.hpp.

}  // namespace granfd
