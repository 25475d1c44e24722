#pragma once
// The engine a scene asks for, and the state a run starts from. Apart from the interface
// (integrator.hpp), so that the interface knows no engine and each engine only the interface.
#include <cstdint>
#include <memory>

#include "granfd/simulate/integrator.hpp"
#include "granfd/simulate/particle_state.hpp"
#include "granfd/simulate/scene.hpp"

namespace granfd {

/// The engine a scene asks for, on an initial state, with streams from (seed, realization).
[[nodiscard]] std::unique_ptr<Integrator> make_integrator(const Scene& scene, ParticleState initial,
                                                          std::uint64_t realization);

/// The state a run starts from (initial_state.cpp): species in blocks; positions uniform in the
/// box (DSMC) or placed without overlaps (EDMD: random sequential addition, a shuffled hexagonal
/// lattice when that jams, from its own stream, StreamPurpose::placement); Maxwell velocities at
/// the scene's initial temperature with zero total momentum. Or the last frame of the scene's
/// initial_state file.
[[nodiscard]] ParticleState initial_state(const Scene& scene, std::uint64_t realization);

}  // namespace granfd
