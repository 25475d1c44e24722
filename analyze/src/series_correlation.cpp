#include "series_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <thread>

#include "granfd/analyze/correlator.hpp"
#include "granfd/analyze/observables.hpp"
#include "granfd/core/error.hpp"
#include "huge_page_allocator.hpp"
#include "products.hpp"

namespace granfd::detail {

namespace {

// The per-particle series of a kind: d displacements, re and im of v_y e^{ikx}, or d of u + Q and
// d of u − Q.
std::size_t components_of(SeriesKind kind, std::size_t d) {
  switch (kind) {
    case SeriesKind::displacement:
      return d;
    case SeriesKind::transverse:
      return 2;
    case SeriesKind::displacement_weight:
      return 2 * d;
    case SeriesKind::velocity:
      return 2 * ((d + 1) / 2);
  }
  return d;
}

struct Sample {
  std::size_t file, first, last;  // frames [first, last)
};

// Per thread: the running sums of one sample.
struct Partial {
  std::vector<FftCorrelator> correlators;    // per species (FFT mode)
  std::vector<std::vector<double>> squares;  // [s][t]: Σ u(t)² (displacement, FFT mode)
  std::vector<std::vector<double>> direct;  // [j·S + s][m]: Σ_{t in origin block j} of the lag-m product (direct mode)
};

using SeriesBuffer = std::vector<double, HugePageAllocator<double>>;

// The series of particles [p0, p0 + np) over the sample's frames, [particle][component][t]:
// displacements from each particle's first position (so no precision is lost far from the
// origin), or v_y cos(kx), v_y sin(kx), or the displacements plus and minus the Malliavin weights
// (components u_a + Q_a for a < d, then u_a − Q_a).
void fill_series(TrajectoryReader& reader, const Sample& sample, SeriesKind kind, double wave_number,
                 Unwrapper& unwrapper, bool from_start, std::size_t p0, std::size_t np, SeriesBuffer& series) {
  const auto d = static_cast<std::size_t>(reader.info().dimension);
  const std::size_t T = sample.last - sample.first;
  const bool displacement = kind == SeriesKind::displacement || kind == SeriesKind::displacement_weight;
  const std::size_t components = components_of(kind, d);
  const FieldSet read_fields = kind == SeriesKind::displacement ? unwrapper.required_fields()
                               : kind == SeriesKind::transverse ? (Field::position | Field::velocity)
                               : kind == SeriesKind::velocity   ? FieldSet(Field::velocity)
                                                                : unwrapper.required_fields() | Field::malliavin_weight;
  // [particle][component][t]; every element is written below, so the buffer of the previous
  // batch is reused as it is (zeroing it cost as much as the FFTs: bench_msd, perf).
  series.resize(np * components * T);
  FrameBlock block;
  const std::size_t chunk = reader.preferred_block_frames();
  for (std::size_t first = from_start ? 0 : sample.first; first < sample.last; first += chunk) {
    const std::size_t count = std::min(chunk, sample.last - first);
    block = reader.read_particles(first, count, read_fields, p0, np, std::move(block));
    std::span<const double> x = displacement                   ? unwrapper.unwrap(block)
                                : kind == SeriesKind::velocity ? std::span<const double>(block.velocity)
                                                               : std::span<const double>(block.position);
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
    } else if (kind == SeriesKind::displacement_weight) {
      const double* q = block.malliavin_weight.data();
      for (std::size_t i = 0; i < np; ++i)
        for (std::size_t a = 0; a < d; ++a) {
          double* plus = series.data() + (i * 2 * d + a) * T + t0;
          double* minus = series.data() + (i * 2 * d + d + a) * T + t0;
          for (std::size_t t = 0; t + skip < count; ++t) {
            const std::size_t k = (t + skip) * stride + i * d + a;
            plus[t] = x[k] + q[k];
            minus[t] = x[k] - q[k];
          }
        }
    } else if (kind == SeriesKind::velocity) {
      for (std::size_t i = 0; i < np; ++i)
        for (std::size_t a = 0; a < components; ++a) {
          double* out_series = series.data() + (i * components + a) * T + t0;
          for (std::size_t t = 0; t + skip < count; ++t)
            out_series[t] = a < d ? x[(t + skip) * stride + i * d + a] : 0.0;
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
  if (displacement)  // relative to each particle's own origin: no precision lost
    for (std::size_t c = 0; c < np * components; ++c) {
      const double origin = series[c * T];
      for (std::size_t t = 0; t < T; ++t) series[c * T + t] -= origin;
    }
}

}  // namespace

SpeciesCurves species_curves(const CorrelationSamples& corr, const Ensemble& ens) {
  const std::size_t S = ens.n_species();
  SpeciesCurves out;
  out.species.resize(S);
  // One sample per file of an ensemble, or per origin block of one file: the same samples for
  // every curve of the engine (B_s, χ_s at zero field, C_s), so their fits are jackknifed jointly.
  const std::string source = ens.size() > 1 ? "files" : "origin blocks";
  for (auto& c : out.species) c.set_source(source), c.set_block_span(corr.block_span);
  out.global.set_source(source), out.global.set_block_span(corr.block_span);
  for (const auto& sample : corr.samples) {
    std::vector<double> g(sample.weight.size(), 0.0);
    for (std::size_t s = 0; s < S; ++s) {
      out.species[s].add(sample.per_species[s], sample.weight);
      for (std::size_t m = 0; m < g.size(); ++m) g[m] += ens.fraction(s) * sample.per_species[s][m];
    }
    out.global.add(g, sample.weight);
  }
  return out;
}

Estimate long_time_slope(const CorrelationSamples& corr, const CurveSamples& samples, const AnalysisOptions& options,
                         const std::string& what, double factor, LinearFitWindow& fit) {
  fit = linear_fit_window(samples, corr.lag_step, options.fit_begin, options.fit_end, corr.trusted_lag, what);
  Estimate slope = fitted_slope(samples, corr.lag_step, fit, factor);
  for (const auto& w : corr.warnings) add_warning(slope, w);
  return slope;
}

namespace {

// What every file of one correlation shares: the series' kind and shape, the lags and the origin
// blocks.
struct Plan {
  SeriesKind kind;
  double wave_number;
  std::size_t S, d;
  std::size_t components;         // per particle (components_of)
  std::size_t slots;              // sums per species: one, or two (u + Q in slot s, u − Q in slot S + s)
  bool displacement;              // the MSD engine (S1 − 2A), else the transverse current's product
  std::optional<double> spacing;  // uniform frame spacing, if any
  bool fft;
  std::size_t threads;
  double bin = INFINITY;  // the lag step
  std::size_t K = 1;      // origin blocks (one file), else 1
  std::size_t L = 1;      // the longest lag, in bins
  bool one_file;
};

// The lag step (the smallest frame spacing for non-uniform times), the origin blocks and the
// longest lag: asked for, else half an origin block of a single file (the longest lag whose
// blocks' error bars stay nearly independent) or a quarter of the shortest file of an ensemble;
// never beyond the window, and never silently cut (the choice and caps go to out.notes).
void plan_lags(Ensemble& ens, Plan& plan, CorrelationSamples& out) {
  const auto& options = ens.options();
  plan.bin = plan.spacing.value_or(INFINITY);
  if (!plan.spacing)
    for (std::size_t k = 0; k < ens.size(); ++k) {
      const auto& t = ens.info(k).time;
      for (std::size_t f = ens.frames(k).first + 1; f < ens.frames(k).second; ++f)
        plan.bin = std::min(plan.bin, t[f] - t[f - 1]);
    }
  const double bin = plan.bin;
  out.lag_step = bin;
  double shortest_span = INFINITY;
  for (std::size_t k = 0; k < ens.size(); ++k) {
    const auto [a, b] = ens.frames(k);
    shortest_span = std::min(shortest_span, ens.info(k).time[b - 1] - ens.info(k).time[a]);
  }
  const std::size_t T0 = ens.frames(0).second - ens.frames(0).first;
  const bool one_file = plan.one_file;
  // Origin blocks of at least 8 frames: a shorter block gives no error bar at any useful lag.
  const std::size_t K = one_file ? std::clamp<std::size_t>(options.blocks, 1, std::max<std::size_t>(1, T0 / 8)) : 1;
  plan.K = K;
  if (one_file && K < options.blocks)
    out.notes.push_back(option_name("blocks") + " " + std::to_string(options.blocks) + ": " + std::to_string(K) +
                        " origin blocks used (at least 8 frames each)");
  const double block_span = shortest_span / static_cast<double>(K);
  out.trusted_lag = one_file ? (K > 1 ? 0.5 * block_span : 0.0) : shortest_span;
  out.block_span = one_file && K > 1 ? block_span : 0.0;
  const auto lags_of = [&](double tau) { return static_cast<std::size_t>(std::floor(tau / bin + 1e-9)); };
  std::size_t L = 0;
  if (options.max_lag) {
    L = lags_of(*options.max_lag);
    if (L > lags_of(shortest_span)) {
      out.notes.push_back(option_name("max-lag") + " " + number_text(*options.max_lag) +
                          " is beyond the window; the curves stop at " +
                          number_text(static_cast<double>(lags_of(shortest_span)) * bin));
      L = lags_of(shortest_span);
    }
    if (one_file && static_cast<double>(L) * bin > out.trusted_lag * (1 + 1e-9))
      out.notes.push_back("lags beyond " + number_text(out.trusted_lag) + " (half of one of the " + std::to_string(K) +
                          " origin blocks) have error bars from blocks that share frames: too small; numbers fitted "
                          "there are flagged");
  } else {
    L = one_file ? lags_of(K > 1 ? 0.5 * block_span : 0.5 * shortest_span) : lags_of(0.25 * shortest_span);
    out.notes.push_back("curves to lag " + number_text(static_cast<double>(std::max<std::size_t>(L, 1)) * bin) +
                        (one_file ? (K > 1 ? " (half of one of the " + std::to_string(K) + " origin blocks; " +
                                                 option_name("max-lag") + " for more)"
                                           : " (half the window)")
                                  : " (a quarter of the shortest window; " + option_name("max-lag") + " for more)"));
  }
  plan.L = std::max<std::size_t>(L, 1);
}

// For the method's note: the most dragged particles left out of a species in any file, and the
// species kept although dragged (all of its particles are).
struct DragNote {
  explicit DragNote(std::size_t species = 0) : left_out(species, 0), kept(species, false) {}
  std::vector<std::size_t> left_out;
  std::vector<bool> kept;
};

// The MSD leaves out the particles a drag pulls, in every species that has others: their drift
// adds (μξτ)² to their squared displacement, second order in ξ but growing as τ². Marks them in
// left_out and returns the particles kept per species.
std::vector<std::size_t> leave_out_dragged(const Ensemble& ens, const TrajectoryInfo& info, const Plan& plan,
                                           std::vector<char>& left_out, DragNote& note) {
  const std::size_t S = plan.S;
  left_out.assign(info.n_particles, 0);
  std::vector<std::size_t> included(S);
  for (std::size_t s = 0; s < S; ++s) included[s] = ens.count(s);
  if ((!plan.displacement && plan.kind != SeriesKind::velocity) || !info.markers.has_drag) return included;
  const auto tagged = info.markers.drag.tagged_per_species(info.species, S);
  for (const auto i : info.markers.drag.tagged) {
    const auto s = static_cast<std::size_t>(info.species[static_cast<std::size_t>(i)]);
    if (tagged[s] < ens.count(s)) left_out[static_cast<std::size_t>(i)] = 1, --included[s];
  }
  for (std::size_t s = 0; s < S; ++s) {
    note.left_out[s] = std::max(note.left_out[s], ens.count(s) - included[s]);
    note.kept[s] = note.kept[s] || (tagged[s] > 0 && included[s] == ens.count(s));
  }
  return included;
}

// One file's frames, its origin blocks, and (non-uniform times) the pairs of frames behind each
// binned lag.
struct FileWindow {
  Sample sample;
  std::size_t T, Lf;
  std::vector<std::size_t> origin;  // block j is frames [origin[j], origin[j + 1])
  const std::vector<double>* times;
  std::vector<std::vector<double>> pairs;  // [j][m]: frame pairs (t, t') with t in block j at lag bin m

  [[nodiscard]] std::size_t block_of(std::size_t t) const {
    return static_cast<std::size_t>(std::upper_bound(origin.begin(), origin.end(), t) - origin.begin()) - 1;
  }
  [[nodiscard]] std::size_t bin_of(std::size_t f1, std::size_t f2, double bin) const {
    return static_cast<std::size_t>(std::llround(((*times)[sample.first + f2] - (*times)[sample.first + f1]) / bin));
  }
};

FileWindow file_window(const Ensemble& ens, std::size_t file, const Plan& plan) {
  FileWindow w{Sample{file, ens.frames(file).first, ens.frames(file).second}, 0, 0, {}, &ens.info(file).time, {}};
  w.T = w.sample.last - w.sample.first;
  w.Lf = std::min(plan.L, w.T - 1);
  w.origin.resize(plan.K + 1);
  for (std::size_t j = 0; j <= plan.K; ++j) w.origin[j] = j * w.T / plan.K;
  w.pairs.assign(plan.K, std::vector<double>(w.Lf + 1, 0.0));
  if (!plan.spacing)
    for (std::size_t f1 = 0; f1 < w.T; ++f1)
      for (std::size_t f2 = f1; f2 < w.T; ++f2)
        if (const auto m = w.bin_of(f1, f2, plan.bin); m <= w.Lf) w.pairs[w.block_of(f1)][m] += 1;
  return w;
}

// Adds particle i's series (`base`, of species s) to the thread's sums: into the FFT correlators
// (and the running squares of the MSD), or the direct sums, pair (t, t+m) to the origin block of t.
void accumulate_particle(const Plan& plan, const FileWindow& w, const double* base, std::size_t s, Partial& p) {
  const std::size_t T = w.T, K = plan.K, slots = plan.slots, Lf = w.Lf;
  auto direct = [&](std::size_t slot, auto product) {
    if (plan.spacing) {
      for (std::size_t j = 0; j < K; ++j) {
        auto& acc = p.direct[j * slots + slot];
        for (std::size_t m = 0; m <= Lf; ++m) {
          double sum = 0;
          const std::size_t end = std::min(w.origin[j + 1], T - m);
          for (std::size_t t = w.origin[j]; t < end; ++t) sum += product(t, t + m);
          acc[m] += sum;
        }
      }
    } else {
      for (std::size_t f1 = 0; f1 < T; ++f1) {
        auto& acc = p.direct[w.block_of(f1) * slots + slot];
        for (std::size_t f2 = f1; f2 < T; ++f2)
          if (const auto m = w.bin_of(f1, f2, plan.bin); m <= Lf) acc[m] += product(f1, f2);
      }
    }
  };
  if (plan.displacement) {
    for (std::size_t c = 0; c < plan.components; ++c) {
      const double* u = base + c * T;
      const std::size_t slot = c < plan.d ? s : plan.S + s;
      if (plan.fft) {
        p.correlators[slot].add({u, T});
        for (std::size_t t = 0; t < T; ++t) p.squares[slot][t] += u[t] * u[t];
      } else {
        direct(slot, [u](std::size_t t1, std::size_t t2) { return (u[t2] - u[t1]) * (u[t2] - u[t1]); });
      }
    }
  } else {
    for (std::size_t c = 0; c + 1 < plan.components; c += 2) {  // complex pairs: one, or two for v in d = 3
      const double* re = base + c * T;
      const double* im = base + (c + 1) * T;
      if (plan.fft)
        p.correlators[s].add({re, T}, {im, T});
      else
        direct(s, [re, im](std::size_t t1, std::size_t t2) { return re[t1] * re[t2] + im[t1] * im[t2]; });
    }
  }
}

// One slot's sums over every thread, per origin block and lag: for the MSD by FFT,
// S1_j(m) − 2A_j(m) with S1_j(m) = Σ_{t ∈ block j, t+m < T} [D(t) + D(t+m)] from the running sums of D.
std::vector<std::vector<double>> reduce_slot(const Plan& plan, const FileWindow& w, std::vector<Partial>& partials,
                                             std::size_t slot) {
  const std::size_t T = w.T, K = plan.K, Lf = w.Lf;
  std::vector<std::vector<double>> total(K, std::vector<double>(Lf + 1, 0.0));
  if (!plan.fft) {
    for (const auto& p : partials)
      for (std::size_t j = 0; j < K; ++j)
        for (std::size_t m = 0; m <= Lf; ++m) total[j][m] += p.direct[j * plan.slots + slot][m];
    return total;
  }
  for (std::size_t th = 1; th < partials.size(); ++th)
    partials[0].correlators[slot].merge(partials[th].correlators[slot]);
  const auto A = partials[0].correlators[slot].block_sums();
  if (!plan.displacement) return A;
  std::vector<double> prefix(T + 1, 0.0);
  for (std::size_t t = 0; t < T; ++t) {
    double D = 0;
    for (const auto& p : partials) D += p.squares[slot][t];
    prefix[t + 1] = prefix[t] + D;
  }
  for (std::size_t j = 0; j < K; ++j)
    for (std::size_t m = 1; m <= Lf; ++m) {
      const std::size_t end = std::min(w.origin[j + 1], T - m);
      if (end <= w.origin[j]) continue;
      const double S1 = (prefix[end] - prefix[w.origin[j]]) + (prefix[end + m] - prefix[w.origin[j] + m]);
      total[j][m] = S1 - 2.0 * A[j][m];
    }  // total[j][0] = 0 exactly, rather than a rounding residue of S1 − 2A(0)
  return total;
}

// One file's share: its origin blocks' curves, the unwrapping's warnings, whether it unwrapped by
// minimum image, and the dragged particles it left out or kept.
struct FileCorrelation {
  std::vector<SampleCorrelation> blocks;
  std::vector<std::string> warnings;
  bool minimum_image = false;
  DragNote note;
};

// One file's correlation, per origin block, normalised per particle (and axis) and per origin.
FileCorrelation correlate_file(Ensemble& ens, std::size_t file, const Plan& plan) {
  FileCorrelation result;
  result.note = DragNote(plan.S);
  DragNote& note = result.note;
  const auto& options = ens.options();
  auto& reader = ens.reader(file);
  const auto& info = reader.info();
  const FileWindow w = file_window(ens, file, plan);
  const std::size_t T = w.T, K = plan.K, S = plan.S, Lf = w.Lf, threads = plan.threads;
  Unwrapper unwrapper(info, options.unwrap);
  const bool from_start = plan.displacement && unwrapper.mode() == UnwrapMode::minimum_image;
  result.minimum_image = from_start;
  const std::size_t budget_particles =
      std::max<std::size_t>(1, options.memory_budget / (sizeof(double) * T * plan.components));
  const std::size_t N = info.n_particles;
  std::vector<char> left_out;
  const std::vector<std::size_t> included = leave_out_dragged(ens, info, plan, left_out, note);

  std::vector<Partial> partials(threads);
  for (auto& p : partials) {
    if (plan.fft) {
      for (std::size_t s = 0; s < plan.slots; ++s)
        p.correlators.emplace_back(T, plan.displacement ? FftCorrelator::Kind::real : FftCorrelator::Kind::complex, K,
                                   Lf);
      if (plan.displacement) p.squares.assign(plan.slots, std::vector<double>(T, 0.0));
    } else {
      p.direct.assign(K * plan.slots, std::vector<double>(Lf + 1, 0.0));  // [j·slots + slot][m]
    }
  }
  SeriesBuffer series;
  for (std::size_t p0 = 0; p0 < N; p0 += budget_particles) {
    const std::size_t np = std::min(budget_particles, N - p0);
    if (from_start && p0 > 0) unwrapper = Unwrapper(info, options.unwrap);
    fill_series(reader, w.sample, plan.kind, plan.wave_number, unwrapper, from_start, p0, np, series);
    for (const auto& warning : unwrapper.warnings())
      if (std::find(result.warnings.begin(), result.warnings.end(), warning) == result.warnings.end())
        result.warnings.push_back(warning);
    auto work = [&](std::size_t thread) {
      for (std::size_t i = thread; i < np; i += threads)
        if (left_out[p0 + i] == 0)
          accumulate_particle(plan, w, series.data() + i * plan.components * T,
                              static_cast<std::size_t>(info.species[p0 + i]), partials[thread]);
    };
    if (threads == 1) {
      work(0);
    } else {
      std::vector<std::thread> pool;
      for (std::size_t th = 0; th < threads; ++th) pool.emplace_back(work, th);
      for (auto& th : pool) th.join();
    }
  }
  std::vector<SampleCorrelation> blocks(K);
  for (std::size_t j = 0; j < K; ++j) {
    blocks[j].per_species.assign(S, std::vector<double>(Lf + 1, 0.0));
    for (std::size_t m = 0; m <= Lf; ++m) {
      const std::size_t end = std::min(w.origin[j + 1], T - m);
      blocks[j].weight.push_back(plan.spacing ? static_cast<double>(end > w.origin[j] ? end - w.origin[j] : 0)
                                              : w.pairs[j][m]);
    }
  }
  for (std::size_t slot = 0; slot < plan.slots; ++slot) {
    const std::size_t s = slot % S;
    const bool per_axis = plan.displacement || plan.kind == SeriesKind::velocity;
    const double norm = static_cast<double>(included[s]) * (per_axis ? static_cast<double>(plan.d) : 1.0);
    const auto total = reduce_slot(plan, w, partials, slot);
    // The weight kind: slot s adds MSD(u + Q)/4, slot S + s subtracts MSD(u − Q)/4.
    const double sign = plan.kind != SeriesKind::displacement_weight ? 1.0 : slot < S ? 0.25 : -0.25;
    for (std::size_t j = 0; j < K; ++j)
      for (std::size_t m = 0; m <= Lf; ++m)
        blocks[j].per_species[s][m] +=
            blocks[j].weight[m] > 0 ? sign * total[j][m] / (blocks[j].weight[m] * norm) : std::nan("");
  }
  result.blocks = std::move(blocks);
  return result;
}

const char* product_name(SeriesKind kind) {
  switch (kind) {
    case SeriesKind::displacement:
      return "msd";
    case SeriesKind::transverse:
      return "transverse";
    case SeriesKind::displacement_weight:
      return "zero_field";
    case SeriesKind::velocity:
      return "vacf";
  }
  return "msd";
}

// A file's share as products (Ensemble's record mode) and back (replay), where the curves must
// stop at the lag this ensemble's plan gives them: partials made to other lags do not merge.
void put_file(Ensemble& ens, std::size_t file, const Plan& plan, const FileCorrelation& c) {
  Archive& a = ens.products();
  const std::string key = Ensemble::product_key(file, product_name(plan.kind));
  std::vector<std::vector<std::vector<double>>> per_species;  // [block][s][m]
  std::vector<std::vector<double>> weights;                   // [block][m]
  for (const auto& b : c.blocks) per_species.push_back(b.per_species), weights.push_back(b.weight);
  put_curve_sets(a, key + "/per_species", per_species);
  put_curves(a, key + "/weight", weights);
  put_lines(a, key + "/warnings", c.warnings);
  a.numbers[key + "/minimum_image"] = {c.minimum_image ? 1.0 : 0.0};
  a.numbers[key + "/dragged_left_out"] = {c.note.left_out.begin(), c.note.left_out.end()};
  a.numbers[key + "/dragged_kept"] = {c.note.kept.begin(), c.note.kept.end()};
}

FileCorrelation get_file(const Ensemble& ens, std::size_t file, const Plan& plan) {
  const Archive& a = ens.products();
  const std::string where = ens.product_source(file);
  const std::string key = Ensemble::product_key(file, product_name(plan.kind));
  FileCorrelation c;
  const std::size_t T = ens.frames(file).second - ens.frames(file).first, lags = std::min(plan.L, T - 1) + 1;
  auto per_species = get_curve_sets(a, key + "/per_species", where);
  auto weights = get_curves(a, key + "/weight", where);
  if (per_species.size() != weights.size())
    throw FormatError(where + ": " + key + " has curves and weights of other numbers of origin blocks");
  for (std::size_t j = 0; j < weights.size(); ++j) {
    SampleCorrelation b{std::move(per_species[j]), std::move(weights[j])};
    if (b.weight.size() != lags && !b.weight.empty())
      throw InputError(where + ": its partial's curves stop at lag " +
                       number_text(static_cast<double>(b.weight.size() - 1) * plan.bin) + ", this ensemble's at " +
                       number_text(static_cast<double>(lags - 1) * plan.bin) +
                       " (the shortest window of all the files sets it): make every partial with the same " +
                       option_name("max-lag"));
    if (b.per_species.size() != plan.S || b.weight.empty())
      throw FormatError(where + ": " + key + " is not one curve per species and a weight per lag");
    for (const auto& curve : b.per_species)
      if (curve.size() != lags) throw FormatError(where + ": " + key + " has curves of other lengths than its weights");
    c.blocks.push_back(std::move(b));
  }
  c.warnings = get_lines(a, key + "/warnings", where);
  c.minimum_image = a.number(key + "/minimum_image", where) != 0;
  c.note = DragNote();
  for (double x : a.number_array(key + "/dragged_left_out", where))
    c.note.left_out.push_back(static_cast<std::size_t>(x));
  for (double x : a.number_array(key + "/dragged_kept", where)) c.note.kept.push_back(x != 0);
  if (c.note.left_out.size() != plan.S || c.note.kept.size() != plan.S)
    throw FormatError(where + ": " + key + " has drag notes for another number of species");
  return c;
}

// How the curves were computed, for the report: the method, the error bars' samples, the
// unwrapping and the dragged particles left out or kept.
std::string describe_method(const Ensemble& ens, const Plan& plan, bool minimum_image, const DragNote& note) {
  std::string method =
      std::string(plan.fft       ? "FFT"
                  : plan.spacing ? "direct"
                                 : "direct pair loop over non-uniform times, lags binned by " + number_text(plan.bin)) +
      " over all origins, " +
      (plan.one_file ? (plan.K > 1 ? "error bars over " + std::to_string(plan.K) + " blocks of origins of one file"
                                   : "one file without blocks: no error bars")
                     : "error bars over " + std::to_string(ens.size()) + " realizations (files)");
  if (minimum_image)
    method +=
        "; positions unwrapped by minimum image between frames (the file has no images): a displacement "
        "over L/2 between two frames is taken for a shorter one the other way";
  const auto& names = ens.info(0).species_names;
  std::string left, kept;
  for (std::size_t s = 0; s < plan.S; ++s) {
    if (note.left_out[s] > 0) left += (left.empty() ? "" : ", ") + std::to_string(note.left_out[s]) + " of " + names[s];
    if (note.kept[s]) kept += (kept.empty() ? "" : ", ") + names[s];
  }
  if (!left.empty()) method += "; the dragged particles left out (" + left + ")";
  if (!kept.empty())
    method += "; every particle of " + kept +
              (plan.kind == SeriesKind::velocity ? " is dragged, so its velocity autocorrelation includes the drift"
                                                 : " is dragged, so its MSD includes the drift") +
              " (second order in the drag; measure D without one)";
  return method;
}

}  // namespace

CorrelationSamples correlate_series(Ensemble& ens, SeriesKind kind, double wave_number) {
  const auto& options = ens.options();
  Plan plan{};
  plan.kind = kind;
  plan.wave_number = wave_number;
  plan.S = ens.n_species();
  plan.d = static_cast<std::size_t>(ens.dimension());
  plan.components = components_of(kind, plan.d);
  plan.slots = kind == SeriesKind::displacement_weight ? 2 * plan.S : plan.S;
  plan.displacement = kind == SeriesKind::displacement || kind == SeriesKind::displacement_weight;
  plan.spacing = ens.frame_spacing();
  plan.fft = !options.direct && plan.spacing.has_value();
  plan.threads = std::max<std::size_t>(1, options.threads);
  // A partial's files are part of a larger ensemble: never origin blocks of one file.
  plan.one_file = ens.size() == 1 && !recording(ens);
  CorrelationSamples out;
  plan_lags(ens, plan, out);
  DragNote note(plan.S);
  bool minimum_image = false;
  for (std::size_t file = 0; file < ens.size(); ++file) {
    FileCorrelation c = per_file(
        ens, file, product_name(plan.kind), [&] { return correlate_file(ens, file, plan); },
        [&](const FileCorrelation& f) { put_file(ens, file, plan, f); }, [&] { return get_file(ens, file, plan); });
    for (auto& block : c.blocks) out.samples.push_back(std::move(block));
    for (const auto& w : c.warnings)
      if (std::find(out.warnings.begin(), out.warnings.end(), w) == out.warnings.end()) out.warnings.push_back(w);
    minimum_image = minimum_image || c.minimum_image;
    for (std::size_t s = 0; s < plan.S; ++s)
      note.left_out[s] = std::max(note.left_out[s], c.note.left_out[s]), note.kept[s] = note.kept[s] || c.note.kept[s];
  }
  out.method = describe_method(ens, plan, minimum_image, note);
  return out;
}

}  // namespace granfd::detail
