// MSD from an H5MD file, N = 5000, T = 10⁴ frames, d = 2: FFT (1 and 2 threads) against the direct
// sum to τ_max = 100 frames, in one binary. Counters: particle-frames/s, peak memory.
// (For reference, MDAnalysis EinsteinMSD with FFT: about 150 s and 2.6 GB on this kind of machine.)
//   bench_msd --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "granfd/analyze/observables.hpp"
#include "granfd/formats/h5md_writer.hpp"
#include "granfd/formats/unwrap.hpp"
#include "peak_memory.hpp"

namespace {

constexpr std::size_t N = 5000, T = 10000;
const std::filesystem::path file = std::filesystem::temp_directory_path() / "bench_msd.h5";

void write_trajectory() {
  if (std::filesystem::exists(file)) return;
  granfd::H5mdWriterConfig c;
  c.n_particles = N;
  c.dimension = 2;
  c.box_edges = {100.0, 100.0};
  c.species_names = {"A", "B"};
  for (std::size_t i = 0; i < N; ++i) c.species.push_back(i % 2 ? 1 : 0), c.mass.push_back(i % 2 ? 3.0 : 1.0);
  c.fields = granfd::Field::position | granfd::Field::image;
  granfd::H5mdWriter w(file, c);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> step(0.0, 0.2);
  std::vector<double> u(2 * N), x(2 * N);
  std::vector<std::int32_t> n(2 * N);
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = 0.02 * static_cast<double>(k);
  for (std::size_t t = 0; t < T; ++t) {
    for (std::size_t k = 0; k < u.size(); ++k) {
      u[k] += step(rng);
      const auto f = granfd::fold_into_box(u[k], 100.0);
      x[k] = f.x, n[k] = f.image;
    }
    w.append_frame(static_cast<std::int64_t>(t), 0.1 * static_cast<double>(t), x, n, {});
  }
}

void run(benchmark::State& state, bool direct, std::size_t threads) {
  write_trajectory();
  granfd::AnalysisOptions o;
  o.direct = direct;
  o.threads = threads;
  o.blocks = 1;
  if (direct) o.max_lag = 100 * 0.1;
  for (auto _ : state) {
    granfd::Ensemble e({file}, o);
    auto r = granfd::compute_msd(e);
    benchmark::DoNotOptimize(r.msd[0].value.back());
  }
  state.counters["particle_frames/s"] =
      benchmark::Counter(static_cast<double>(N * T), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["peak_MiB"] = granfd::bench::peak_rss_mib();
}

void BM_MsdFft(benchmark::State& state) { run(state, false, static_cast<std::size_t>(state.range(0))); }
void BM_MsdDirect(benchmark::State& state) { run(state, true, 1); }

}  // namespace

BENCHMARK(BM_MsdFft)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_MsdDirect)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

BENCHMARK_MAIN();
