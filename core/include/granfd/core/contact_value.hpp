#pragma once
// The pair correlation of hard disks at contact, χ(φ), in Henderson's form (Mol. Phys. 30, 971
// (1975)): χ = (1 − 7φ/16)/(1 − φ)², the Enskog factor of the collision frequency 2nσχ√(πT/m)
// (d = 2). Within 10⁻³ of the exact value at φ = 0.1. The one place it is written: the EDMD
// engine's collapse bound, the kinetic theory and the tests use it.
namespace granfd {

[[nodiscard]] constexpr double henderson_contact_value(double packing_fraction) {
  return (1.0 - 7.0 * packing_fraction / 16.0) / ((1.0 - packing_fraction) * (1.0 - packing_fraction));
}

}  // namespace granfd
