#pragma once
// What each engine can simulate, in one table: the scene parser checks a scene against it, the
// initial state places disks by it, the kinetic theory takes its contact value from it, and the
// engine conformance suite runs over it. A new engine is a new row here (and its class in
// simulate/); nothing else spells out which method allows what.
#include <array>
#include <string_view>

#include "granfd/core/contact_value.hpp"
#include "granfd/core/vocabulary.hpp"

namespace granfd {

struct MethodTraits {
  Method method;
  int max_dimension;            ///< d ≤ this (the DSMC engines are generic in d; the EDMD is 2-D)
  double max_packing_fraction;  ///< φ ≤ this
  std::string_view packing_reason;  ///< why, said with the limit ("" when the limit speaks for itself)
  bool has_cells;               ///< [box] cell_size and avoid_repeat_collisions mean something
  bool point_particles;         ///< diameter 0 and test particles are allowed (contacts are drawn, not geometric)
  bool hard_core;               ///< disks are placed without overlap and never overlap after
  bool enskog_contact_value;    ///< the collision frequency carries χ(φ) (Henderson), not χ = 1
  /// Collisions conserve momentum where they happen (partners are neighbours): long-wavelength
  /// shear modes exist, and can make D/μ differ from T (analyze's currents, mode_sum.hpp).
  bool local_momentum_conservation;
};

inline constexpr std::array<MethodTraits, 3> method_traits{{
    {Method::dsmc_homogeneous, 3, 0.9, " (a dilute-gas method; hard disks jam near 0.9)", false, true, false, false,
     false},
    {Method::dsmc_cells, 3, 0.9, " (a dilute-gas method; hard disks jam near 0.9)", true, true, false, false, true},
    // φ ≤ 0.5: beyond, inelastic collapse and the crystal are what an EDMD run would show.
    {Method::edmd, 2, 0.5, "", false, false, true, true, true},
}};

[[nodiscard]] constexpr const MethodTraits& traits_of(Method m) {
  for (const auto& t : method_traits)
    if (t.method == m) return t;
  return method_traits[0];  // unreachable: every Method has a row (checked below)
}

/// The pair correlation at contact the method's collision frequency carries: Henderson's χ(φ)
/// for geometric contacts, 1 for molecular chaos (DSMC).
[[nodiscard]] constexpr double contact_value(Method m, double packing_fraction) {
  return traits_of(m).enskog_contact_value ? henderson_contact_value(packing_fraction) : 1.0;
}

static_assert(method_traits.size() == method_names.size(), "every method has its traits");

}  // namespace granfd
