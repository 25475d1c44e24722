// Event-driven MD against exact and literature results, tolerances from the error bars.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "../../simulate/src/cpu_features.hpp"
#include "../../simulate/src/edmd.hpp"
#include "../formats/synthetic.hpp"
#include "../sigma.hpp"
#include "granfd/core/contact_value.hpp"
#include "granfd/core/error.hpp"
#include "granfd/core/estimate.hpp"
#include "granfd/formats/h5md_writer.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/simulate/engines.hpp"
#include "granfd/simulate/run.hpp"
#include "granfd/simulate/scene.hpp"
#include "observables.hpp"

namespace granfd {

namespace {

std::string md_scene(double phi, std::size_t n1, std::size_t n2, double m2, const std::string& alpha,
                     const std::string& thermostat, const std::string& time, const std::string& extra = "") {
  return "method = \"edmd\"\nseed = 17\n" + extra + "\n[box]\npacking_fraction = " + std::to_string(phi) +
         "\n[[species]]\nname = \"A\"\ncount = " + std::to_string(n1) +
         "\nmass = 1.0\n[[species]]\nname = \"B\"\ncount = " + std::to_string(n2) + "\nmass = " + std::to_string(m2) +
         "\n[restitution]\n" + alpha + "\n[thermostat]\n" + thermostat + "\n[time]\n" + time + "\n";
}

// A one-frame trajectory for `initial_state`: box side L, species per particle (0, 1, …),
// positions and velocities [N][2].
std::filesystem::path initial_state_file(const std::string& name, double L, const std::vector<std::string>& species_names,
                                         const std::vector<std::int32_t>& species, const std::vector<double>& mass,
                                         const std::vector<double>& x, const std::vector<double>& v) {
  H5mdWriterConfig c;
  c.n_particles = species.size();
  c.dimension = 2;
  c.box_edges = {L, L};
  c.species_names = species_names;
  c.species = species;
  c.mass = mass;
  c.fields = Field::position | Field::image | Field::velocity;
  const auto path = test::temp_path(name);
  H5mdWriter w(path, c);
  const std::vector<std::int32_t> images(x.size(), 0);
  w.append_frame(0, 0.0, x, images, v);
  return path;
}

}  // namespace

TEST(EdmdValidation, ElasticCollisionFrequencyIsEnskogWithHendersonContactValue) {
  // Elastic disks held at T_b by a weak bath (kicks keep the canonical distribution): the exact
  // ν = 2nσχ√(πT/m) with the contact value χ; Henderson's χ = (1 − 7φ/16)/(1 − φ)² is within
  // 10⁻³ of it at φ = 0.1 (Henderson, Mol. Phys. 30, 971 (1975)). One disk of B (σ = 1 as A).
  const double phi = 0.1;
  const std::string text =
      md_scene(phi, 1999, 1, 1.0, "all = 1.0", "kind = \"heat-bath\"\ntemperature = 1.0\ngamma = 0.1",
               "dt = 0.2\nequilibration = 20\nproduction = 200", "[output]\ninterval = 1.0");
  const Scene scene = parse_scene(text, "enskog");
  const auto s = run_realization(scene, 0, test::temp_path("enskog.h5"));
  const double n = scene.number_density();
  const double chi = henderson_contact_value(phi);
  const double exact = 2 * n * chi * std::sqrt(std::numbers::pi);
  const Estimate nu = test::collision_frequency(s.output, 2000);
  EXPECT_WITHIN_SIGMA(nu, exact, 4);
  std::cout << "collision frequency " << nu.value << " ± " << nu.error << ", Enskog–Henderson " << exact << '\n';
  for (const auto& sp : s.species) {
    if (sp.count > 1) {
      EXPECT_WITHIN_SIGMA(sp.temperature, 1.0, 4) << sp.name;
    }
  }
}

TEST(EdmdValidation, ElasticMixtureUnderAHeatBathIsInEquipartition) {
  const auto s = run_realization(
      parse_scene(md_scene(0.2, 600, 600, 4.0, "all = 1.0", "kind = \"heat-bath\"\ntemperature = 2.0\ngamma = 0.5",
                           "dt = 0.1\nequilibration = 10\nproduction = 200", "[output]\ninterval = 0.5"),
                  "md_equipartition"),
      0, test::temp_path("md_equipartition.h5"));
  for (const auto& sp : s.species)
    EXPECT_WITHIN_SIGMA(sp.temperature, 2.0, 4) << sp.name;
}

TEST(EdmdValidation, DiluteMixtureTemperatureRatioEqualsHomogeneousDsmc) {
  // At φ = 0.01 molecular chaos holds and MD must give the Boltzmann (DSMC) ratio T_B/T_A.
  const std::string white = "kind = \"white-noise\"\nxi0_squared = 1.0";
  const auto md = run_realization(
      parse_scene(md_scene(0.01, 1000, 1000, 3.0, "AA = 0.7\nAB = 0.8\nBB = 0.9", white,
                           "dt = 0.5\nequilibration = 200\nproduction = 800", "[output]\ninterval = 5.0"),
                  "md_dilute"),
      0, test::temp_path("md_dilute.h5"));
  const std::string dsmc_text =
      "method = \"dsmc-homogeneous\"\nseed = 5\n[output]\ninterval = 0.5\n[box]\nnumber_density = 0.1\n"
      "[[species]]\nname = \"A\"\ncount = 2000\nmass = 1.0\n[[species]]\nname = \"B\"\ncount = 2000\nmass = 3.0\n"
      "[restitution]\nAA = 0.7\nAB = 0.8\nBB = 0.9\n[thermostat]\nkind = \"white-noise\"\nxi0_squared = 0.01\n"
      "[time]\ndt = 0.05\nequilibration = 100\nproduction = 500\n";
  const auto dsmc = run_realization(parse_scene(dsmc_text, "dsmc_dilute"), 0, test::temp_path("dsmc_dilute.h5"));
  auto ratio = [](const RunSummary& s) {
    const auto& a = s.species[0].temperature;
    const auto& b = s.species[1].temperature;
    const double r = b.value / a.value;
    return Estimate{r, r * std::hypot(a.error / a.value, b.error / b.value), 0, {}};
  };
  const Estimate r_md = ratio(md), r_dsmc = ratio(dsmc);
  std::cout << "T_B/T_A: MD " << r_md.value << " ± " << r_md.error << ", DSMC " << r_dsmc.value << " ± " << r_dsmc.error
            << '\n';
  EXPECT_LE(std::abs(r_md.value - r_dsmc.value), 4 * std::hypot(r_md.error, r_dsmc.error))
      << "MD " << r_md.value << " ± " << r_md.error << ", DSMC " << r_dsmc.value << " ± " << r_dsmc.error;
}

TEST(EdmdValidation, SameSeedSameTrajectoryAndNoOverlaps) {
  const std::string text =
      md_scene(0.3, 200, 200, 2.0, "all = 0.8", "kind = \"white-noise\"\nxi0_squared = 0.5",
               "dt = 0.05\nequilibration = 2\nproduction = 10", "measurements = [\"msd\", \"temperature\"]");
  const Scene scene = parse_scene(text, "md_repro");
  const auto a = run_realization(scene, 0, test::temp_path("a.h5"));
  const auto b = run_realization(scene, 0, test::temp_path("b.h5"));
  auto ra = open_trajectory(a.output), rb = open_trajectory(b.output);
  const auto fields = Field::position | Field::image | Field::velocity;
  const auto ba = ra->read(0, ra->info().n_frames, fields), bb = rb->read(0, rb->info().n_frames, fields);
  EXPECT_EQ(ba.position, bb.position);
  EXPECT_EQ(ba.velocity, bb.velocity);
  EXPECT_GT(a.collisions, 1000U);
  // Every frame free of overlaps (the engine checks at each output too).
  const double L = scene.box;
  for (std::size_t t = 0; t < ba.n_frames; t += 10) {
    const auto x = ba.position_of(t);
    for (std::size_t i = 0; i < 400; ++i)
      for (std::size_t j = i + 1; j < 400; ++j) {
        double dx = x[2 * j] - x[2 * i], dy = x[2 * j + 1] - x[2 * i + 1];
        dx -= L * std::nearbyint(dx / L), dy -= L * std::nearbyint(dy / L);
        ASSERT_GE(dx * dx + dy * dy, 1.0 - 1e-9) << "frame " << t << " pair " << i << ", " << j;
      }
  }
}

// The AVX2 pair timing computes what the portable one does, in the same order: the same
// trajectory to the last bit (skipped where the processor has no AVX2).
TEST(EdmdValidation, VectorAndPortablePairTimingGiveTheSameTrajectory) {
  if (!cpu::supports_avx2()) GTEST_SKIP() << "no AVX2 on this processor: the vector path is not taken";
  const Scene scene = parse_scene(md_scene(0.25, 300, 300, 3.0, "all = 0.9", "kind = \"white-noise\"\nxi0_squared = 0.2",
                                           "dt = 0.1\nproduction = 100"),
                                  "md_paths");
  Edmd vector(scene, initial_state(scene, 0), 0), portable(scene, initial_state(scene, 0), 0);
  portable.use_portable_path_only();
  vector.advance(100);
  portable.advance(100);
  EXPECT_GT(vector.counters().collisions[0] + vector.counters().collisions[1] + vector.counters().collisions[2], 2000U);
  EXPECT_EQ(vector.events(), portable.events());
  EXPECT_EQ(vector.state().position, portable.state().position);
  EXPECT_EQ(vector.state().velocity, portable.state().velocity);
}

TEST(EdmdValidation, CollapseGuardStopsTooFrequentCollisionsAndTheTcModelRunsThrough) {
  // α = 0.3, φ = 0.3, whose Enskog collision rate is about 1.4 per disk and time unit. With the
  // default guard (10⁶ × that rate) the seeded run ends normally; with the guard set below the
  // rate it must stop with the one-line collapse message; the TC model lifts the guard.
  const std::string text = md_scene(0.3, 250, 250, 1.0, "all = 0.3", "kind = \"white-noise\"\nxi0_squared = 0.1",
                                    "dt = 0.05\nequilibration = 0\nproduction = 20");
  const auto normal = run_realization(parse_scene(text, "dense"), 0, test::temp_path("dense.h5"));
  EXPECT_GT(normal.collisions, 5000U);
  try {
    (void)run_realization(parse_scene(text + "[edmd]\nmax_collision_rate = 0.5\n", "guarded"), 0,
                          test::temp_path("guarded.h5"));
    FAIL() << "collisions more frequent than max_collision_rate did not stop the run";
  } catch (const StateError& e) {
    EXPECT_NE(std::string(e.what()).find("inelastic collapse: particle "), std::string::npos) << e.what();
  }
  const auto tc = run_realization(parse_scene(text + "[edmd]\nmax_collision_rate = 0.5\ntc = 1e-4\n", "tc"), 0,
                                  test::temp_path("tc.h5"));
  EXPECT_GT(tc.collisions, 5000U);
}

TEST(EdmdValidation, OverlappingPlacementIsRefused) {
  EXPECT_THROW(
      (void)parse_scene(md_scene(0.6, 10, 10, 1.0, "all = 1", "kind = \"none\"", "dt = 0.1\nproduction = 1"), "dense"),
      InputError);
}

namespace {
// 20 disks (A: 0–9, B: 10–19) on a grid of spacing 2 in a box of side 20; `overlap` moves
// particle 7 to 0.5 from particle 3.
std::filesystem::path grid_file(const std::string& name, bool overlap) {
  std::vector<std::int32_t> species;
  std::vector<double> mass, x(40), v(40, 0.1);
  for (int i = 0; i < 20; ++i) species.push_back(i < 10 ? 0 : 1), mass.push_back(i < 10 ? 1.0 : 2.0);
  for (int i = 0; i < 20; ++i) x[2 * i] = 1.0 + 2.0 * (i % 5), x[2 * i + 1] = 1.0 + 4.0 * (i / 5);
  if (overlap) x[14] = x[6] + 0.5, x[15] = x[7];
  return initial_state_file(name, 20.0, {"A", "B"}, species, mass, x, v);
}
std::string grid_scene(const std::filesystem::path& file) {
  return "method = \"edmd\"\nseed = 2\nmeasurements = [\"msd\", \"temperature\"]\ninitial_state = \"" + file.string() +
         "\"\n[box]\nside = 20.0\n[[species]]\nname = \"A\"\ncount = 10\nmass = 1.0\n[[species]]\nname = \"B\"\ncount "
         "= 10\nmass = 2.0\n"
         "[restitution]\nall = 1.0\n[thermostat]\nkind = \"none\"\n[time]\ndt = 0.1\nproduction = 1.0\n";
}
}  // namespace

TEST(EdmdValidation, InitialStateFromAFileAndOverlapsRefusedNamingThePair) {
  const Scene good = parse_scene(grid_scene(grid_file("grid.h5", false)), "grid");
  const auto s = run_realization(good, 0, test::temp_path("from_file.h5"));
  auto reader = open_trajectory(s.output);
  const auto first = reader->read(0, 1, Field::position | Field::velocity);
  EXPECT_DOUBLE_EQ(first.position[0], 1.0);
  EXPECT_DOUBLE_EQ(first.position[39], 13.0);  // particle 19: y = 1 + 4·3
  EXPECT_DOUBLE_EQ(first.velocity[5], 0.1);
  const Scene bad = parse_scene(grid_scene(grid_file("overlap.h5", true)), "overlap");
  try {
    (void)run_realization(bad, 0, test::temp_path("never.h5"));
    FAIL() << "an overlapping initial state was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("particles 3 and 7 overlap"), std::string::npos) << e.what();
  }
}

TEST(EdmdValidation, OverlapIsFoundInEveryDirectionAndAcrossThePeriodicWalls) {
  // Two disks (σ = 1) at distance 0.9, the second in each of eight directions from the first,
  // which sits at a corner, by a wall, at an edge and inside: the overlap check visits each pair
  // of neighbouring cells once (four of the eight neighbours), so a direction it forgot, or a
  // periodic wrap, would let one of these through. At distance 1.1 none is refused.
  const double bases[5][2] = {{0.3, 0.3}, {19.8, 10.0}, {10.0, 19.8}, {19.9, 19.9}, {7.5, 12.25}};
  auto scene_of = [](const std::filesystem::path& file) {
    return parse_scene("method = \"edmd\"\nseed = 2\nmeasurements = [\"temperature\"]\ninitial_state = \"" +
                           file.string() +
                           "\"\n[box]\nside = 20.0\n[[species]]\nname = \"A\"\ncount = 2\nmass = 1.0\n"
                           "[restitution]\nall = 1.0\n[thermostat]\nkind = \"none\"\n[time]\ndt = 0.1\nproduction = 1.0\n",
                       "pair");
  };
  int refused = 0, cases = 0;
  for (const auto& base : bases)
    for (int k = 0; k < 8; ++k)
      for (const double distance : {0.9, 1.1}) {
        const double angle = k * std::numbers::pi / 4;
        std::vector<double> x = {base[0], base[1], base[0] + distance * std::cos(angle),
                                 base[1] + distance * std::sin(angle)};
        for (double& c : x) c = c < 0 ? c + 20.0 : c >= 20.0 ? c - 20.0 : c;
        const auto file = initial_state_file("pair.h5", 20.0, {"A"}, {0, 0}, {1.0, 1.0}, x, {0.1, 0.0, -0.1, 0.0});
        const Scene scene = scene_of(file);
        bool thrown = false;
        try {
          Edmd engine(scene, initial_state(scene, 0), 0);
        } catch (const InputError& e) {
          thrown = true;
          EXPECT_NE(std::string(e.what()).find("particles 0 and 1 overlap"), std::string::npos) << e.what();
        }
        EXPECT_EQ(thrown, distance < 1.0) << "disk at (" << x[0] << ", " << x[1] << "), partner at (" << x[2] << ", "
                                          << x[3] << ")";
        refused += thrown ? 1 : 0, ++cases;
      }
  EXPECT_EQ(refused, 40);
  EXPECT_EQ(cases, 80);
}

TEST(EdmdValidation, CrowdedCellGrowsItsMemberList) {
  // 25 small disks (σ = 1) packed at spacing 1.01 inside one cell, which a large disk (σ = 6)
  // makes 6 wide: more than the 7 members a cell list starts with, and the 15 it first grows
  // to. The run must go on.
  std::vector<std::int32_t> species;
  std::vector<double> x(52), v(52);
  for (int i = 0; i < 26; ++i) species.push_back(i < 25 ? 0 : 1);
  for (int i = 0; i < 25; ++i) {
    x[2 * i] = 1.0 + 1.01 * (i % 5), x[2 * i + 1] = 1.0 + 1.01 * (i / 5);
    v[2 * i] = 0.1 * std::cos(i), v[2 * i + 1] = 0.1 * std::sin(i);
  }
  x[50] = x[51] = 40.0;
  const auto path = initial_state_file("crowded.h5", 60.0, {"A", "B"}, species, std::vector<double>(26, 1.0), x, v);
  const std::string text =
      "method = \"edmd\"\nseed = 2\nmeasurements = [\"temperature\"]\ninitial_state = \"" + path.string() +
      "\"\n[box]\nside = 60.0\n[[species]]\nname = \"A\"\ncount = 25\nmass = 1.0\n[[species]]\nname = \"B\"\ncount = "
      "1\nmass = 1.0\ndiameter = 6.0\n[restitution]\nall = 1.0\n[thermostat]\nkind = \"none\"\n[time]\ndt = 0.5\n"
      "production = 20.0\n";
  // A member the full list dropped would miss its collisions: disks would pass through each
  // other (an overlap at the end) and the elastic energy would not be conserved.
  const Scene scene = parse_scene(text, "crowded");
  Edmd engine(scene, initial_state(scene, 0), 0);
  const double e0 = engine.state().kinetic_energy(0) + engine.state().kinetic_energy(1);
  engine.advance(40);  // 20 time units
  const double e1 = engine.state().kinetic_energy(0) + engine.state().kinetic_energy(1);
  EXPECT_GT(engine.counters().collisions[0], 0U);  // the packed small disks met: the case was exercised
  EXPECT_NEAR(e1, e0, 1e-9 * e0);
  EXPECT_EQ(engine.find_overlap(1e-9).first, engine.state().n);
}

TEST(EdmdValidation, NoMissedCollisionAcrossTimeOriginRebases) {
  // Undriven elastic disks (no kicks re-predict anything) run past several rebases of the time
  // origin (every 10³ dt); the engine's overlap check at every output frame fails the run on
  // any missed collision, and energy is conserved.
  const std::string text = md_scene(0.3, 200, 200, 2.0, "all = 1.0", "kind = \"none\"",
                                    "dt = 0.01\nequilibration = 0\nproduction = 35", "[output]\ninterval = 0.05");
  const Scene scene = parse_scene(text, "rebase");
  Edmd engine(scene, initial_state(scene, 0), 0);
  double e0 = 0;
  for (std::size_t s = 0; s < 2; ++s) e0 += engine.state().kinetic_energy(s);
  for (int frame = 0; frame < 700; ++frame) engine.advance(5);
  double e1 = 0;
  for (std::size_t s = 0; s < 2; ++s) e1 += engine.state().kinetic_energy(s);
  EXPECT_NEAR(e1, e0, 1e-9 * e0);
  EXPECT_EQ(engine.find_overlap(1e-9).first, engine.state().n);
}

TEST(EdmdValidation, InitialStateWithDisksPiledInOneCellIsRefused) {
  // 30 disks on nearly the same spot: more than any cell can hold without overlaps, so the
  // cell lists refuse them before the pair check runs; the message names the file.
  std::vector<double> x(60), v(60, 0.0);
  for (int i = 0; i < 30; ++i) x[2 * i] = 5.0 + 0.01 * i, x[2 * i + 1] = 5.0;
  const auto path = initial_state_file("piled.h5", 40.0, {"A"}, std::vector<std::int32_t>(30, 0),
                                       std::vector<double>(30, 1.0), x, v);
  const std::string text = "method = \"edmd\"\nseed = 2\nmeasurements = [\"temperature\"]\ninitial_state = \"" +
                           path.string() +
                           "\"\n[box]\nside = 40.0\n[[species]]\nname = \"A\"\ncount = 30\nmass = 1.0\n"
                           "[restitution]\nall = 1.0\n[thermostat]\nkind = \"none\"\n[time]\ndt = 0.5\nproduction = 1.0\n";
  try {
    (void)run_realization(parse_scene(text, "piled"), 0, test::temp_path("piled_run.h5"));
    FAIL() << "a piled-up initial state was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("piled.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
  }
}

TEST(EdmdValidation, DragActsWithoutAThermostat) {
  // Two disks that never meet (moving along x on rows 10 apart), both tagged, no thermostat: the
  // drag's impulses come with the staggered kicks, which must run although nothing else drives
  // the gas. Each disk's v_x then grows as γ_i F t/m exactly, up to the impulse of the kick
  // interval not yet given (F dt/m), and the energy injected is its kinetic energy gained.
  const auto file = initial_state_file("drag_pair.h5", 40.0, {"A"}, {0, 0}, {1.0, 1.0}, {5.0, 5.0, 20.0, 15.0},
                                       {0.3, 0.0, -0.2, 0.0});
  const std::string text = "method = \"edmd\"\nseed = 3\nmeasurements = [\"temperature\", \"mobility\"]\n"
                           "initial_state = \"" + file.string() +
                           "\"\n[box]\nside = 40.0\n[[species]]\nname = \"A\"\ncount = 2\nmass = 1.0\n"
                           "[restitution]\nall = 1.0\n[thermostat]\nkind = \"none\"\n[time]\ndt = 0.1\n"
                           "production = 5.0\n[output]\ninterval = 5.0\n[perturbation.drag]\namplitude = 0.2\n"
                           "tagged = 2\nsegment = 0.0\n";
  const auto out = test::temp_path("drag_pair_run.h5");
  const auto s = run_realization(parse_scene(text, "drag_no_bath"), 0, out);
  EXPECT_EQ(s.collisions, 0U);
  auto reader = open_trajectory(out);
  const auto& drag = reader->info().markers.drag;
  ASSERT_EQ(drag.segments.size(), 1U);
  const auto last = reader->read(reader->info().n_frames - 1, 1, Field::velocity);
  const double F = 0.2, t = 5.0, dt = 0.1, v0[2] = {0.3, -0.2};
  double gained = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    const auto i = static_cast<std::size_t>(drag.tagged[k]);
    const double expected = v0[i] + drag.segments[0].sign[k] * F * t;
    EXPECT_NEAR(last.velocity[2 * i], expected, F * dt * (1 + 1e-9)) << "disk " << i;
    EXPECT_DOUBLE_EQ(last.velocity[2 * i + 1], 0.0);
    gained += 0.5 * (last.velocity[2 * i] * last.velocity[2 * i] - v0[i] * v0[i]);
  }
  EXPECT_NEAR(s.energy_injected, gained, 1e-9 * std::abs(gained) + 1e-12);
  EXPECT_DOUBLE_EQ(s.energy_dissipated, 0.0);
}

}  // namespace granfd
