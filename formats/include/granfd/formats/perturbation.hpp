#pragma once
// Markers of the perturbations a run applied, stored in the file (module granfd_perturbation) so
// that an analysis needs nothing but the file. Symbols as in Barrat, Loreto & Puglisi.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace granfd {

/// One switch-on interval of the drag: F_i = γ_i ξ e_x on the tagged particles for
/// step_on ≤ step < step_off, with fresh signs γ_i = ±1 (Σ γ_i = 0 where the count allows).
struct DragSegment {
  std::int64_t step_on = 0;
  double time_on = 0.0;
  std::int64_t step_off = -1;  ///< -1 while the segment is still on (the run ended with it)
  double time_off = 0.0;
  std::vector<std::int8_t> sign;  ///< γ_i per tagged particle, in the order of DragMarkers::tagged
};

/// Drag for the mobility χ_s(t) = (1/ξ) ⟨γ_i (x_i(t'+t) − x_i(t'))⟩.
struct DragMarkers {
  std::vector<std::int64_t> tagged;  ///< particle indices (rows of the particle group)
  std::vector<double> force;         ///< ξ e_x: the force vector on a particle of sign +1, [d]
  std::vector<DragSegment> segments;
  /// The tagged particles of each of n_species species, given the species of every particle.
  [[nodiscard]] std::vector<std::size_t> tagged_per_species(const std::vector<std::int32_t>& species,
                                                            std::size_t n_species) const {
    std::vector<std::size_t> count(n_species, 0);
    for (const auto i : tagged) ++count[static_cast<std::size_t>(species[static_cast<std::size_t>(i)])];
    return count;
  }
};

/// One impulsive staggered kick at t_k: v_y,i += γ_i ξ cos(k_x x_i) / m_i, k_x = 2π n_k / L_x.
struct Kick {
  std::int64_t step = 0;
  double time = 0.0;              ///< t_k
  double amplitude = 0.0;         ///< ξ
  std::int32_t mode = 1;          ///< n_k
  std::vector<std::int8_t> sign;  ///< γ_i for every particle, [N]
};

/// The kicks of a run, with the axis kicked (y = 1) and the axis of the wave vector (x = 0).
struct KickMarkers {
  int kick_axis = 1;
  int wave_axis = 0;
  std::vector<Kick> kicks;
};

struct PerturbationMarkers {
  /// The group that holds them in the file read: /parameters/granfd/perturbation (older granfd
  /// files: /observables/perturbation), for messages.
  std::string location = "/parameters/granfd/perturbation";
  bool has_drag = false;
  DragMarkers drag;
  bool has_kicks = false;
  KickMarkers kick;
  /// Declared by a perturbation protocol (protocol_file.hpp), not read from the file: the frame
  /// at a kick then shows the velocities just after it, as in granfd's own runs.
  bool from_protocol = false;
};

}  // namespace granfd
