// The correction of temperatures measured relative to the centre of mass.
#include <gtest/gtest.h>

#include "granfd/core/error.hpp"
#include "granfd/core/peculiar_temperature.hpp"

namespace granfd {

TEST(PeculiarTemperature, OneSpeciesLosesOneShareOfDegreesOfFreedom) {
  // One species of N: E[raw] = (1 − 1/N) T, so the correction is N/(N − 1).
  const auto c = peculiar_temperature_correction({10}, {2.0});
  ASSERT_EQ(c.size(), 1U);
  EXPECT_DOUBLE_EQ(c[0], 10.0 / 9.0);
}

TEST(PeculiarTemperature, InverseOfTheBiasMatrix) {
  const std::vector<std::size_t> N{5, 3};
  const std::vector<double> m{1.0, 4.0};
  const auto c = peculiar_temperature_correction(N, m);
  const double M = 5 * 1.0 + 3 * 4.0;
  double A[4];
  for (int s = 0; s < 2; ++s)
    for (int r = 0; r < 2; ++r) A[2 * s + r] = (s == r ? 1 - 2 * m[s] / M : 0.0) + m[s] * static_cast<double>(N[r]) * m[r] / (M * M);
  for (int s = 0; s < 2; ++s)
    for (int r = 0; r < 2; ++r) {
      double product = 0;
      for (int k = 0; k < 2; ++k) product += c[2 * s + k] * A[2 * k + r];
      EXPECT_NEAR(product, s == r ? 1.0 : 0.0, 1e-14);
    }
  // One particle: A = 0, no temperature relative to the centre of mass.
  EXPECT_THROW((void)peculiar_temperature_correction({1}, {2.0}), StateError);
}

TEST(PeculiarTemperature, TestParticlesAreOutsideTheCentreOfMass) {
  // A gas of 10 and test particles: the gas's correction is that of the gas alone, the test
  // particles' temperature is taken as it is.
  const auto c = peculiar_temperature_correction({10, 4}, {2.0, 5.0}, {0, 1});
  ASSERT_EQ(c.size(), 4U);
  EXPECT_DOUBLE_EQ(c[0], 10.0 / 9.0);
  EXPECT_DOUBLE_EQ(c[1], 0.0);
  EXPECT_DOUBLE_EQ(c[2], 0.0);
  EXPECT_DOUBLE_EQ(c[3], 1.0);
}

}  // namespace granfd
