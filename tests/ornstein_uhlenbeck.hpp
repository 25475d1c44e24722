#pragma once
// The exact answers of a free Ornstein–Uhlenbeck particle, m dv = −γ v dt + √(2γT) dW, a = γ/m,
// in d = 2 (per particle, summed over both axes), that the validation tests compare against.
#include <cmath>

namespace granfd::test::ou {

/// ⟨|Δr(τ)|²⟩ = 2d (T/m)/a² (aτ − 1 + e^{−aτ}), d = 2.
inline double msd(double tau, double T, double m, double a) {
  return 2.0 * (T / m) / (a * a) * (a * tau - 1.0 + std::exp(-a * tau));
}

/// The mobility χ(τ) = [τ − (1 − e^{−aτ})/a]/γ: the mean displacement per unit force.
inline double chi(double tau, double a, double gamma) { return (tau - (1.0 - std::exp(-a * tau)) / a) / gamma; }

}  // namespace granfd::test::ou
