// Numbers a user can trust: the all-origins estimator whatever the blocks, fits flagged outside
// their linear regime, error bars widened for few samples, copies refused as realizations,
// ambiguous unwrapping named, and bad content refused or skipped, never analysed.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <random>

#include "../formats/synthetic.hpp"
#include "../sigma.hpp"
#include "granfd/analyze/correlator.hpp"
#include "granfd/analyze/report.hpp"
#include "granfd/core/error.hpp"
#include "granfd/formats/h5md_writer.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/unwrap.hpp"
#include "granfd/formats/validate.hpp"

namespace granfd {

namespace {

// N random walkers over T frames (positions and images), a drift so that B(τ) is not flat.
std::filesystem::path random_walk(const std::string& name, std::size_t N = 30, std::size_t T = 400,
                                  std::uint64_t seed = 11) {
  H5mdWriterConfig c;
  c.n_particles = N;
  c.dimension = 2;
  c.box_edges = {50.0, 50.0};
  c.species_names = {"A", "B"};
  for (std::size_t i = 0; i < N; ++i) c.species.push_back(i % 2 == 0 ? 0 : 1), c.mass.push_back(1.0);
  c.fields = Field::position | Field::image;
  c.seed = seed;
  const auto path = test::temp_path(name + ".h5");
  H5mdWriter w(path, c);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, 0.3);
  std::vector<double> u(2 * N), x(2 * N);
  std::vector<std::int32_t> n(2 * N);
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = 3.0 * static_cast<double>(k);
  for (std::size_t t = 0; t < T; ++t) {
    for (std::size_t k = 0; k < u.size(); ++k) {
      u[k] += step(rng) + 0.01;
      const auto f = fold_into_box(u[k], 50.0);
      x[k] = f.x, n[k] = f.image;
    }
    w.append_frame(static_cast<std::int64_t>(t), 0.5 * static_cast<double>(t), x, n, {});
  }
  return path;
}

// The textbook all-origins MSD of species s at lag m: every pair of frames (t, t+m).
double all_origins_msd(const std::filesystem::path& path, std::size_t s, std::size_t m) {
  auto reader = open_trajectory(path);
  const auto& info = reader->info();
  Unwrapper unwrapper(info, UnwrapMode::automatic);
  const auto block = reader->read(0, info.n_frames, unwrapper.required_fields());
  const auto x = unwrapper.unwrap(block);
  const std::size_t stride = info.n_particles * 2;
  double sum = 0, count = 0;
  for (std::size_t t = 0; t + m < info.n_frames; ++t)
    for (std::size_t i = 0; i < info.n_particles; ++i) {
      if (static_cast<std::size_t>(info.species[i]) != s) continue;
      for (std::size_t a = 0; a < 2; ++a) {
        const double dx = x[(t + m) * stride + 2 * i + a] - x[t * stride + 2 * i + a];
        sum += dx * dx;
      }
      count += 2;
    }
  return sum / count;
}

// Writes `values` over the integer dataset or attribute-free dataset `name` of an existing file.
template <class T>
void overwrite(const std::filesystem::path& path, const char* name, const std::vector<T>& values) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  ASSERT_GE(d, 0) << name;
  hid_t space = H5Dget_space(d);
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  hsize_t start[3] = {0, 0, 0};
  hsize_t count[3] = {values.size(), 1, 1};
  if (dims.size() > 1) count[0] = 1, count[1] = values.size();
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  hid_t mem = H5Screate_simple(static_cast<int>(dims.size()), count, nullptr);
  const hid_t type = std::is_same_v<T, double>         ? H5T_NATIVE_DOUBLE
                     : std::is_same_v<T, std::int32_t> ? H5T_NATIVE_INT32
                                                       : H5T_NATIVE_INT64;
  EXPECT_GE(H5Dwrite(d, type, mem, space, H5P_DEFAULT, values.data()), 0) << name;
  H5Sclose(mem), H5Sclose(space), H5Dclose(d), H5Fclose(f);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const FormatError& e) {
    return std::string("FormatError: ") + e.what();
  } catch (const InputError& e) {
    return std::string("InputError: ") + e.what();
  }
  return "no error";
}

CurveSamples noisy_samples(const std::function<double(double)>& f, double lag_step, std::size_t lags,
                           std::size_t samples, double noise) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  CurveSamples out;
  for (std::size_t k = 0; k < samples; ++k) {
    std::vector<double> v(lags), w(lags, 1.0);
    for (std::size_t m = 0; m < lags; ++m) {
      const double x = f(static_cast<double>(m) * lag_step);
      v[m] = x * (1 + noise * normal(rng));
    }
    out.add(v, w);
  }
  return out;
}

}  // namespace

TEST(Correlator, OriginBlocksSumToTheAllOriginsSumsAndSplitThemByOrigin) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  const std::size_t T = 301;
  std::vector<double> x(T), y(T);
  for (auto& v : x) v = normal(rng);
  for (auto& v : y) v = normal(rng);
  for (std::size_t K : {1U, 3U, 8U, 32U})
    for (std::size_t L : {std::size_t{20}, std::size_t{150}, T - 1}) {
      FftCorrelator real(T, FftCorrelator::Kind::real, K, L), complex(T, FftCorrelator::Kind::complex, K, L);
      real.add(x);
      complex.add(x, y);
      const auto a = real.block_sums(), b = complex.block_sums();
      ASSERT_EQ(a.size(), K);
      for (std::size_t j = 0; j < K; ++j)
        for (std::size_t m = 0; m <= L; ++m) {
          double direct_real = 0, direct_complex = 0;
          for (std::size_t t = real.block_begin(j); t < real.block_begin(j + 1) && t + m < T; ++t) {
            direct_real += x[t] * x[t + m];
            direct_complex += x[t] * x[t + m] + y[t] * y[t + m];
          }
          ASSERT_NEAR(a[j][m], direct_real, 1e-10 * T) << "K " << K << " block " << j << " lag " << m;
          ASSERT_NEAR(b[j][m], direct_complex, 1e-10 * T) << "K " << K << " block " << j << " lag " << m;
        }
    }
}

TEST(Trust, MsdIsTheAllOriginsEstimatorWhateverTheBlocks) {
  const auto path = random_walk("walk");
  const std::size_t lags[] = {1, 5, 12, 40, 100};
  std::vector<double> exact;
  for (std::size_t m : lags) exact.push_back(all_origins_msd(path, 0, m));
  for (std::size_t blocks : {0U, 1U, 8U, 32U}) {  // 0: the default options
    AnalysisOptions o;
    if (blocks > 0) o.blocks = blocks, o.max_lag = 100 * 0.5;
    Ensemble e({path}, o);
    const auto r = compute_msd(e);
    for (std::size_t k = 0; k < std::size(lags); ++k) {
      if (lags[k] >= r.msd[0].value.size()) continue;  // beyond the default curve
      EXPECT_NEAR(r.msd[0].value[lags[k]], exact[k], 1e-10 * exact[k]) << "blocks " << blocks << " lag " << lags[k];
    }
    // The direct sums give the same, also split by origin blocks.
    o.direct = true;
    Ensemble direct({path}, o);
    const auto rd = compute_msd(direct);
    for (std::size_t m = 1; m < r.msd[0].value.size(); ++m)
      EXPECT_NEAR(rd.msd[0].value[m], r.msd[0].value[m], 1e-10 * r.msd[0].value[m]) << "blocks " << blocks;
  }
}

TEST(Trust, MaxLagBeyondTheWindowIsCappedWithANote) {
  const auto path = random_walk("walk_cap");
  AnalysisOptions o;
  o.max_lag = 1e6;
  Ensemble e({path}, o);
  const auto r = compute_msd(e);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("beyond the window"), std::string::npos) << r.notes[0];
  EXPECT_NE(r.diffusion[0].warning.find("blocks sharing frames"), std::string::npos) << r.diffusion[0].warning;
}

TEST(Trust, BallisticCurveIsFlaggedWithTheLagsItNeeds) {
  // B = v² τ²: no linear regime at any lag.
  const auto samples = noisy_samples([](double t) { return 0.5 * t * t; }, 0.1, 100, 8, 0.01);
  const auto w = linear_fit_window(samples, 0.1, std::nullopt, std::nullopt, INFINITY, "B(τ)");
  EXPECT_NE(w.warning.find("no linear regime"), std::string::npos) << w.warning;
  EXPECT_NE(w.warning.find("10 τ_c"), std::string::npos) << w.warning;
  const Estimate D = fitted_slope(samples, 0.1, w, 0.5);
  EXPECT_FALSE(D.warning.empty());
  EXPECT_EQ(D.samples, 8U);
}

TEST(Trust, DiffusiveCurveFromTheCrossoverOnIsNotFlagged) {
  // The free Ornstein–Uhlenbeck B(τ) = 2D(τ − τ_c(1 − e^{−τ/τ_c})), τ_c = 1, to τ = 40.
  const double D = 0.7, tc = 1.0;
  auto B = [&](double t) { return 2 * D * (t - tc * (1 - std::exp(-t / tc))); };
  const auto samples = noisy_samples(B, 0.1, 401, 16, 0.003);
  const auto w = linear_fit_window(samples, 0.1, std::nullopt, std::nullopt, INFINITY, "B(τ)");
  EXPECT_TRUE(w.warning.empty()) << w.warning;
  EXPECT_NEAR(w.crossover, tc, 0.05);
  EXPECT_GE(w.begin, 5 * 0.95 * tc);
  const Estimate fit = fitted_slope(samples, 0.1, w, 0.5);
  EXPECT_TRUE(fit.warning.empty()) << fit.warning;
  EXPECT_WITHIN_SIGMA(fit, D, 4);
  // A window that starts in the ballistic part is flagged.
  const auto early = linear_fit_window(samples, 0.1, 0.2, 40.0, INFINITY, "B(τ)");
  EXPECT_NE(early.warning.find("before 5 τ_c"), std::string::npos) << early.warning;
}

TEST(Trust, FitWindowOutsideTheCurveIsAnError) {
  const auto samples = noisy_samples([](double t) { return t; }, 1.0, 50, 4, 0.01);
  EXPECT_NE(message_of([&] {
              (void)linear_fit_window(samples, 1.0, 100.0, 200.0, INFINITY, "B(τ)");
            }).find("InputError: option fit 100:200"),
            std::string::npos);
}

TEST(Trust, FewSamplesWidenTheErrorByStudentT) {
  EXPECT_NEAR(student_t_factor(2), 1.8373, 1e-3);
  EXPECT_NEAR(student_t_factor(3), 1.3213, 1e-3);
  EXPECT_NEAR(student_t_factor(11), 1.0526, 1e-3);
  EXPECT_TRUE(std::isnan(student_t_factor(1)));
  const std::vector<double> x{1.0, 2.0, 3.0};
  const Estimate e = sample_mean(x);
  EXPECT_DOUBLE_EQ(e.value, 2.0);
  EXPECT_NEAR(e.error, 1.3213 * std::sqrt(1.0 / 3.0), 1e-3);
  EXPECT_EQ(e.samples, 3U);
  EXPECT_FALSE(sample_mean(std::vector<double>{1.0}).warning.empty());
}

TEST(Trust, TheSameFileOrACopyIsNotTwoRealizations) {
  const auto a = random_walk("copy_a");
  const auto b = test::temp_path("copy_b.h5");
  std::filesystem::copy_file(a, b, std::filesystem::copy_options::overwrite_existing);
  AnalysisOptions o;
  EXPECT_NE(message_of([&] { Ensemble e({a, a}, o); }).find("are the same file"), std::string::npos);
  EXPECT_NE(message_of([&] { Ensemble e({a, b}, o); }).find("hold the same data"), std::string::npos);
  const auto c = random_walk("copy_c", 30, 400, 12);  // another realization
  EXPECT_EQ(message_of([&] { Ensemble e({a, c}, o); }), "no error");
}

TEST(Trust, MinimumImageUnwrappingOfSparseFramesWarns) {
  test::Synthetic s;  // particle 6 moves 4.5 per frame in a box of 10: beyond L/4
  auto c = s.config();
  c.fields = Field::position;
  const auto path = test::temp_path("sparse.h5");
  {
    H5mdWriter w(path, c);
    std::vector<double> x(s.n_particles * 2);
    for (std::size_t t = 0; t < s.n_frames; ++t) {
      for (std::size_t i = 0; i < s.n_particles; ++i)
        for (int a = 0; a < 2; ++a)
          x[i * 2 + static_cast<std::size_t>(a)] = fold_into_box(s.unwrapped(t, i, a), s.box).x;
      w.append_frame(static_cast<std::int64_t>(t), s.dt * static_cast<double>(t), x, {}, {});
    }
  }
  AnalysisOptions o;
  Ensemble e({path}, o);
  const auto r = compute_msd(e);
  EXPECT_NE(r.method.find("minimum image"), std::string::npos) << r.method;
  EXPECT_NE(r.diffusion[0].warning.find("exceed L/4"), std::string::npos) << r.diffusion[0].warning;
}

TEST(Trust, SpeciesIdOutOfRangeIsRefused) {
  const auto path = test::temp_path("species.h5");
  test::Synthetic().write(path);
  overwrite<std::int32_t>(path, "/particles/all/species", {0, 5});
  EXPECT_NE(message_of([&] { (void)open_trajectory(path); }).find("FormatError"), std::string::npos);
}

TEST(Trust, TimeThatDoesNotIncreaseIsRefused) {
  const auto path = test::temp_path("time.h5");
  test::Synthetic().write(path);
  overwrite<double>(path, "/particles/all/position/time", {0.0, 1.0, 1.0});
  EXPECT_NE(message_of([&] { (void)open_trajectory(path); }).find("time does not increase at frame 2"),
            std::string::npos);
}

TEST(Trust, BadDragMarkersAreRefused) {
  auto make = [](const std::string& name, std::vector<std::int64_t> tagged, std::vector<double> force) {
    test::Synthetic s;
    auto c = s.config();
    c.drag = true, c.drag_tagged = std::move(tagged), c.drag_force = std::move(force);
    const auto path = test::temp_path(name + ".h5");
    H5mdWriter w(path, c);
    std::vector<double> x(s.n_particles * 2), v(s.n_particles * 2);
    std::vector<std::int32_t> n(s.n_particles * 2, 0);
    w.drag_on(0, 0.0, std::vector<std::int8_t>(c.drag_tagged.size(), 1));
    for (std::size_t t = 0; t < 3; ++t) w.append_frame(static_cast<std::int64_t>(t), static_cast<double>(t), x, n, v);
    return path;
  };
  EXPECT_NE(message_of([&] {
              (void)open_trajectory(make("twice", {1, 1}, {0.1, 0.0}));
            }).find("twice"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              (void)open_trajectory(make("zero", {1, 2}, {0.0, 0.0}));
            }).find("force is zero"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              (void)open_trajectory(make("nan", {1, 2}, {NAN, 0.0}));
            }).find("not finite"),
            std::string::npos);
}

TEST(Trust, RestitutionOutsideZeroOneInTheFileIsRefused) {
  test::Synthetic s;
  auto c = s.config();
  RunParameters p;
  p.method = "dsmc-homogeneous", p.thermostat = "white-noise", p.number_density = 0.1;
  p.diameter = {1.0, 1.0}, p.coupled = {1, 1}, p.alpha = {{5.0, 0.5}, {0.5, 0.7}};
  c.physics = p;
  const auto path = test::temp_path("physics.h5");
  {
    H5mdWriter w(path, c);
    std::vector<double> x(s.n_particles * 2);
    std::vector<std::int32_t> n(s.n_particles * 2, 0);
    w.append_frame(0, 0.0, x, n, x);
  }
  EXPECT_NE(message_of([&] { (void)open_trajectory(path); }).find("restitution coefficient (must be in [0, 1]) is 5"),
            std::string::npos);
}

TEST(Trust, OneParticleSkipsTheTemperatureAndKeepsTheRest) {
  test::Synthetic s;
  s.n_particles = 1;
  const auto path = test::temp_path("one.h5");
  s.write(path);
  AnalysisOptions o;
  Ensemble e({path}, o);
  const auto r = analyze(e, ObservableSet::of({"temperature", "msd"}), false);
  EXPECT_FALSE(r.temperature.has_value());
  EXPECT_TRUE(r.msd.has_value());
  bool noted = false;
  for (const auto& n : r.notes) noted = noted || n.find("skipped temperature") != std::string::npos;
  EXPECT_TRUE(noted);
}

}  // namespace granfd

namespace granfd {

TEST(Trust, ValidateReportsEveryContentProblemNotJustTheFirst) {
  const auto path = test::temp_path("two_problems.h5");
  test::Synthetic().write(path);
  overwrite<std::int32_t>(path, "/particles/all/species", {0, 5});
  overwrite<double>(path, "/particles/all/mass", {1.0, -1.0});
  const auto problems = validate_trajectory(path);
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  EXPECT_NE(all.find("species id of particle 1 is 5"), std::string::npos) << all;
  EXPECT_NE(all.find("mass of particle 1 is -1"), std::string::npos) << all;
}

}  // namespace granfd
