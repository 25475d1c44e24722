#pragma once
// The H5MD `unit` strings of granfd's reduced units (H5MD units module, system "reduced"): σ, m
// and τ are the scene's units of length, mass and time (σ = 1 is the default diameter), k_B = 1.
// A unit string is a space-separated product of symbols with signed powers ("sigma tau-1").
//
// The particle group's position, velocity, their time and the box edges carry no unit attribute:
// MDAnalysis' H5MD reader (2.4) refuses to open a file whose unit strings it does not know, and it
// knows no reduced units; without them it opens the file with convert_units=False
// (docs/file-format.md, "Other readers").
namespace granfd::units {

inline constexpr const char* time = "tau";
inline constexpr const char* length = "sigma";
inline constexpr const char* mass = "m";
inline constexpr const char* velocity = "sigma tau-1";
inline constexpr const char* energy = "m sigma+2 tau-2";  ///< also a temperature, k_B = 1
inline constexpr const char* force = "m sigma tau-2";

}  // namespace granfd::units
