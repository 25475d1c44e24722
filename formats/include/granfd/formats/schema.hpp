#pragma once
// granfd's own part of an H5MD file (/parameters/granfd, the perturbation markers, the Malliavin
// weights; docs/file-format.md), versioned by the integer attribute /parameters/granfd
// schema_version, so that a reader decides by the version what a layout means instead of by
// the date a file was written:
//   1  (no attribute; files before 2026-12-16): markers under /observables/perturbation, the box
//      as fixed edges; still read, `import` rewrites it;
//   2  (no attribute; 2026-12-16 … 2026-12-24): markers under /parameters/granfd/perturbation;
//      run parameters' seven numbers as one positional dataset physics/scalars
//      {d, n, φ, ξ0², ζ, T_b, γ};
//   3  (written since): the attribute itself, and the run parameters' numbers as named attributes
//      of /parameters/granfd/physics (dimension, number_density, packing_fraction, xi0_squared,
//      zeta, bath_temperature, bath_gamma).
// A file of a newer version than the reader knows is refused, naming both.
namespace granfd {

inline constexpr int granfd_schema_version = 3;

}  // namespace granfd
