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

/// Random non-overlapping-free initial state for DSMC (uniform positions), Maxwell velocities at
/// the scene's initial temperature with zero total momentum; species in blocks; or the last frame
/// of the scene's initial_state file.
[[nodiscard]] ParticleState initial_state(const Scene& scene, std::uint64_t realization);

}  // namespace granfd
