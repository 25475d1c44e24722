#pragma once
// The simulation box: orthorhombic, each axis periodic or open. Reduced units (σ = 1).
#include <cstddef>
#include <vector>

namespace granfd {

struct Box {
  int dimension = 0;           ///< d
  std::vector<double> edges;   ///< L_a, a = 0…d-1; empty when no axis is periodic
  std::vector<bool> periodic;  ///< per axis

  [[nodiscard]] bool any_periodic() const {
    for (bool p : periodic) {
      if (p) return true;
    }
    return false;
  }
  /// Volume (area in d = 2) Π L_a; 0 when the box has no edges.
  [[nodiscard]] double volume() const {
    if (edges.empty()) return 0.0;
    double v = 1.0;
    for (double l : edges) v *= l;
    return v;
  }
};

}  // namespace granfd
