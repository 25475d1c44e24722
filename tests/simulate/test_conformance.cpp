// What every engine must do, the same test for each (every row of core/method_traits.hpp): the
// conservation laws and the energy bookkeeping of its collisions, the exact answers of
// equilibrium (equipartition under a heat bath, the Boltzmann/Enskog collision rate),
// determinism by seed, and the perturbation markers written as scheduled.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "../formats/synthetic.hpp"
#include "../sigma.hpp"
#include "granfd/core/method_traits.hpp"
#include "granfd/core/estimate.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/simulate/engines.hpp"
#include "granfd/simulate/run.hpp"
#include "granfd/simulate/scene.hpp"
#include "observables.hpp"

namespace granfd {

namespace {

class Conformance : public ::testing::TestWithParam<Method> {
 protected:
  // A two-species scene for the engine under test: disks of σ = 1 at packing fraction φ.
  [[nodiscard]] std::string scene(std::size_t n_a, std::size_t n_b, double m_b, const std::string& alpha,
                                  const std::string& thermostat, const std::string& time, double phi = 0.05,
                                  const std::string& extra = "") const {
    return std::string("method = \"") + method_name() + "\"\nseed = 29\n" + extra +
           "\n[box]\npacking_fraction = " + std::to_string(phi) + "\n[[species]]\nname = \"A\"\ncount = " +
           std::to_string(n_a) + "\nmass = 1.0\n[[species]]\nname = \"B\"\ncount = " + std::to_string(n_b) +
           "\nmass = " + std::to_string(m_b) + "\n[restitution]\n" + alpha + "\n[thermostat]\n" + thermostat +
           "\n[time]\n" + time + "\n";
  }
  [[nodiscard]] static std::string method_name() { return std::string(name_of(GetParam())); }
  [[nodiscard]] std::string name(const std::string& what) const {
    std::string n = method_name() + "_" + what;
    for (char& c : n)
      if (c == '-') c = '_';
    return n;
  }
};

double kinetic_energy(const ParticleState& s) {
  double e = 0;
  for (std::size_t k = 0; k < s.species_begin.size() - 1; ++k) e += s.kinetic_energy(k);
  return e;
}

std::vector<double> momentum(const ParticleState& s) {
  const auto d = static_cast<std::size_t>(s.dimension);
  std::vector<double> p(d, 0.0);
  for (std::size_t i = 0; i < s.n; ++i)
    for (std::size_t a = 0; a < d; ++a) p[a] += s.mass[i] * s.velocity[i * d + a];
  return p;
}

std::uint64_t collisions(const EngineCounters& c) {
  std::uint64_t n = 0;
  for (auto k : c.collisions) n += k;
  return n;
}

}  // namespace

TEST_P(Conformance, ElasticCollisionsConserveEnergyAndMomentum) {
  const Scene s = parse_scene(scene(100, 100, 3.0, "all = 1.0", "kind = \"none\"", "dt = 0.05\nproduction = 50"),
                              name("elastic"));
  auto engine = make_integrator(s, initial_state(s, 0), 0);
  const double e0 = kinetic_energy(engine->state());
  const auto p0 = momentum(engine->state());
  engine->advance(1000);
  EXPECT_GT(collisions(engine->counters()), 500U);
  EXPECT_NEAR(kinetic_energy(engine->state()), e0, 1e-10 * e0);
  const auto p1 = momentum(engine->state());
  const double scale = std::sqrt(2.0 * e0 * 400.0);  // Σ m|v| ≤ √(2E Σm)
  for (std::size_t a = 0; a < p0.size(); ++a) EXPECT_NEAR(p1[a], p0[a], 1e-12 * scale) << "axis " << a;
  EXPECT_DOUBLE_EQ(engine->counters().energy_dissipated, 0.0);
}

TEST_P(Conformance, InelasticCollisionsDissipateWhatTheyCount) {
  const Scene s = parse_scene(
      scene(100, 100, 3.0, "AA = 0.6\nAB = 0.7\nBB = 0.8", "kind = \"none\"", "dt = 0.05\nproduction = 20"),
      name("inelastic"));
  auto engine = make_integrator(s, initial_state(s, 0), 0);
  const double e0 = kinetic_energy(engine->state());
  const auto p0 = momentum(engine->state());
  engine->advance(400);
  const double e1 = kinetic_energy(engine->state());
  EXPECT_GT(collisions(engine->counters()), 100U);
  EXPECT_LT(e1, e0);
  EXPECT_NEAR(e0 - e1, engine->counters().energy_dissipated, 1e-10 * e0);
  const auto p1 = momentum(engine->state());
  for (std::size_t a = 0; a < p0.size(); ++a) EXPECT_NEAR(p1[a], p0[a], 1e-12 * std::sqrt(2.0 * e0 * 400.0));
}

TEST_P(Conformance, TheEnergyBalanceClosesUnderDriving) {
  // White noise with ζ = 0 (its centre-of-mass removal counted as driving): ΔE = injected − dissipated.
  const Scene s = parse_scene(scene(100, 100, 3.0, "AA = 0.6\nAB = 0.7\nBB = 0.8",
                                    "kind = \"white-noise\"\nxi0_squared = 0.05", "dt = 0.05\nproduction = 50"),
                              name("balance"));
  auto engine = make_integrator(s, initial_state(s, 0), 0);
  const double e0 = kinetic_energy(engine->state());
  engine->advance(1000);
  const auto& c = engine->counters();
  EXPECT_GT(c.energy_injected, 0.0);
  EXPECT_GT(c.energy_dissipated, 0.0);
  EXPECT_NEAR(kinetic_energy(engine->state()) - e0, c.energy_injected - c.energy_dissipated,
              1e-10 * (c.energy_injected + c.energy_dissipated + e0));
}

TEST_P(Conformance, ASeedAndARealizationFixTheTrajectory) {
  const Scene s = parse_scene(scene(100, 100, 3.0, "all = 0.8", "kind = \"white-noise\"\nxi0_squared = 0.05",
                                    "dt = 0.05\nproduction = 10"),
                              name("seeded"));
  auto a = make_integrator(s, initial_state(s, 0), 0);
  auto b = make_integrator(s, initial_state(s, 0), 0);
  auto other = make_integrator(s, initial_state(s, 1), 1);
  a->advance(200), b->advance(200), other->advance(200);
  EXPECT_EQ(a->state().position, b->state().position);
  EXPECT_EQ(a->state().velocity, b->state().velocity);
  EXPECT_NE(a->state().velocity, other->state().velocity);
}

TEST_P(Conformance, AnElasticMixtureUnderAHeatBathIsInEquipartition) {
  // m_B = 4 m_A, both at T_b = 2: each T_s within 4 of its errors.
  const Scene s = parse_scene(scene(300, 300, 4.0, "all = 1.0", "kind = \"heat-bath\"\ntemperature = 2.0\ngamma = 0.5",
                                    "dt = 0.05\nequilibration = 10\nproduction = 200",
                                    0.1, "measurements = [\"temperature\"]\n") +
                                  "[output]\ninterval = 0.5\n",
                              name("equipartition"));
  const auto summary = run_realization(s, 0, test::temp_path(name("equipartition") + ".h5"));
  for (const auto& sp : summary.species) EXPECT_WITHIN_SIGMA(sp.temperature, 2.0, 4) << sp.name;
}

TEST_P(Conformance, TheElasticCollisionRateIsBoltzmannsOrEnskogs) {
  // One species at T_b = 1: ν = 2nσχ√(πT/m), χ = 1 in DSMC (molecular chaos, point-like in
  // space) and Henderson's contact value in MD.
  const double phi = 0.05;
  const Scene s = parse_scene(
      scene(999, 1, 1.0, "all = 1.0", "kind = \"heat-bath\"\ntemperature = 1.0\ngamma = 0.1",
            "dt = 0.05\nequilibration = 20\nproduction = 200", phi, "measurements = [\"temperature\"]\n") +
          "[output]\ninterval = 1.0\n",
      name("rate"));
  const auto summary = run_realization(s, 0, test::temp_path(name("rate") + ".h5"));
  const double chi = contact_value(GetParam(), phi);
  const double exact = 2 * s.number_density() * chi * std::sqrt(std::numbers::pi);
  const Estimate nu = test::collision_frequency(summary.output, 1000);
  EXPECT_WITHIN_SIGMA(nu, exact, 4);
}

TEST_P(Conformance, TheMarkersAreWrittenAsScheduled) {
  // A drag in segments of 10 and kicks every 5 from 2.5, over 100 time units: 10 segments, each
  // switched off where the next begins, and 20 kicks, at the scheduled steps.
  const Scene s = parse_scene(scene(50, 50, 2.0, "all = 0.9", "kind = \"white-noise\"\nxi0_squared = 0.05",
                                    "dt = 0.05\nproduction = 100", 0.05,
                                    "measurements = [\"temperature\", \"mobility\", \"response\"]\n") +
                                  "[output]\ninterval = 0.5\n[perturbation.drag]\namplitude = 0.01\ntagged = [10, 10]\n"
                                  "segment = 10.0\n[perturbation.kick]\namplitude = 0.05\nmode = 1\ninterval = 5.0\n",
                              name("markers"));
  const auto summary = run_realization(s, 0, test::temp_path(name("markers") + ".h5"));
  auto reader = open_trajectory(summary.output);
  const auto& m = reader->info().markers;
  ASSERT_EQ(m.drag.segments.size(), 10U);
  EXPECT_EQ(m.drag.tagged.size(), 20U);
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(m.drag.segments[k].step_on, static_cast<std::int64_t>(200 * k));
    EXPECT_EQ(m.drag.segments[k].step_off, static_cast<std::int64_t>(200 * (k + 1)));
    int sum = 0;
    for (auto g : m.drag.segments[k].sign) sum += g;
    EXPECT_EQ(sum, 0);
  }
  ASSERT_EQ(m.kick.kicks.size(), 20U);
  for (std::size_t k = 0; k < 20; ++k) {
    EXPECT_EQ(m.kick.kicks[k].step, static_cast<std::int64_t>(50 + 100 * k));
    EXPECT_EQ(m.kick.kicks[k].sign.size(), 100U);
  }
}

void PrintTo(Method m, std::ostream* os) { *os << name_of(m); }

// Every engine of the method table, none listed by hand.
std::vector<Method> every_method() {
  std::vector<Method> out;
  for (const auto& t : method_traits) out.push_back(t.method);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Engines, Conformance, ::testing::ValuesIn(every_method()),
                         [](const ::testing::TestParamInfo<Method>& test_info) {
                           std::string n(name_of(test_info.param));
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace granfd
