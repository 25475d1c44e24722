// The Gaussian kinetic theory of the stationary partial temperatures.
#include <gtest/gtest.h>

#include "granfd/analyze/kinetic_theory.hpp"

namespace granfd {

namespace {
KineticTheoryInput mixture(double n, double xi0_squared, std::vector<std::vector<double>> alpha, double m2) {
  KineticTheoryInput in;
  in.number_density = {n / 2, n / 2};
  in.mass = {1.0, m2};
  in.physics.method = "dsmc-homogeneous";
  in.physics.dimension = 2;
  in.physics.diameter = {1.0, 1.0};
  in.physics.coupled = {1, 1};
  in.physics.alpha = std::move(alpha);
  in.physics.thermostat = "white-noise";
  in.physics.xi0_squared = xi0_squared;
  return in;
}
}  // namespace

TEST(KineticTheory, PaperFigure1aMixture) {
  // Reference: the same balance solved independently (Python, Newton to 1e-14) for α11 = 0.3,
  // α12 = 0.5, α22 = 0.7, m2 = 3, x1 = x2, n = 0.1, ξ0² = 0.01: T1 = 0.2421105, T2 = 0.5535571.
  const auto T = gaussian_temperatures(mixture(0.1, 0.01, {{0.3, 0.5}, {0.5, 0.7}}, 3.0));
  ASSERT_TRUE(T);
  EXPECT_NEAR((*T)[0], 0.2421105, 1e-7);
  EXPECT_NEAR((*T)[1], 0.5535571, 1e-7);
}

TEST(KineticTheory, RatioIndependentOfNoiseAndDensity) {
  const auto a = gaussian_temperatures(mixture(0.1, 0.01, {{0.7, 0.8}, {0.8, 0.9}}, 3.0));
  const auto b = gaussian_temperatures(mixture(0.4, 0.2, {{0.7, 0.8}, {0.8, 0.9}}, 3.0));
  ASSERT_TRUE(a && b);
  EXPECT_NEAR((*a)[1] / (*a)[0], (*b)[1] / (*b)[0], 1e-9);
  EXPECT_NEAR((*a)[1] / (*a)[0], 1.5834256, 1e-6);  // same independent solution
}

TEST(KineticTheory, ElasticMixtureUnderAHeatBathIsAtTheBathTemperature) {
  auto in = mixture(0.2, 0.0, {{1.0, 1.0}, {1.0, 1.0}}, 4.0);
  in.physics.thermostat = "heat-bath";
  in.physics.bath_temperature = 1.7;
  in.physics.bath_gamma = 0.3;
  const auto T = gaussian_temperatures(in);
  ASSERT_TRUE(T);
  EXPECT_NEAR((*T)[0], 1.7, 1e-10);
  EXPECT_NEAR((*T)[1], 1.7, 1e-10);
}

TEST(KineticTheory, UndrivenOrThreeDimensionalIsNotClaimed) {
  auto in = mixture(0.1, 0.01, {{0.9, 0.9}, {0.9, 0.9}}, 2.0);
  in.physics.coupled = {0, 0};
  EXPECT_FALSE(gaussian_temperatures(in));
  in.physics.coupled = {1, 1};
  in.physics.dimension = 3;
  EXPECT_FALSE(gaussian_temperatures(in));
}

TEST(KineticTheory, LeavesTestParticlesOut) {
  // The gas's temperature is that of the gas alone, whatever the tracers' number; the tracers'
  // is the limit of a single tracer (its density → 0).
  auto input = [](double n_tracer, int test) {
    KineticTheoryInput in;
    in.number_density = {0.1, n_tracer};
    in.mass = {1.0, 4.0};
    in.physics.method = "dsmc-homogeneous";
    in.physics.thermostat = "heat-bath";
    in.physics.bath_temperature = 1.0;
    in.physics.bath_gamma = 0.05;
    in.physics.diameter = {1.0, 1.0};
    in.physics.coupled = {1, 0};
    in.physics.test_particles = {0, test};
    in.physics.alpha = {{0.7, 0.7}, {0.7, 0.7}};
    return in;
  };
  const auto many = gaussian_temperatures(input(0.1, 1));
  const auto few = gaussian_temperatures(input(1e-9, 0));
  ASSERT_TRUE(many && few);
  EXPECT_NEAR((*many)[0], (*few)[0], 1e-8);
  EXPECT_NEAR((*many)[1], (*few)[1], 1e-8);
  const auto physical = gaussian_temperatures(input(0.1, 0));  // as many real tracers: they cool the gas
  ASSERT_TRUE(physical);
  EXPECT_GT(std::abs((*physical)[0] - (*many)[0]), 1e-3);
}

}  // namespace granfd
