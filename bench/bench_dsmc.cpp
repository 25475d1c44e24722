// DSMC throughput: accepted collisions per second in the collision phase, and ns per
// particle-step of the free flight (thermostat + streaming), N = 5000, all α = 0.9, m2 = 3 m1.
//   bench_dsmc --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <chrono>

#include "dsmc.hpp"
#include "granfd/simulate/driving.hpp"
#include "granfd/simulate/engines.hpp"
#include "granfd/simulate/scene.hpp"
#include "peak_memory.hpp"

namespace {

granfd::Scene scene(const std::string& method, const std::string& thermostat) {
  return granfd::parse_scene("method = \"" + method +
                                 "\"\nseed = 5\n[box]\nnumber_density = 0.2\n"
                                 "[[species]]\nname = \"A\"\ncount = 2500\nmass = 1.0\n"
                                 "[[species]]\nname = \"B\"\ncount = 2500\nmass = 3.0\n"
                                 "[restitution]\nall = 0.9\n[thermostat]\n" +
                                 thermostat + "\n[time]\ndt = 0.05\nproduction = 1\n",
                             "bench");
}

const std::string white_noise = "kind = \"white-noise\"\nxi0_squared = 0.1";
const std::string heat_bath = "kind = \"heat-bath\"\ntemperature = 1.0\ngamma = 0.5";

// The collision phase in the steady state: the driving runs between phases (untimed), so the
// gas neither cools nor heats; the counter is accepted collisions per second of collision phase.
// Timed by hand around the phase alone: PauseTiming/ResumeTiming cost about as much as the
// 110 collisions of one phase.
void collision_phase(benchmark::State& state, const std::string& method) {
  const auto s = scene(method, white_noise);
  granfd::Dsmc engine(s, granfd::initial_state(s, 0), 0, method == "dsmc-cells");
  engine.advance(2000);  // to the steady state
  granfd::RandomStream noise(9, granfd::StreamPurpose::thermostat, 0);
  granfd::RandomStream position_noise(9, granfd::StreamPurpose::position_noise, 0);
  std::uint64_t before = 0;
  for (auto n : engine.counters().collisions) before += n;
  const std::uint64_t candidates_before = engine.counters().candidates;
  double seconds = 0.0;
  for (auto _ : state) {
    engine.driving().free_flight(engine.state(), s.dt, noise, position_noise);
    const auto start = std::chrono::steady_clock::now();
    engine.collision_phase();
    const std::chrono::duration<double> phase = std::chrono::steady_clock::now() - start;
    state.SetIterationTime(phase.count());
    seconds += phase.count();
  }
  std::uint64_t after = 0;
  for (auto n : engine.counters().collisions) after += n;
  state.counters["collisions/s"] = static_cast<double>(after - before) / seconds;
  state.counters["candidates/collision"] =
      static_cast<double>(engine.counters().candidates - candidates_before) / static_cast<double>(after - before);
  state.counters["collisions/step"] = static_cast<double>(after - before) / static_cast<double>(state.iterations());
  state.counters["peak_MiB"] = granfd::bench::peak_rss_mib();
}

void BM_CollisionPhaseHomogeneous(benchmark::State& state) { collision_phase(state, "dsmc-homogeneous"); }
void BM_CollisionPhaseCells(benchmark::State& state) { collision_phase(state, "dsmc-cells"); }

// The free flight by how it streams the positions: exactly every step (DSMC cells), bridged
// (homogeneous DSMC measuring MSD, mobility or response: the noise added at each read of the
// positions, here every range(0) steps, the settle's cost included; the quickstart reads them
// every 20), or not at all (temperatures only).
void free_flight(benchmark::State& state, const std::string& thermostat, granfd::Driving::PositionStreaming mode) {
  const auto s = scene("dsmc-homogeneous", thermostat);
  auto st = granfd::initial_state(s, 0);
  granfd::Driving driving(s, st);
  driving.stream_positions(mode);
  granfd::RandomStream noise(1, granfd::StreamPurpose::thermostat, 0);
  granfd::RandomStream position_noise(1, granfd::StreamPurpose::position_noise, 0);
  const std::int64_t steps_between_reads = state.range(0);
  std::int64_t step = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(driving.free_flight(st, s.dt, noise, position_noise));
    if (++step % steps_between_reads == 0) driving.settle_positions(st, position_noise);
  }
  state.counters["ns/particle-step"] =
      benchmark::Counter(static_cast<double>(st.n) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

using Streaming = granfd::Driving::PositionStreaming;
void BM_FreeFlightWhiteNoiseExact(benchmark::State& state) { free_flight(state, white_noise, Streaming::exact); }
void BM_FreeFlightWhiteNoiseBridged(benchmark::State& state) { free_flight(state, white_noise, Streaming::bridged); }
void BM_FreeFlightWhiteNoiseVelocitiesOnly(benchmark::State& state) { free_flight(state, white_noise, Streaming::off); }
void BM_FreeFlightHeatBathExact(benchmark::State& state) { free_flight(state, heat_bath, Streaming::exact); }
void BM_FreeFlightHeatBathBridged(benchmark::State& state) { free_flight(state, heat_bath, Streaming::bridged); }
void BM_FreeFlightHeatBathVelocitiesOnly(benchmark::State& state) { free_flight(state, heat_bath, Streaming::off); }

}  // namespace

BENCHMARK(BM_CollisionPhaseHomogeneous)->UseManualTime();
BENCHMARK(BM_CollisionPhaseCells)->UseManualTime();
BENCHMARK(BM_FreeFlightWhiteNoiseExact)->Arg(1);
BENCHMARK(BM_FreeFlightWhiteNoiseBridged)->Arg(1)->Arg(10)->Arg(20);
BENCHMARK(BM_FreeFlightWhiteNoiseVelocitiesOnly)->Arg(1);
BENCHMARK(BM_FreeFlightHeatBathExact)->Arg(1);
BENCHMARK(BM_FreeFlightHeatBathBridged)->Arg(1)->Arg(10)->Arg(20);
BENCHMARK(BM_FreeFlightHeatBathVelocitiesOnly)->Arg(1);

BENCHMARK_MAIN();
