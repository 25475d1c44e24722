// Test particles (scene.hpp: the tracer limit): the gas does not feel them, they never meet, they
// collide at the gas's Boltzmann rate and, when elastic, reach the bath's temperature; the box's
// density leaves them out (the kinetic theory's: tests/analyze/test_kinetic_theory.cpp; the
// scene's refusals: tests/simulate/test_scene.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "../formats/synthetic.hpp"
#include "../sigma.hpp"
#include "granfd/simulate/engines.hpp"
#include "granfd/simulate/run.hpp"
#include "granfd/simulate/scene.hpp"
#include "observables.hpp"

namespace granfd {

namespace {

// A gas of 400 (m = 1) and `tracers` test particles of mass 3; restitution, thermostat and time
// as given.
std::string gas_and_tracers(const std::string& method, std::size_t tracers, const std::string& alpha,
                            const std::string& thermostat, const std::string& time, bool coupled = false) {
  return "method = \"" + method + "\"\nseed = 31\nmeasurements = [\"temperature\"]\n[box]\nnumber_density = 0.05\n" +
         "[[species]]\nname = \"gas\"\ncount = 400\nmass = 1.0\n[[species]]\nname = \"tracer\"\ncount = " +
         std::to_string(tracers) + "\nmass = 3.0\ncoupled = " + (coupled ? "true" : "false") +
         "\ntest_particles = true\n[restitution]\n" + alpha + "\n[thermostat]\n" + thermostat + "\n[time]\n" + time +
         "\n[output]\ninterval = 5.0\n";
}

// Σ ½ m v² and Σ m v over the particles of species s.
double energy_of(const ParticleState& st, std::size_t s) { return st.kinetic_energy(s); }
std::vector<double> momentum_of(const ParticleState& st, std::size_t s) {
  const auto d = static_cast<std::size_t>(st.dimension);
  std::vector<double> p(d, 0.0);
  for (std::size_t i = st.species_begin[s]; i < st.species_begin[s + 1]; ++i)
    for (std::size_t a = 0; a < d; ++a) p[a] += st.mass[i] * st.velocity[i * d + a];
  return p;
}

}  // namespace

TEST(TestParticles, TheGasDoesNotFeelThemAndTheyNeverMeet) {
  // No driving, the gas elastic, the tracers very inelastic with it: the gas keeps its energy and
  // momentum to rounding while the tracers' energy changes, and the balance counts that change.
  for (const char* method : {"dsmc-homogeneous", "dsmc-cells"}) {
    const Scene scene = parse_scene(gas_and_tracers(method, 100, "gas-gas = 1.0\ngas-tracer = 0.3\ntracer-tracer = 0.5",
                                                    "kind = \"none\"", "dt = 0.05\nproduction = 200"),
                                    std::string("untouched_") + method);
    auto engine = make_integrator(scene, initial_state(scene, 0), 0);
    const ParticleState& st = engine->state();
    const double gas0 = energy_of(st, 0), tracers0 = energy_of(st, 1);
    const auto p0 = momentum_of(st, 0);
    engine->advance(4000);
    const auto& c = engine->counters();
    EXPECT_GT(c.collisions[1], 1000U) << method;  // pairs: gas-gas, gas-tracer, tracer-tracer
    EXPECT_EQ(c.collisions[2], 0U) << method;
    EXPECT_NEAR(energy_of(st, 0), gas0, 1e-10 * gas0) << method;
    const auto p1 = momentum_of(st, 0);
    for (std::size_t a = 0; a < p0.size(); ++a)
      EXPECT_NEAR(p1[a], p0[a], 1e-12 * std::sqrt(2.0 * gas0 * 400.0)) << method << " axis " << a;
    const double tracers1 = energy_of(st, 1);
    EXPECT_GT(std::abs(tracers1 - tracers0), 0.1 * tracers0) << method;
    EXPECT_NEAR(tracers1 - tracers0, -c.energy_dissipated, 1e-10 * (gas0 + tracers0)) << method;
  }
}

TEST(TestParticles, CollideAtTheGasRateAndReachTheBathTemperature) {
  // Everything elastic, the gas held at T_b by a bath, the tracers not coupled: every particle is
  // Maxwellian at T_b, and each tracer meets the gas at ν = n_gas β σ ⟨g⟩, ⟨g⟩ = √(π T/(2 m_red))
  // (d = 2, β = 2), n_gas the scene's density (the 200 tracers do not count in it).
  const double T = 1.5, n_gas = 0.05, m_red = 3.0 / 4.0;
  const auto text =
      gas_and_tracers("dsmc-homogeneous", 200, "all = 1.0", "kind = \"heat-bath\"\ntemperature = 1.5\ngamma = 0.05",
                      "dt = 0.02\nequilibration = 20\nproduction = 1000");
  const Scene scene = parse_scene(text, "bath_tracers");
  EXPECT_DOUBLE_EQ(scene.volume(), 400.0 / n_gas);
  EXPECT_DOUBLE_EQ(scene.number_density(), n_gas);
  const auto s = run_realization(scene, 0, test::temp_path("bath_tracers.h5"));
  const Estimate nu = test::pair_collision_frequency(s.output, 1, 200);
  const double exact = n_gas * 2.0 * 1.0 * std::sqrt(std::numbers::pi * T / (2.0 * m_red));
  EXPECT_WITHIN_SIGMA(nu, exact, 4);
  EXPECT_EQ(s.pair_collisions[2], 0U);
  EXPECT_WITHIN_SIGMA(s.species[0].temperature, T, 4);
  EXPECT_WITHIN_SIGMA(s.species[1].temperature, T, 4);
  std::cout << "gas-tracer collisions per tracer " << nu.value << " ± " << nu.error << ", Boltzmann " << exact
            << "; T_tracer " << s.species[1].temperature.value << " ± " << s.species[1].temperature.error << '\n';
}

TEST(TestParticles, ALoneParticleCollidesWithoutMemory) {
  // One tracer among point particles (σ = 0: the gas never collides with itself), both under the
  // bath: every candidate is the tracer's. Its candidates per step must be independent draws: with
  // the fractional candidates carried from step to step they came every 1/λ steps exactly (λ the
  // candidates per step), and the bath, acting between them, left a coupled tracer 2.5 % cooler
  // than as many test particles (Fig. 6 A).
  const std::string text = R"(method = "dsmc-homogeneous"
seed = 41
measurements = ["temperature"]
[box]
number_density = 0.1
[[species]]
name = "gas"
count = 500
mass = 1.0
diameter = 0.0
[[species]]
name = "tracer"
count = 1
mass = 1.0
diameter = 2.0
[restitution]
all = 0.4
[thermostat]
kind = "heat-bath"
temperature = 1.0
gamma = 0.05
[time]
dt = 0.05
production = 1
)";
  const Scene scene = parse_scene(text, "lone_tracer");
  auto engine = make_integrator(scene, initial_state(scene, 0), 0);
  // Each step's candidate count: with λ < 1 a Bernoulli draw if memoryless, so that two steps in a
  // row both have one (λ² of the pairs of steps) as often as chance says; with the carry, never.
  const std::int64_t steps = 100000;
  std::vector<std::uint64_t> candidates;
  std::uint64_t seen = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    engine->advance(1);
    const std::uint64_t now = engine->counters().candidates;
    candidates.push_back(now - seen);
    seen = now;
  }
  const double lambda = static_cast<double>(seen) / static_cast<double>(steps);
  ASSERT_LT(lambda, 0.5);
  std::size_t more_than_one = 0, in_a_row = 0;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    more_than_one += candidates[k] > 1 ? 1 : 0;
    if (k > 0) in_a_row += candidates[k] > 0 && candidates[k - 1] > 0 ? 1 : 0;
  }
  EXPECT_EQ(more_than_one, 0U);  // λ < 1: 0 or 1 a step
  // The adapted majorant moves λ by a few % between adaptations, which raises λ² by less than
  // a tenth of the bound's 4σ (σ² ≈ the Poisson count's mean).
  const double expected = lambda * lambda * static_cast<double>(steps - 1);
  std::cout << lambda << " candidates per step, " << in_a_row
            << " pairs of steps in a row with one (chance: " << expected << ")\n";
  EXPECT_NEAR(static_cast<double>(in_a_row), expected, 4.0 * std::sqrt(expected));
}

}  // namespace granfd
