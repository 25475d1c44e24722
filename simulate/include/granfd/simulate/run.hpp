#pragma once
// One realization of a scene, from initial state to output file: equilibration (nothing
// written), then production with the perturbations and the fields the measurements need.
// At a step where several things happen the order is: new drag segment, kick, frame, observables
// (so a frame at a kick time t_k shows the velocities just after the kick: R_s(0) = 1/(2m_s)).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "granfd/core/estimate.hpp"
#include "granfd/formats/fields.hpp"
#include "granfd/simulate/scene.hpp"

namespace granfd {

struct SpeciesSummary {
  std::string name;
  std::size_t count = 0;
  double mass = 0.0;
  Estimate temperature;  ///< time average of T_s over the production observables, blocking error
};

struct RunSummary {
  std::filesystem::path output;
  std::size_t realization = 0;
  std::size_t frames = 0;
  FieldSet fields;
  std::string engine;            ///< the engine's own description
  std::uint64_t collisions = 0;  ///< during production
  std::vector<std::uint64_t> pair_collisions;
  double wall_seconds = 0.0;           ///< equilibration + production
  double collisions_per_second = 0.0;  ///< all collisions / wall time
  double energy_injected = 0.0;        ///< during production
  double energy_dissipated = 0.0;      ///< during production
  std::vector<SpeciesSummary> species;
};

/// Called now and then with the fraction done in [0, 1].
using Progress = std::function<void(double)>;

/// About how many bytes one realization's trajectory takes: its frames' fields (the measurements'
/// and images with positions, uncompressed), before any deflate.
[[nodiscard]] std::uintmax_t planned_trajectory_bytes(const Scene& scene);

/// Runs realization `realization` of `scene` into `output`.
RunSummary run_realization(const Scene& scene, std::size_t realization, const std::filesystem::path& output,
                           const Progress& progress = {});

}  // namespace granfd
