// DSMC against exact results, with tolerances from the measured error bars (never tuned):
// equipartition under a true heat bath, the exact Ornstein–Uhlenbeck free particle, the Boltzmann
// collision frequency, T_2/T_1 independent of ξ0 and density for white-noise driving,
// reproducibility, and a temperature-only scene writing no positions, its velocities those of
// the same scene that streams them.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <numbers>

#include "../formats/synthetic.hpp"
#include "../ornstein_uhlenbeck.hpp"
#include "../sigma.hpp"
#include "granfd/core/error.hpp"
#include "granfd/core/estimate.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/unwrap.hpp"
#include "granfd/simulate/run.hpp"
#include "granfd/simulate/scene.hpp"
#include "observables.hpp"

namespace granfd {

namespace {


std::string mixture(const std::string& method, double m2, const std::string& alpha, const std::string& thermostat,
                    double density, std::size_t n1, std::size_t n2, double diameter, const std::string& time,
                    const std::string& extra = "") {
  return "method = \"" + method + "\"\nseed = 11\n" + extra + "\n[box]\nnumber_density = " + std::to_string(density) +
         "\n[[species]]\nname = \"A\"\ncount = " + std::to_string(n1) +
         "\nmass = 1.0\ndiameter = " + std::to_string(diameter) +
         "\n[[species]]\nname = \"B\"\ncount = " + std::to_string(n2) + "\nmass = " + std::to_string(m2) +
         "\ndiameter = " + std::to_string(diameter) + "\n[restitution]\n" + alpha + "\n[thermostat]\n" + thermostat +
         "\n[time]\n" + time + "\n";
}

RunSummary run(const std::string& text, const std::string& name, std::size_t realization = 0) {
  const Scene scene = parse_scene(text, name);
  return run_realization(scene, realization, test::temp_path(name + ".h5"));
}

// Per-pair collision rate per particle of one species from the time series of counts.

}  // namespace

TEST(DsmcValidation, ElasticMixtureUnderAHeatBathIsInEquipartition) {
  // Elastic collisions and the exact Ornstein–Uhlenbeck bath both keep the Maxwellian at T_b,
  // so T_1 = T_2 = T_b for any dt.
  for (const char* method : {"dsmc-homogeneous", "dsmc-cells"}) {
    const auto s =
        run(mixture(method, 3.0, "all = 1.0", "kind = \"heat-bath\"\ntemperature = 1.5\ngamma = 0.2", 0.2, 400, 400,
                    1.0, "dt = 0.05\nequilibration = 60\nproduction = 400", "[output]\ninterval = 0.5"),
            std::string("equipartition_") + method);
    for (const auto& sp : s.species) {
      EXPECT_WITHIN_SIGMA(sp.temperature, 1.5, 4) << method << " " << sp.name;
      std::cout << method << " T_" << sp.name << " = " << sp.temperature.value << " ± " << sp.temperature.error << '\n';
    }
  }
}

TEST(DsmcValidation, FreeParticleUnderTheBathIsAnExactOrnsteinUhlenbeckProcess) {
  // Point particles (σ = 0) never collide: each is an OU particle, m dv = −γ v dt + √(2γT_b) dW.
  // Exact: T = T_b; per axis ⟨Δx²(τ)⟩ = 2 (T_b/m)/a² (aτ − 1 + e^{−aτ}), a = γ/m.
  const double m = 2.0, gamma = 1.0, T = 0.7, a = gamma / m;
  const std::string text =
      mixture("dsmc-homogeneous", m, "all = 0.5", "kind = \"heat-bath\"\ntemperature = 0.7\ngamma = 1.0", 0.01, 1, 1500,
              0.0, "dt = 0.1\nequilibration = 20\nproduction = 60",
              "measurements = [\"temperature\", \"msd\"]\n[output]\ninterval = 0.5");
  const auto summary = run(text, "ou");
  EXPECT_WITHIN_SIGMA(summary.species[1].temperature, T, 4);
  EXPECT_EQ(summary.collisions, 0U);

  auto reader = open_trajectory(summary.output);
  const auto& info = reader->info();
  Unwrapper unwrapper(info, UnwrapMode::automatic);
  const auto block = reader->read(0, info.n_frames, unwrapper.required_fields());
  const auto x = unwrapper.unwrap(block);
  const std::size_t N = info.n_particles, stride = 2 * N, T_frames = info.n_frames;
  for (std::size_t lag : {1U, 4U, 16U, 40U}) {
    const double tau = static_cast<double>(lag) * 0.5;
    const double exact = test::ou::msd(tau, T, m, a);
    // Particles are independent: the error is the spread of their time-averaged MSDs.
    std::vector<double> per_particle;
    for (std::size_t i = 1; i < N; ++i) {  // particle 0 is the species-A point particle
      double sum = 0;
      std::size_t count = 0;
      for (std::size_t t = 0; t + lag < T_frames; ++t)
        for (int ax = 0; ax < 2; ++ax) {
          const double dx = x[(t + lag) * stride + 2 * i + ax] - x[t * stride + 2 * i + ax];
          sum += dx * dx, ++count;
        }
      per_particle.push_back(sum / static_cast<double>(count));
    }
    double mean = 0, var = 0;
    for (double v : per_particle) mean += v;
    mean /= static_cast<double>(per_particle.size());
    for (double v : per_particle) var += (v - mean) * (v - mean);
    var /= static_cast<double>(per_particle.size() - 1);
    const Estimate msd{mean, std::sqrt(var / static_cast<double>(per_particle.size())), 0, {}};
    EXPECT_WITHIN_SIGMA(msd, exact, 4) << "lag " << tau;
    std::cout << "MSD(" << tau << ") = " << msd.value << " ± " << msd.error << ", exact " << exact << '\n';
  }
}

// The written positions and velocities of free point particles (σ = 0: no collisions) have the
// exact joint law of the driven particle at every frame: over the particles, at each frame t,
// ⟨Δx²⟩, ⟨Δx v(t)⟩, ⟨Δx v(0)⟩ and ⟨Δx Q(t)⟩ = χ(t), the response to a force from 0 by the Malliavin
// weight (Δx = x(t) − x(0), per axis), against their exact values, within 4 of their standard
// errors. Homogeneous DSMC streams the positions by the bridge (driving.hpp):
// the mean path each step and the rest of the noise once a frame; its steps here are long (aΔt = 1)
// so that the rest matters: without its √n (5 steps a frame) ⟨Δx²⟩ would be 7 % low.
struct FreeParticleLaw {
  double msd, with_final_velocity, with_initial_velocity, response;  // per axis
};

void expect_the_joint_law_of_free_particles(const std::string& thermostat, const std::string& name,
                                            const std::function<FreeParticleLaw(double)>& exact) {
  const std::string text =
      mixture("dsmc-homogeneous", 1.0, "all = 0.5", thermostat, 0.01, 1, 20000, 0.0,
              "dt = 1.0\nequilibration = 0\nproduction = 30",
              "measurements = [\"temperature\", \"msd\", \"zero-field-mobility\"]\n[output]\ninterval = 5.0");
  const auto summary = run(text, name);
  ASSERT_EQ(summary.collisions, 0U);
  auto reader = open_trajectory(summary.output);
  const auto& info = reader->info();
  Unwrapper unwrapper(info, UnwrapMode::automatic);
  const auto block =
      reader->read(0, info.n_frames, unwrapper.required_fields() | Field::velocity | Field::malliavin_weight);
  const auto x = unwrapper.unwrap(block);
  const std::size_t stride = 2 * info.n_particles;
  ASSERT_EQ(info.n_frames, 7U);
  for (std::size_t t = 1; t < info.n_frames; ++t) {
    const FreeParticleLaw law = exact(block.time[t]);
    std::vector<double> msd, final_v, initial_v, response;  // one sample per particle and axis
    for (std::size_t k = 2; k < stride; ++k) {              // components 0, 1: the species-A particle
      const double dx = x[t * stride + k] - x[k];
      msd.push_back(dx * dx);
      final_v.push_back(dx * block.velocity[t * stride + k]);
      initial_v.push_back(dx * block.velocity[k]);
      response.push_back(dx * (block.malliavin_weight[t * stride + k] - block.malliavin_weight[k]));
    }
    EXPECT_WITHIN_SIGMA(sample_mean(msd), law.msd, 4) << name << " ⟨Δx²⟩ at t = " << block.time[t];
    EXPECT_WITHIN_SIGMA(sample_mean(final_v), law.with_final_velocity, 4)
        << name << " ⟨Δx v(t)⟩ at t = " << block.time[t];
    EXPECT_WITHIN_SIGMA(sample_mean(initial_v), law.with_initial_velocity, 4)
        << name << " ⟨Δx v(0)⟩ at t = " << block.time[t];
    EXPECT_WITHIN_SIGMA(sample_mean(response), law.response, 4) << name << " ⟨Δx Q(t)⟩ at t = " << block.time[t];
  }
}

TEST(DsmcValidation, StreamedPositionsHaveTheExactJointLawUnderAHeatBath) {
  // Stationary OU at T_b = 1 (the initial temperature), m = γ = 1, a = 1: ⟨Δx²⟩ = 2(at − 1 + e^{−at}),
  // ⟨Δx v(t)⟩ = ⟨Δx v(0)⟩ = 1 − e^{−at}, χ(t) = t − (1 − e^{−at}).
  expect_the_joint_law_of_free_particles("kind = \"heat-bath\"\ntemperature = 1.0\ngamma = 1.0", "bridge_ou",
                                         [](double t) {
                                           const double e = std::exp(-t);
                                           return FreeParticleLaw{2.0 * (t - 1.0 + e), 1.0 - e, 1.0 - e, t - 1.0 + e};
                                         });
}

TEST(DsmcValidation, StreamedPositionsHaveTheExactJointLawUnderRandomKicks) {
  // ζ = 0, ξ0² = 1, v(0) Maxwellian at T0 = 1, m = 1: ⟨Δx²⟩ = t² + t³/3, ⟨Δx v(t)⟩ = t + t²/2,
  // ⟨Δx v(0)⟩ = t, χ(t) = t²/2.
  expect_the_joint_law_of_free_particles(
      "kind = \"white-noise\"\nxi0_squared = 1.0\nremove_com_velocity = false", "bridge_kicks", [](double t) {
        return FreeParticleLaw{t * t + t * t * t / 3.0, t + 0.5 * t * t, t, 0.5 * t * t};
      });
}

TEST(DsmcValidation, ElasticCollisionFrequencyIsTheBoltzmannValue) {
  // One species (B has a single point particle), elastic, held at T_b by a weak bath:
  // ν = 2 n σ √(π T / m) (d = 2, Boltzmann, molecular chaos).
  const double n = 0.05, T = 1.0;
  const auto s =
      run(mixture("dsmc-homogeneous", 1.0, "all = 1.0", "kind = \"heat-bath\"\ntemperature = 1.0\ngamma = 0.05", n,
                  2000, 1, 1.0, "dt = 0.02\nequilibration = 2\nproduction = 100", "[output]\ninterval = 0.5"),
          "frequency");
  const double exact = 2.0 * n * 1.0 * std::sqrt(std::numbers::pi * T / 1.0) * 2000.0 / 2001.0;
  const Estimate nu = test::collision_frequency(s.output, 2001);
  EXPECT_WITHIN_SIGMA(nu, exact, 4);
  std::cout << "collision frequency " << nu.value << " ± " << nu.error << ", Boltzmann " << exact << '\n';
}

TEST(DsmcValidation, RarePairCollidesAtTheBoltzmannRate) {
  // Two heavy tracers (m = 4, not coupled) among 500 gas particles, all elastic, the gas held at
  // T_b by a weak bath, so that every particle is Maxwellian at T_b: per tracer, gas–tracer
  // collisions at ν = n_gas β σ ⟨g⟩, ⟨g⟩ = √(π T / (2 m_red)) (d = 2, β = 2). The pair has a few
  // candidates per adaptation period: a majorant adapted from so few fell below typical relative
  // speeds and lost the fast collisions (this rate came out low).
  const double side = 100.0, T = 1.0, m_red = 4.0 / 5.0;
  const std::string text = R"(method = "dsmc-homogeneous"
seed = 12
measurements = ["temperature"]
[box]
side = 100.0
[[species]]
name = "gas"
count = 500
mass = 1.0
[[species]]
name = "tracer"
count = 2
mass = 4.0
coupled = false
[restitution]
all = 1.0
[thermostat]
kind = "heat-bath"
temperature = 1.0
gamma = 0.05
[time]
dt = 0.02
equilibration = 5
production = 3000
[output]
interval = 5.0
)";
  const auto s = run(text, "rare_pair");
  const double n_gas = 500.0 / (side * side);
  const double exact = n_gas * 2.0 * 1.0 * std::sqrt(std::numbers::pi * T / (2.0 * m_red));
  const Estimate nu = test::pair_collision_frequency(s.output, 1, 2);  // pairs: gas-gas, gas-tracer, tracer-tracer
  EXPECT_WITHIN_SIGMA(nu, exact, 4);
  EXPECT_WITHIN_SIGMA(s.species[1].temperature, T, 4);
  std::cout << "gas-tracer collisions per tracer per unit time " << nu.value << " ± " << nu.error << ", Boltzmann "
            << exact << '\n';
}

TEST(DsmcValidation, WhiteNoiseTemperatureRatioIsIndependentOfNoiseAndDensity) {
  // With pure random kicks every rate scales together: T_2/T_1 depends only on α_rs, masses, x_s.
  auto ratio = [](double xi0_squared, double density, const std::string& name) {
    const auto s = run(mixture("dsmc-homogeneous", 3.0, "AA = 0.3\nAB = 0.5\nBB = 0.7",
                               "kind = \"white-noise\"\nxi0_squared = " + std::to_string(xi0_squared), density, 500,
                               500, 1.0, "dt = 0.02\nequilibration = 40\nproduction = 400", "[output]\ninterval = 0.4"),
                       name);
    const auto& t1 = s.species[0].temperature;
    const auto& t2 = s.species[1].temperature;
    const double r = t2.value / t1.value;
    // Error of a ratio, neglecting the (positive) covariance of T_1 and T_2: an overestimate.
    return Estimate{r, r * std::hypot(t1.error / t1.value, t2.error / t2.value), 0, {}};
  };
  const Estimate r1 = ratio(0.01, 0.1, "ratio1"), r2 = ratio(0.04, 0.2, "ratio2");
  EXPECT_LE(std::abs(r1.value - r2.value), 4 * std::hypot(r1.error, r2.error)) << r1.value << " vs " << r2.value;
  std::cout << "T_B/T_A " << r1.value << " ± " << r1.error << " and " << r2.value << " ± " << r2.error << '\n';
}

TEST(DsmcValidation, SameSeedGivesTheSameFileAndRealizationsDiffer) {
  const std::string text =
      mixture("dsmc-cells", 2.0, "all = 0.8", "kind = \"white-noise\"\nxi0_squared = 0.1", 0.2, 50, 50, 1.0,
              "dt = 0.05\nequilibration = 1\nproduction = 5", "measurements = [\"msd\", \"temperature\"]");
  const Scene scene = parse_scene(text, "repro");
  const auto a = run_realization(scene, 0, test::temp_path("a.h5"));
  const auto b = run_realization(scene, 0, test::temp_path("b.h5"));
  const auto c = run_realization(scene, 1, test::temp_path("c.h5"));
  auto ra = open_trajectory(a.output), rb = open_trajectory(b.output), rc = open_trajectory(c.output);
  const auto fields = Field::position | Field::image | Field::velocity;
  const auto ba = ra->read(0, ra->info().n_frames, fields), bb = rb->read(0, rb->info().n_frames, fields),
             bc = rc->read(0, rc->info().n_frames, fields);
  EXPECT_EQ(ba.position, bb.position);
  EXPECT_EQ(ba.velocity, bb.velocity);
  EXPECT_EQ(ba.image, bb.image);
  EXPECT_NE(ba.velocity, bc.velocity);
  EXPECT_EQ(ra->info().seed, 11U);
  EXPECT_EQ(ra->info().scene_text, text);
}

TEST(DsmcValidation, TemperatureOnlySceneWritesNoPositions) {
  const auto s = run(mixture("dsmc-homogeneous", 2.0, "all = 0.8", "kind = \"white-noise\"\nxi0_squared = 0.1", 0.2, 20,
                             20, 1.0, "dt = 0.05\nproduction = 1", "measurements = [\"temperature\"]"),
                     "temperature_only");
  auto reader = open_trajectory(s.output);
  EXPECT_EQ(reader->info().fields, FieldSet(Field::velocity));
  hid_t f = H5Fopen(s.output.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  EXPECT_LE(H5Lexists(f, "/particles/all/position", H5P_DEFAULT), 0);
  EXPECT_LE(H5Lexists(f, "/particles/all/image", H5P_DEFAULT), 0);
  H5Fclose(f);
}

// A homogeneous temperature-only scene does not stream its positions (half the normals); its
// velocities are those of the same scene measuring the MSD as well, to the last bit: the
// position noise has its own stream. Under a heat bath, so that ζ ≠ 0 is covered too.
TEST(DsmcValidation, VelocitiesDoNotDependOnWhetherPositionsAreStreamed) {
  auto text = [](const std::string& measurements) {
    return mixture("dsmc-homogeneous", 2.0, "all = 0.8", "kind = \"heat-bath\"\ntemperature = 1.0\ngamma = 0.5", 0.2,
                   40, 30, 1.0, "dt = 0.05\nequilibration = 1\nproduction = 5", "measurements = " + measurements);
  };
  const Scene without = parse_scene(text("[\"temperature\"]"), "velocities_only");
  const Scene with = parse_scene(text("[\"temperature\", \"msd\"]"), "with_positions");
  ASSERT_FALSE(positions_needed(without));
  ASSERT_TRUE(positions_needed(with));
  const auto a = run_realization(without, 0, test::temp_path("velocities_only.h5"));
  const auto b = run_realization(with, 0, test::temp_path("with_positions.h5"));
  auto ra = open_trajectory(a.output), rb = open_trajectory(b.output);
  ASSERT_EQ(ra->info().n_frames, rb->info().n_frames);
  const auto va = ra->read(0, ra->info().n_frames, Field::velocity);
  const auto vb = rb->read(0, rb->info().n_frames, Field::velocity | Field::position);
  EXPECT_EQ(va.velocity, vb.velocity);
  EXPECT_GT(a.collisions, 0U);
  EXPECT_EQ(a.collisions, b.collisions);
  // The positions did move where they are streamed.
  EXPECT_NE(std::vector<double>(vb.position.begin(), vb.position.begin() + 140),
            std::vector<double>(vb.position.end() - 140, vb.position.end()));
}

}  // namespace granfd

namespace granfd {

namespace {
// "… 9.92 % of collisions repeat the pair's last one …" → 9.92
double repeat_percent(const std::string& describe) {
  const auto at = describe.find(" % of collisions repeat");
  EXPECT_NE(at, std::string::npos) << describe;
  const auto begin = describe.rfind(' ', at - 1) + 1;
  return std::stod(describe.substr(begin, at - begin));
}
}  // namespace

TEST(DsmcValidation, CellsCountRepeatedPairsAndCanAvoidThem) {
  // Inelastic mixture in cells of about one particle: a pair that collided stays in its cell with
  // a small relative velocity and collides again. The engine counts such repeats; with
  // avoid_repeat_collisions a candidate pair of last partners is replaced where the cell has
  // another particle, which must cut the repeats.
  const std::string time = "dt = 0.05\nequilibration = 20\nproduction = 100";
  const std::string base = mixture("dsmc-cells", 3.0, "AA = 0.3\nAB = 0.5\nBB = 0.7",
                                   "kind = \"white-noise\"\nxi0_squared = 0.01", 0.1, 200, 200, 1.0, time);
  const auto plain = run(base, "repeats_plain");
  const auto again = run(base, "repeats_again");
  const double p = repeat_percent(plain.engine);
  EXPECT_EQ(repeat_percent(again.engine), p);  // the count is reproducible
  // The rule goes into [box], which precedes the species.
  const auto with_rule =
      run(std::string(base).insert(base.find("[[species]]"), "avoid_repeat_collisions = true\n"), "repeats_rule");
  const double q = repeat_percent(with_rule.engine);
  EXPECT_GT(p, 2.0);
  EXPECT_LT(q, 0.8 * p) << plain.engine << "\n" << with_rule.engine;
  EXPECT_NE(with_rule.engine.find("repeats avoided"), std::string::npos);
}

TEST(DsmcValidation, AvoidingRepeatsIsForCellsOnly) {
  const std::string scene = mixture("dsmc-homogeneous", 3.0, "all = 0.5", "kind = \"white-noise\"\nxi0_squared = 0.01",
                                    0.1, 20, 20, 1.0, "dt = 0.05\nproduction = 1");
  EXPECT_THROW((void)parse_scene(std::string(scene).insert(scene.find("[[species]]"), "avoid_repeat_collisions = true\n"),
                                 "homogeneous.toml"),
               InputError);
}

}  // namespace granfd
