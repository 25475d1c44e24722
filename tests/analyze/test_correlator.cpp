// The FFT correlator against the direct sums; the MSD engine, FFT against direct, also with
// coordinates far from the origin.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../formats/synthetic.hpp"
#include "granfd/analyze/correlator.hpp"
#include "granfd/analyze/observables.hpp"
#include "granfd/formats/h5md_writer.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/unwrap.hpp"

namespace granfd {

TEST(Correlator, NextFastSize) {
  EXPECT_EQ(next_fast_size(1), 1U);
  EXPECT_EQ(next_fast_size(11), 12U);
  EXPECT_EQ(next_fast_size(2 * 1009), 2025U);  // 3⁴·5², not 2048
  EXPECT_EQ(next_fast_size(20000), 20000U);
}

TEST(Correlator, FftMatchesDirectSums) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  const std::size_t T = 357;
  FftCorrelator real(T, FftCorrelator::Kind::real), complex(T, FftCorrelator::Kind::complex);
  std::vector<double> direct_real(T, 0.0), direct_complex(T, 0.0);
  for (int series = 0; series < 5; ++series) {
    std::vector<double> x(T), y(T);
    for (auto& v : x) v = normal(rng);
    for (auto& v : y) v = normal(rng);
    real.add(x);
    complex.add(x, y);
    for (std::size_t m = 0; m < T; ++m)
      for (std::size_t t = 0; t + m < T; ++t) {
        direct_real[m] += x[t] * x[t + m];
        direct_complex[m] += x[t] * x[t + m] + y[t] * y[t + m];
      }
  }
  const auto a = real.sums(), b = complex.sums();
  for (std::size_t m = 0; m < T; ++m) {
    EXPECT_NEAR(a[m], direct_real[m], 1e-11 * direct_real[0]) << m;
    EXPECT_NEAR(b[m], direct_complex[m], 1e-11 * direct_complex[0]) << m;
  }
}

namespace {
// A random walk of N particles over T frames in a box, written with the granfd writer.
std::filesystem::path random_walk(const std::string& name, double offset, double box, bool gaps = false) {
  const std::size_t N = 40, T = 300;
  H5mdWriterConfig c;
  c.n_particles = N;
  c.dimension = 2;
  c.box_edges = {box, box};
  c.species_names = {"A", "B"};
  for (std::size_t i = 0; i < N; ++i) c.species.push_back(i < 25 ? 0 : 1), c.mass.push_back(i < 25 ? 1.0 : 2.0);
  c.fields = Field::position | Field::image;
  const auto path = test::temp_path(name + ".h5");
  H5mdWriter w(path, c);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> step(0.0, 0.3);
  std::vector<double> u(2 * N), x(2 * N);
  std::vector<std::int32_t> n(2 * N);
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = offset + 3.0 * static_cast<double>(k);
  for (std::size_t t = 0; t < T; ++t) {
    for (std::size_t k = 0; k < u.size(); ++k) {
      u[k] += step(rng) + 0.01;  // a drift, so that the curve is not flat
      const auto f = fold_into_box(u[k], box);
      x[k] = f.x, n[k] = f.image;
    }
    if (gaps && t % 3 == 1) continue;  // non-uniform times: every third frame missing
    w.append_frame(static_cast<std::int64_t>(t), 0.5 * static_cast<double>(t), x, n, {});
  }
  return path;
}

DiffusionResult msd(const std::filesystem::path& path, bool direct) {
  AnalysisOptions o;
  o.direct = direct;
  o.blocks = 2;
  Ensemble e({path}, o);
  return compute_msd(e);
}
}  // namespace

TEST(Msd, FftMatchesDirect) {
  for (const auto& [offset, box] : {std::pair{0.0, 50.0}, std::pair{1e6, 3e6}}) {
    const auto path = random_walk("walk" + std::to_string(offset), offset, box);
    const auto fft = msd(path, false), direct = msd(path, true);
    ASSERT_EQ(fft.msd.size(), 2U);
    for (std::size_t s = 0; s < 2; ++s) {
      ASSERT_EQ(fft.msd[s].value.size(), direct.msd[s].value.size());
      EXPECT_EQ(fft.msd[s].value[0], 0.0);
      for (std::size_t m = 1; m < fft.msd[s].value.size(); ++m)
        ASSERT_NEAR(fft.msd[s].value[m], direct.msd[s].value[m], 1e-10 * direct.msd[s].value[m])
            << "offset " << offset << " lag " << m;
    }
  }
}

TEST(Msd, NonUniformTimesByBinnedPairLoop) {
  const auto path = random_walk("gaps", 0.0, 50.0, true);
  AnalysisOptions o;
  o.blocks = 1;
  Ensemble e({path}, o);
  ASSERT_FALSE(e.frame_spacing().has_value());
  const auto r = compute_msd(e);
  // Against a brute-force average over every pair of frames at each lag.
  auto reader = open_trajectory(path);
  const auto& info = reader->info();
  Unwrapper unwrapper(info, UnwrapMode::automatic);
  const auto block = reader->read(0, info.n_frames, unwrapper.required_fields());
  const auto x = unwrapper.unwrap(block);
  for (std::size_t m : {1U, 2U, 3U, 7U, 40U}) {
    double sum = 0;
    double pairs = 0;
    for (std::size_t a = 0; a < info.n_frames; ++a)
      for (std::size_t b = a + 1; b < info.n_frames; ++b) {
        if (std::llround((info.time[b] - info.time[a]) / 0.5) != static_cast<long long>(m)) continue;
        pairs += 1;
        for (std::size_t i = 0; i < 25; ++i)
          for (std::size_t ax = 0; ax < 2; ++ax) {
            const double dx = x[b * 80 + 2 * i + ax] - x[a * 80 + 2 * i + ax];
            sum += dx * dx;
          }
      }
    ASSERT_GT(pairs, 0);
    EXPECT_NEAR(r.msd[0].value[m], sum / (pairs * 25 * 2), 1e-10 * r.msd[0].value[m]) << "lag " << m;
  }
}

}  // namespace granfd
