#include "series_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "granfd/analyze/correlator.hpp"
#include "granfd/formats/error.hpp"
#include "huge_page_allocator.hpp"

namespace granfd::detail {

namespace {

struct Sample {
  std::size_t file, first, last;  // frames [first, last)
};

// Per thread: the running sums of one sample.
struct Partial {
  std::vector<FftCorrelator> correlators;    // per species (FFT mode)
  std::vector<std::vector<double>> squares;  // [s][t]: Σ u(t)² (displacement, FFT mode)
  std::vector<std::vector<double>> direct;   // [s][m]: Σ_t of the lag-m product (direct mode)
};

using SeriesBuffer = std::vector<double, HugePageAllocator<double>>;

// The series of particles [p0, p0 + np) over the sample's frames, [particle][component][t]:
// displacements from each particle's first position (so no precision is lost far from the
// origin), or v_y cos(kx), v_y sin(kx).
void fill_series(TrajectoryReader& reader, const Sample& sample, SeriesKind kind, double wave_number,
                 Unwrapper& unwrapper, bool from_start, std::size_t p0, std::size_t np, SeriesBuffer& series) {
  const auto d = static_cast<std::size_t>(reader.info().dimension);
  const std::size_t T = sample.last - sample.first;
  const std::size_t components = kind == SeriesKind::displacement ? d : 2;
  const FieldSet read_fields =
      kind == SeriesKind::displacement ? unwrapper.required_fields() : (Field::position | Field::velocity);
  // [particle][component][t]; every element is written below, so the buffer of the previous
  // batch is reused as it is (zeroing it cost as much as the FFTs: bench_msd, perf).
  series.resize(np * components * T);
  FrameBlock block;
  const std::size_t chunk = reader.preferred_block_frames();
  for (std::size_t first = from_start ? 0 : sample.first; first < sample.last; first += chunk) {
    const std::size_t count = std::min(chunk, sample.last - first);
    block = reader.read_particles(first, count, read_fields, p0, np, std::move(block));
    std::span<const double> x =
        kind == SeriesKind::displacement ? unwrapper.unwrap(block) : std::span<const double>(block.position);
    const std::size_t skip = sample.first > first ? sample.first - first : 0;  // frames before the sample
    if (skip >= count) continue;
    const std::size_t t0 = first + skip - sample.first;
    const std::size_t stride = np * d;
    if (kind == SeriesKind::displacement) {
      // Block transpose, series outer and frames inner: contiguous writes, and the block's
      // few rows stay in cache for the strided reads.
      for (std::size_t c = 0; c < stride; ++c) {
        double* out_series = series.data() + c * T + t0;
        const double* in = x.data() + skip * stride + c;
        for (std::size_t t = 0; t + skip < count; ++t) out_series[t] = in[t * stride];
      }
    } else {
      for (std::size_t i = 0; i < np; ++i) {
        double* re = series.data() + (i * 2) * T + t0;
        double* im = series.data() + (i * 2 + 1) * T + t0;
        for (std::size_t t = 0; t + skip < count; ++t) {
          const std::size_t row = (t + skip) * stride;
          const double phase = wave_number * x[row + i * d];
          const double vy = block.velocity[row + i * d + 1];
          re[t] = vy * std::cos(phase);
          im[t] = vy * std::sin(phase);
        }
      }
    }
  }
  if (kind == SeriesKind::displacement)  // relative to each particle's own origin: no precision lost
    for (std::size_t c = 0; c < np * d; ++c) {
      const double origin = series[c * T];
      for (std::size_t t = 0; t < T; ++t) series[c * T + t] -= origin;
    }
}

}  // namespace

CorrelationSamples correlate_series(Ensemble& ens, SeriesKind kind, double wave_number) {
  const auto& options = ens.options();
  const std::size_t S = ens.n_species();
  const auto d = static_cast<std::size_t>(ens.dimension());
  const auto spacing = ens.frame_spacing();
  CorrelationSamples out;
  const bool fft = !options.direct && spacing.has_value();
  // Non-uniform frame times: a direct pair loop, lags binned by the smallest frame spacing.
  double bin = spacing.value_or(INFINITY);
  if (!spacing)
    for (std::size_t k = 0; k < ens.size(); ++k) {
      const auto& t = ens.info(k).time;
      for (std::size_t f = ens.frames(k).first + 1; f < ens.frames(k).second; ++f) bin = std::min(bin, t[f] - t[f - 1]);
    }
  out.lag_step = bin;

  std::vector<Sample> samples;
  if (ens.size() > 1) {
    for (std::size_t k = 0; k < ens.size(); ++k) samples.push_back({k, ens.frames(k).first, ens.frames(k).second});
  } else {
    const auto [a, b] = ens.frames(0);
    const std::size_t K = std::max<std::size_t>(1, std::min(options.blocks, (b - a) / 2));
    for (std::size_t j = 0; j < K; ++j) samples.push_back({0, a + (b - a) * j / K, a + (b - a) * (j + 1) / K});
  }
  const std::size_t components = kind == SeriesKind::displacement ? d : 2;
  const std::size_t threads = std::max<std::size_t>(1, options.threads);
  // For the method's note: the most dragged particles left out of a species in any file, and the
  // species kept although dragged (all of its particles are).
  std::vector<std::size_t> dragged_left_out(S, 0);
  std::vector<bool> dragged_kept(S, false);

  for (const Sample& sample : samples) {
    auto& reader = ens.reader(sample.file);
    const auto& info = reader.info();
    const std::size_t T = sample.last - sample.first;
    const auto& times = info.time;
    const double span = times[sample.last - 1] - times[sample.first];
    std::size_t L = static_cast<std::size_t>(std::floor(0.5 * span / bin + 1e-9));
    if (options.max_lag) L = static_cast<std::size_t>(std::floor(*options.max_lag / bin + 1e-9));
    if (spacing) L = std::min(L, T - 1);
    L = std::max<std::size_t>(L, 1);
    std::vector<double> pairs(L + 1, 0.0);  // frame pairs per lag bin (non-uniform times)
    if (!spacing)
      for (std::size_t f1 = sample.first; f1 < sample.last; ++f1)
        for (std::size_t f2 = f1; f2 < sample.last; ++f2) {
          const auto m = static_cast<std::size_t>(std::llround((times[f2] - times[f1]) / bin));
          if (m <= L) pairs[m] += 1;
        }
    Unwrapper unwrapper(info, options.unwrap);
    const bool from_start = kind == SeriesKind::displacement && unwrapper.mode() == UnwrapMode::minimum_image;
    const std::size_t budget_particles =
        std::max<std::size_t>(1, options.memory_budget / (sizeof(double) * T * components));
    const std::size_t N = info.n_particles;

    // The MSD leaves out the particles a drag pulls, in every species that has others: their
    // drift adds (μξτ)² to their squared displacement, second order in ξ but growing as τ².
    std::vector<char> left_out(N, 0);
    std::vector<std::size_t> included(S);
    for (std::size_t s = 0; s < S; ++s) included[s] = ens.count(s);
    if (kind == SeriesKind::displacement && info.markers.has_drag) {
      const auto tagged = info.markers.drag.tagged_per_species(info.species, S);
      for (const auto i : info.markers.drag.tagged) {
        const auto s = static_cast<std::size_t>(info.species[static_cast<std::size_t>(i)]);
        if (tagged[s] < ens.count(s)) left_out[static_cast<std::size_t>(i)] = 1, --included[s];
      }
      for (std::size_t s = 0; s < S; ++s) {
        dragged_left_out[s] = std::max(dragged_left_out[s], ens.count(s) - included[s]);
        dragged_kept[s] = dragged_kept[s] || (tagged[s] > 0 && included[s] == ens.count(s));
      }
    }
    std::vector<Partial> partials(threads);
    for (auto& p : partials) {
      if (fft) {
        for (std::size_t s = 0; s < S; ++s)
          p.correlators.emplace_back(
              T, kind == SeriesKind::displacement ? FftCorrelator::Kind::real : FftCorrelator::Kind::complex);
        if (kind == SeriesKind::displacement) p.squares.assign(S, std::vector<double>(T, 0.0));
      } else {
        p.direct.assign(S, std::vector<double>(L + 1, 0.0));
      }
    }
    SeriesBuffer series;
    for (std::size_t p0 = 0; p0 < N; p0 += budget_particles) {
      const std::size_t np = std::min(budget_particles, N - p0);
      if (from_start && p0 > 0) unwrapper = Unwrapper(info, options.unwrap);
      fill_series(reader, sample, kind, wave_number, unwrapper, from_start, p0, np, series);
      auto work = [&](std::size_t thread) {
        Partial& p = partials[thread];
        for (std::size_t i = thread; i < np; i += threads) {
          if (left_out[p0 + i] != 0) continue;
          const auto s = static_cast<std::size_t>(info.species[p0 + i]);
          const double* base = series.data() + i * components * T;
          if (kind == SeriesKind::displacement) {
            for (std::size_t a = 0; a < d; ++a) {
              const double* u = base + a * T;
              if (fft) {
                p.correlators[s].add({u, T});
                for (std::size_t t = 0; t < T; ++t) p.squares[s][t] += u[t] * u[t];
              } else if (spacing) {
                for (std::size_t m = 1; m <= L; ++m) {
                  double acc = 0;
                  for (std::size_t t = 0; t + m < T; ++t) acc += (u[t + m] - u[t]) * (u[t + m] - u[t]);
                  p.direct[s][m] += acc;
                }
              } else {
                for (std::size_t f1 = 0; f1 < T; ++f1)
                  for (std::size_t f2 = f1 + 1; f2 < T; ++f2) {
                    const auto m = static_cast<std::size_t>(
                        std::llround((times[sample.first + f2] - times[sample.first + f1]) / bin));
                    if (m <= L) p.direct[s][m] += (u[f2] - u[f1]) * (u[f2] - u[f1]);
                  }
              }
            }
          } else {
            const double* re = base;
            const double* im = base + T;
            if (fft) {
              p.correlators[s].add({re, T}, {im, T});
            } else if (spacing) {
              for (std::size_t m = 0; m <= L; ++m) {
                double acc = 0;
                for (std::size_t t = 0; t + m < T; ++t) acc += re[t] * re[t + m] + im[t] * im[t + m];
                p.direct[s][m] += acc;
              }
            } else {
              for (std::size_t f1 = 0; f1 < T; ++f1)
                for (std::size_t f2 = f1; f2 < T; ++f2) {
                  const auto m = static_cast<std::size_t>(
                      std::llround((times[sample.first + f2] - times[sample.first + f1]) / bin));
                  if (m <= L) p.direct[s][m] += re[f1] * re[f2] + im[f1] * im[f2];
                }
            }
          }
        }
      };
      if (threads == 1) {
        work(0);
      } else {
        std::vector<std::thread> pool;
        for (std::size_t th = 0; th < threads; ++th) pool.emplace_back(work, th);
        for (auto& th : pool) th.join();
      }
    }
    // Reduce the threads and normalise: per particle (and axis), per origin.
    SampleCorrelation result;
    result.per_species.assign(S, std::vector<double>(L + 1, 0.0));
    for (std::size_t m = 0; m <= L; ++m) result.weight.push_back(spacing ? static_cast<double>(T - m) : pairs[m]);
    for (std::size_t s = 0; s < S; ++s) {
      const double norm =
          static_cast<double>(included[s]) * (kind == SeriesKind::displacement ? static_cast<double>(d) : 1.0);
      std::vector<double> total(L + 1, 0.0);
      if (fft) {
        for (std::size_t th = 1; th < threads; ++th) partials[0].correlators[s].merge(partials[th].correlators[s]);
        const std::vector<double> A = partials[0].correlators[s].sums();
        if (kind == SeriesKind::displacement) {
          std::vector<double> D(T, 0.0);
          for (const auto& p : partials)
            for (std::size_t t = 0; t < T; ++t) D[t] += p.squares[s][t];
          // S1(m) = (1/(T−m)) Σ_{t<T−m} [D(t) + D(t+m)], by the recursion Q_m = Q_{m−1} − D(m−1) − D(T−m).
          double Q = 0;
          for (double x : D) Q += 2.0 * x;
          for (std::size_t m = 0; m <= L; ++m) {
            if (m > 0) Q -= D[m - 1] + D[T - m];
            total[m] = Q - 2.0 * A[m];
          }
          total[0] = 0.0;  // exactly, rather than a rounding residue of Q − 2A(0)
        } else {
          for (std::size_t m = 0; m <= L; ++m) total[m] = A[m];
        }
      } else {
        for (const auto& p : partials)
          for (std::size_t m = 0; m <= L; ++m) total[m] += p.direct[s][m];
      }
      for (std::size_t m = 0; m <= L; ++m)
        result.per_species[s][m] = result.weight[m] > 0 ? total[m] / (result.weight[m] * norm) : std::nan("");
    }
    out.samples.push_back(std::move(result));
  }
  out.method = std::string(fft       ? "FFT"
                           : spacing ? "direct"
                                     : "direct pair loop over non-uniform times, lags binned by " + number_text(bin)) +
               ", " +
               (ens.size() > 1 ? std::to_string(ens.size()) + " realizations (files)"
                               : std::to_string(samples.size()) + " time blocks of one file");
  const auto& names = ens.info(0).species_names;
  std::string left, kept;
  for (std::size_t s = 0; s < S; ++s) {
    if (dragged_left_out[s] > 0)
      left += (left.empty() ? "" : ", ") + std::to_string(dragged_left_out[s]) + " of " + names[s];
    if (dragged_kept[s]) kept += (kept.empty() ? "" : ", ") + names[s];
  }
  if (!left.empty()) out.method += "; the dragged particles left out (" + left + ")";
  if (!kept.empty())
    out.method += "; every particle of " + kept +
                  " is dragged, so its MSD includes the drift (second order in the drag; measure D without one)";
  return out;
}

}  // namespace granfd::detail
