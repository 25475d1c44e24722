// Event-driven MD throughput: N disks at φ = 0.1, all α = 0.9, m2 = 3 m1, white-noise thermostat
// with a kick interval dt near the mean free time. Counters: collisions/s, kicks/s, events per
// collision, peak memory. Arguments: N; 1 for the portable pair timing instead of the AVX2 one
// (side by side at N = 5000, the same trajectory); and 1000 dt, so that N = 5000 is also run
// with kicks a hundred times as frequent (dt = 0.01, as in scenes that want the driving close
// to white noise, such as examples/md-mixture: there kicks are most of the events).
//   bench_edmd --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include "edmd.hpp"
#include "granfd/simulate/engines.hpp"
#include "granfd/simulate/scene.hpp"
#include "peak_memory.hpp"

namespace {

void BM_Edmd(benchmark::State& state) {
  const auto N = static_cast<std::size_t>(state.range(0));
  const auto scene = granfd::parse_scene(
      "method = \"edmd\"\nseed = 3\n[box]\npacking_fraction = 0.1\n[[species]]\nname = \"A\"\ncount = " +
          std::to_string(N / 2) + "\nmass = 1.0\n[[species]]\nname = \"B\"\ncount = " + std::to_string(N - N / 2) +
          "\nmass = 3.0\n[restitution]\nall = 0.9\n[thermostat]\nkind = \"white-noise\"\nxi0_squared = 0.1\n"
          "[time]\ndt = " + std::to_string(static_cast<double>(state.range(2)) / 1000.0) +
          "\nproduction = 1\n[edmd]\ncheck_interval = 1e9\n",
      "bench");
  granfd::Edmd engine(scene, granfd::initial_state(scene, 0), 0);
  if (state.range(1) != 0) engine.use_portable_path_only();
  const auto steps_per_unit = static_cast<std::int64_t>(1000 / state.range(2));
  engine.advance(20 * steps_per_unit);  // towards the steady state
  std::uint64_t c0 = 0;
  for (auto c : engine.counters().collisions) c0 += c;
  const auto e0 = engine.events(), k0 = engine.kicks(), s0 = engine.stale_events();
  for (auto _ : state) engine.advance(steps_per_unit);  // one unit of time
  std::uint64_t c1 = 0;
  for (auto c : engine.counters().collisions) c1 += c;
  const auto collisions = static_cast<double>(c1 - c0);
  state.counters["collisions/s"] = benchmark::Counter(collisions, benchmark::Counter::kIsRate);
  state.counters["kicks/s"] = benchmark::Counter(static_cast<double>(engine.kicks() - k0), benchmark::Counter::kIsRate);
  state.counters["events/collision"] = static_cast<double>(engine.events() - e0) / collisions;
  state.counters["kicks/collision"] = static_cast<double>(engine.kicks() - k0) / collisions;
  state.counters["stale/collision"] = static_cast<double>(engine.stale_events() - s0) / collisions;
  state.counters["collisions/particle/time"] =
      collisions / static_cast<double>(N) / static_cast<double>(state.iterations());
  state.counters["peak_MiB"] = granfd::bench::peak_rss_mib();
  state.SetLabel("room for " + std::to_string(engine.cell_room()) + " disks per cell");
}

}  // namespace

BENCHMARK(BM_Edmd)
    ->ArgNames({"N", "portable", "dt_x1000"})
    ->Args({1000, 0, 1000})
    ->Args({5000, 0, 1000})
    ->Args({5000, 1, 1000})
    ->Args({5000, 0, 10})
    ->Args({100000, 0, 1000})
    ->Args({1000000, 0, 1000})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

BENCHMARK_MAIN();
