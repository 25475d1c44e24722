#pragma once
// Reading a run's /observables back in tests.
#include <filesystem>

#include "granfd/core/estimate.hpp"

namespace granfd::test {

/// Collisions per particle per unit time (2 particles per collision) from /observables/collisions,
/// interval by interval, with the error of its time average.
Estimate collision_frequency(const std::filesystem::path& file, std::size_t n_particles);
/// Collisions of one species pair (column `pair` of /observables/collisions) per particle of a
/// species of `n_particles` that takes part in each once (a pair of two species), per unit time.
Estimate pair_collision_frequency(const std::filesystem::path& file, std::size_t pair, std::size_t n_particles);

}  // namespace granfd::test
