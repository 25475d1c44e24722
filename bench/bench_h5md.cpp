// Write and read throughput of granfd's H5MD writer and reader against plain H5Dwrite/H5Dread
// of the same arrays, in one binary with the same arguments so that ratios can be quoted.
//   bench_h5md --benchmark_counters_tabular=true
// Arguments: N particles, T frames (d = 2, positions + images + velocities).
#include <benchmark/benchmark.h>
#include <hdf5.h>

#include <filesystem>
#include <vector>

#include "granfd/formats/h5md_writer.hpp"
#include "granfd/formats/trajectory.hpp"
#include "peak_memory.hpp"

namespace {

const std::filesystem::path granfd_file = std::filesystem::temp_directory_path() / "bench_h5md_granfd.h5";
const std::filesystem::path plain_file = std::filesystem::temp_directory_path() / "bench_h5md_plain.h5";

struct Frames {
  std::vector<double> x, v;
  std::vector<std::int32_t> n;
  explicit Frames(std::size_t values) : x(values), v(values), n(values) {
    for (std::size_t k = 0; k < values; ++k) {
      x[k] = 0.001 * static_cast<double>(k % 10007);
      v[k] = -0.5 + 1e-4 * static_cast<double>(k % 9973);
      n[k] = static_cast<std::int32_t>(k % 7) - 3;
    }
  }
};

void write_granfd(std::size_t N, std::size_t T, const Frames& f) {
  granfd::H5mdWriterConfig c;
  c.n_particles = N;
  c.dimension = 2;
  c.box_edges = {100.0, 100.0};
  c.species_names = {"A"};
  c.species.assign(N, 0);
  c.mass.assign(N, 1.0);
  granfd::H5mdWriter w(granfd_file, c);
  const std::size_t stride = 2 * N;
  for (std::size_t t = 0; t < T; ++t) {
    // Frames differ in content so that nothing is special-cased; the arrays are reused.
    const std::size_t off = (t % 8) * stride;
    w.append_frame(static_cast<std::int64_t>(t), 0.1 * static_cast<double>(t), {f.x.data() + off, stride},
                   {f.n.data() + off, stride}, {f.v.data() + off, stride});
  }
  w.close();
}

// The reference: one H5Dwrite per dataset of the whole [T][N][2] array, contiguous layout.
void write_plain(std::size_t N, std::size_t T, const std::vector<double>& x, const std::vector<std::int32_t>& n,
                 const std::vector<double>& v) {
  hid_t file = H5Fcreate(plain_file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hsize_t dims[3] = {T, N, 2};
  hid_t space = H5Screate_simple(3, dims, nullptr);
  for (auto [name, ftype, mtype, data] :
       {std::tuple{"x", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, static_cast<const void*>(x.data())},
        std::tuple{"n", H5T_STD_I32LE, H5T_NATIVE_INT32, static_cast<const void*>(n.data())},
        std::tuple{"v", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, static_cast<const void*>(v.data())}}) {
    hid_t ds = H5Dcreate2(file, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(ds);
  }
  H5Sclose(space);
  H5Fclose(file);
}

double bytes_per_frame(std::size_t N) { return static_cast<double>(N * 2 * (8 + 4 + 8)); }

void set_counters(benchmark::State& state, std::size_t N, std::size_t T, double bytes) {
  state.counters["particle_frames/s"] =
      benchmark::Counter(static_cast<double>(N * T), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["MB/s"] = benchmark::Counter(bytes / 1e6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["peak_MiB"] = granfd::bench::peak_rss_mib();
}

void BM_WriteGranfd(benchmark::State& state) {
  const auto N = static_cast<std::size_t>(state.range(0)), T = static_cast<std::size_t>(state.range(1));
  Frames f(8 * 2 * N);
  for (auto _ : state) write_granfd(N, T, f);
  set_counters(state, N, T, bytes_per_frame(N) * static_cast<double>(T));
}

void BM_WritePlainHdf5(benchmark::State& state) {
  const auto N = static_cast<std::size_t>(state.range(0)), T = static_cast<std::size_t>(state.range(1));
  std::vector<double> x(T * N * 2, 0.25), v(T * N * 2, -0.5);
  std::vector<std::int32_t> n(T * N * 2, 1);
  for (auto _ : state) write_plain(N, T, x, n, v);
  set_counters(state, N, T, bytes_per_frame(N) * static_cast<double>(T));
}

void read_granfd(benchmark::State& state, granfd::FieldSet fields, double bytes_per_particle_frame) {
  const auto N = static_cast<std::size_t>(state.range(0)), T = static_cast<std::size_t>(state.range(1));
  Frames f(8 * 2 * N);
  write_granfd(N, T, f);
  double checksum = 0.0;
  granfd::FrameBlock b;  // recycled across passes, like the plain reader's buffers
  for (auto _ : state) {
    auto reader = granfd::open_trajectory(granfd_file);
    const std::size_t block = reader->preferred_block_frames();
    for (std::size_t first = 0; first < T; first += block) {
      b = reader->read(first, std::min(block, T - first), fields, std::move(b));
      checksum += b.position.empty() ? b.velocity[0] : b.position[0];
    }
  }
  benchmark::DoNotOptimize(checksum);
  set_counters(state, N, T, bytes_per_particle_frame * static_cast<double>(N * T));
}

void BM_ReadGranfdAllFields(benchmark::State& state) {
  read_granfd(state, granfd::Field::position | granfd::Field::image | granfd::Field::velocity, 2 * (8 + 4 + 8));
}
void BM_ReadGranfdPositionsOnly(benchmark::State& state) { read_granfd(state, granfd::Field::position, 2 * 8); }

void BM_ReadPlainHdf5(benchmark::State& state) {
  const auto N = static_cast<std::size_t>(state.range(0)), T = static_cast<std::size_t>(state.range(1));
  {
    std::vector<double> x(T * N * 2, 0.25), v(T * N * 2, -0.5);
    std::vector<std::int32_t> n(T * N * 2, 1);
    write_plain(N, T, x, n, v);
  }
  // Same block-wise access as the granfd reader (memory bounded by a block, not the file).
  const std::size_t block = 64;
  std::vector<double> x(block * N * 2), v(block * N * 2);
  std::vector<std::int32_t> n(block * N * 2);
  for (auto _ : state) {
    hid_t file = H5Fopen(plain_file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t dx = H5Dopen2(file, "x", H5P_DEFAULT), dn = H5Dopen2(file, "n", H5P_DEFAULT),
          dv = H5Dopen2(file, "v", H5P_DEFAULT);
    for (std::size_t first = 0; first < T; first += block) {
      hsize_t start[3] = {first, 0, 0}, count[3] = {std::min(block, T - first), N, 2};
      hid_t mem = H5Screate_simple(3, count, nullptr);
      for (auto [ds, type, buffer] : {std::tuple{dx, H5T_NATIVE_DOUBLE, static_cast<void*>(x.data())},
                                      std::tuple{dn, H5T_NATIVE_INT32, static_cast<void*>(n.data())},
                                      std::tuple{dv, H5T_NATIVE_DOUBLE, static_cast<void*>(v.data())}}) {
        hid_t space = H5Dget_space(ds);
        H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
        H5Dread(ds, type, mem, space, H5P_DEFAULT, buffer);
        H5Sclose(space);
      }
      H5Sclose(mem);
    }
    H5Dclose(dx), H5Dclose(dn), H5Dclose(dv);
    H5Fclose(file);
    benchmark::DoNotOptimize(x[0]);
  }
  set_counters(state, N, T, bytes_per_frame(N) * static_cast<double>(T));
}

}  // namespace

BENCHMARK(BM_WriteGranfd)->Args({5000, 2000})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WritePlainHdf5)->Args({5000, 2000})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadGranfdAllFields)->Args({5000, 2000})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadPlainHdf5)->Args({5000, 2000})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadGranfdPositionsOnly)->Args({5000, 2000})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
