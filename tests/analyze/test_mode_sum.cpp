// The mode sum against a closed form: for S_⊥(n) − 1 = A/n² and a constant ν (the interpolation
// is exact for them), ΔD = (Σ m T)/(d M²) · A/((ν + D) k₁²) · Σ_{0<|n|≤4} 1/|n|⁴, the lattice sum
// counted here by its own loop; and its error from its inputs'.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "granfd/analyze/mode_sum.hpp"

namespace granfd {

namespace {

double lattice_sum_inverse_fourth(int d, int r) {
  double sum = 0;
  if (d == 2) {
    for (int x = -r; x <= r; ++x)
      for (int y = -r; y <= r; ++y)
        if (const int n2 = x * x + y * y; n2 > 0 && n2 <= r * r) sum += 1.0 / (n2 * n2);
  } else {
    for (int x = -r; x <= r; ++x)
      for (int y = -r; y <= r; ++y)
        for (int z = -r; z <= r; ++z)
          if (const int n2 = x * x + y * y + z * z; n2 > 0 && n2 <= r * r) sum += 1.0 / (n2 * n2);
  }
  return sum;
}

}  // namespace

TEST(ModeSum, EqualsTheClosedFormForShearModesOfOneOverKSquared) {
  for (int d : {2, 3}) {
    ModeSumInput in;
    in.dimension = d, in.box = 100.0, in.momentum_variance = 1000 * 0.4, in.total_mass = 2000.0;
    const double A = 3.4, nu = 1.8;
    for (int n = 1; n <= 4; ++n) in.transverse.emplace_back(1 + A / (n * n), 0.0), in.viscosity.emplace_back(nu, 0.0);
    const Estimate D(1.5, 0.0), T(0.25, 0.0), mu(8.0, 0.0);
    const double k1 = 2 * std::numbers::pi / in.box;
    // Each vector's (S − 1)/((ν + D)k²) = A/((ν + D) k₁² |n|⁴).
    const double exact = in.momentum_variance / (d * in.total_mass * in.total_mass) * A /
                         ((nu + D.value) * k1 * k1) * lattice_sum_inverse_fourth(d, 4) / (T.value * mu.value);
    const Estimate e = mode_sum_excess(in, D, T, mu);
    EXPECT_NEAR(e.value, exact, 1e-9 * exact) << "d = " << d;
    EXPECT_EQ(e.error, 0.0);
  }
}

TEST(ModeSum, ItsErrorComesFromItsInputs) {
  ModeSumInput in;
  in.dimension = 2, in.box = 100.0, in.momentum_variance = 400, in.total_mass = 2000;
  for (int n = 1; n <= 4; ++n) in.transverse.emplace_back(1 + 3.0 / (n * n), 0.0), in.viscosity.emplace_back(2.0, 0.0);
  const Estimate D(1.5, 0.0), T(0.25, 0.0), mu(8.0, 0.0);
  const double base = mode_sum_excess(in, D, T, mu).value;
  // S_⊥(k_min) − 1 by 10 % (most of the sum: the four shortest vectors) moves it by under 10 %;
  // an error on μ of 1 % gives the result 1 %.
  in.transverse[0].error = 0.3;
  const Estimate withS = mode_sum_excess(in, D, T, mu);
  EXPECT_GT(withS.error, 0.05 * base);
  EXPECT_LT(withS.error, 0.1 * base);
  in.transverse[0].error = 0;
  EXPECT_NEAR(mode_sum_excess(in, D, T, Estimate(8.0, 0.08)).error, 0.01 * base, 1e-6 * base);
  // No modes above equipartition: nothing to add.
  for (auto& s : in.transverse) s.value = 1.0;
  EXPECT_EQ(mode_sum_excess(in, D, T, mu).value, 0.0);
}

}  // namespace granfd
