#include "granfd/analyze/correlator.hpp"

#include <fftw3.h>

#include <algorithm>
#include <mutex>
#include <utility>

#include "granfd/core/error.hpp"

namespace granfd {

namespace {
// FFTW's planner is not thread-safe; execution of distinct plans is.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

struct Plan {
  fftw_plan plan = nullptr;
  Plan() = default;
  explicit Plan(fftw_plan p) : plan(p) {}
  Plan(Plan&& o) noexcept : plan(std::exchange(o.plan, nullptr)) {}
  Plan& operator=(Plan&& o) noexcept {
    std::swap(plan, o.plan);
    return *this;
  }
  ~Plan() {
    if (plan) {
      std::lock_guard lock(planner_mutex());
      fftw_destroy_plan(plan);
    }
  }
};

struct Buffer {  // fftw_malloc'd, for SIMD alignment
  void* data = nullptr;
  explicit Buffer(std::size_t bytes) : data(bytes > 0 ? fftw_malloc(bytes) : nullptr) {
    if (bytes > 0 && !data) throw StateError("FFT buffer: out of memory");
  }
  Buffer(Buffer&& o) noexcept : data(std::exchange(o.data, nullptr)) {}
  Buffer& operator=(Buffer&& o) noexcept {
    std::swap(data, o.data);
    return *this;
  }
  ~Buffer() { fftw_free(data); }
};
}  // namespace

std::size_t next_fast_size(std::size_t target) {
  for (std::size_t n = std::max<std::size_t>(target, 1);; ++n) {
    std::size_t m = n;
    for (std::size_t p : {2U, 3U, 5U, 7U})
      while (m % p == 0) m /= p;
    if (m == 1) return n;
  }
}

struct FftCorrelator::Impl {
  std::size_t T, K, L, n, spectrum;
  Kind kind;
  std::vector<std::size_t> origin;  // o_0 … o_K
  Buffer time, freq;
  Plan forward, backward;
  std::vector<double> power;                               // [j][ω]: Σ |X_j(ω)|²
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (j, q > j) whose cross sums lags ≤ L reach
  std::vector<std::complex<double>> cross;                 // [pair][ω]: Σ X_j*(ω) X_q(ω)
  std::vector<std::complex<double>> current;               // [j][ω]: this series' block spectra (only with pairs)

  Impl(std::size_t length, Kind k, std::size_t blocks, std::size_t max_lag)
      : T(length),
        K(std::clamp<std::size_t>(blocks, 1, std::max<std::size_t>(length, 1))),
        L(std::min(max_lag, length > 0 ? length - 1 : 0)),
        n(0),
        spectrum(0),
        kind(k),
        time(0),
        freq(0) {
    for (std::size_t j = 0; j <= K; ++j) origin.push_back(j * T / K);
    std::size_t longest = 0;
    for (std::size_t j = 0; j < K; ++j) longest = std::max(longest, origin[j + 1] - origin[j]);
    n = next_fast_size(2 * std::max<std::size_t>(longest, 1));
    spectrum = kind == Kind::real ? n / 2 + 1 : n;
    time = Buffer(sizeof(fftw_complex) * n);
    freq = Buffer(sizeof(fftw_complex) * n);
    for (std::size_t j = 0; j < K; ++j)
      for (std::size_t q = j + 1; q < K && origin[q] < origin[j + 1] + L; ++q) pairs.emplace_back(j, q);
    power.assign(K * spectrum, 0.0);
    cross.assign(pairs.size() * spectrum, 0.0);
    if (!pairs.empty()) current.assign(K * spectrum, 0.0);
    std::lock_guard lock(planner_mutex());
    auto* t = static_cast<double*>(time.data);
    auto* tc = static_cast<fftw_complex*>(time.data);
    auto* f = static_cast<fftw_complex*>(freq.data);
    const int size = static_cast<int>(n);
    if (kind == Kind::real) {
      forward = Plan(fftw_plan_dft_r2c_1d(size, t, f, FFTW_ESTIMATE));
      backward = Plan(fftw_plan_dft_c2r_1d(size, f, t, FFTW_ESTIMATE));
    } else {
      forward = Plan(fftw_plan_dft_1d(size, tc, f, FFTW_FORWARD, FFTW_ESTIMATE));
      backward = Plan(fftw_plan_dft_1d(size, f, tc, FFTW_BACKWARD, FFTW_ESTIMATE));
    }
    if (!forward.plan || !backward.plan)
      throw StateError("FFTW could not plan a transform of size " + std::to_string(n));
  }

  // The block's spectrum is in `freq`: add its power, keep it for the cross sums.
  void accumulate_block(std::size_t j) {
    const auto* f = static_cast<const fftw_complex*>(freq.data);
    double* p = power.data() + j * spectrum;
    for (std::size_t w = 0; w < spectrum; ++w) p[w] += f[w][0] * f[w][0] + f[w][1] * f[w][1];
    if (!current.empty())
      for (std::size_t w = 0; w < spectrum; ++w) current[j * spectrum + w] = {f[w][0], f[w][1]};
  }
  void accumulate_cross() {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const std::complex<double>* a = current.data() + pairs[k].first * spectrum;
      const std::complex<double>* b = current.data() + pairs[k].second * spectrum;
      std::complex<double>* c = cross.data() + k * spectrum;
      for (std::size_t w = 0; w < spectrum; ++w) c[w] += std::conj(a[w]) * b[w];
    }
  }
  // Inverse transform of the spectrum now in `freq`; value at circular lag k.
  double lag_value(std::size_t k) const {
    if (kind == Kind::real) return static_cast<const double*>(time.data)[k];
    // FFTW's backward transform is e^{+iωm}: Σ_ω Z_j*(ω) Z_q(ω) e^{iωm} = n Σ_t z_j*(t) z_q(t+m).
    return static_cast<const fftw_complex*>(time.data)[k][0];
  }
};

FftCorrelator::FftCorrelator(std::size_t length, Kind kind, std::size_t blocks, std::size_t max_lag)
    : m_impl(std::make_unique<Impl>(length, kind, blocks, max_lag)) {}
FftCorrelator::~FftCorrelator() = default;
FftCorrelator::FftCorrelator(FftCorrelator&&) noexcept = default;
FftCorrelator& FftCorrelator::operator=(FftCorrelator&&) noexcept = default;

std::size_t FftCorrelator::length() const { return m_impl->T; }
std::size_t FftCorrelator::blocks() const { return m_impl->K; }
std::size_t FftCorrelator::max_lag() const { return m_impl->L; }
std::size_t FftCorrelator::block_begin(std::size_t j) const { return m_impl->origin[j]; }

void FftCorrelator::add(std::span<const double> x) {
  Impl& c = *m_impl;
  auto* t = static_cast<double*>(c.time.data);
  for (std::size_t j = 0; j < c.K; ++j) {
    const std::size_t a = c.origin[j], b = c.origin[j + 1];
    std::copy(x.begin() + static_cast<std::ptrdiff_t>(a), x.begin() + static_cast<std::ptrdiff_t>(b), t);
    std::fill(t + (b - a), t + c.n, 0.0);
    fftw_execute(c.forward.plan);
    c.accumulate_block(j);
  }
  c.accumulate_cross();
}

void FftCorrelator::add(std::span<const double> re, std::span<const double> im) {
  Impl& c = *m_impl;
  auto* t = static_cast<fftw_complex*>(c.time.data);
  for (std::size_t j = 0; j < c.K; ++j) {
    const std::size_t a = c.origin[j], b = c.origin[j + 1];
    for (std::size_t k = a; k < b; ++k) t[k - a][0] = re[k], t[k - a][1] = im[k];
    for (std::size_t k = b - a; k < c.n; ++k) t[k][0] = t[k][1] = 0.0;
    fftw_execute(c.forward.plan);
    c.accumulate_block(j);
  }
  c.accumulate_cross();
}

void FftCorrelator::merge(const FftCorrelator& other) {
  for (std::size_t w = 0; w < m_impl->power.size(); ++w) m_impl->power[w] += other.m_impl->power[w];
  for (std::size_t w = 0; w < m_impl->cross.size(); ++w) m_impl->cross[w] += other.m_impl->cross[w];
}

std::vector<std::vector<double>> FftCorrelator::block_sums() {
  Impl& c = *m_impl;
  auto* f = static_cast<fftw_complex*>(c.freq.data);
  const double scale = 1.0 / static_cast<double>(c.n);
  std::vector<std::vector<double>> out(c.K, std::vector<double>(c.L + 1, 0.0));
  for (std::size_t j = 0; j < c.K; ++j) {
    const double* p = c.power.data() + j * c.spectrum;
    for (std::size_t w = 0; w < c.spectrum; ++w) f[w][0] = p[w], f[w][1] = 0.0;
    fftw_execute(c.backward.plan);
    const std::size_t length = c.origin[j + 1] - c.origin[j];
    for (std::size_t m = 0; m <= c.L && m < length; ++m) out[j][m] += c.lag_value(m) * scale;
  }
  // Pairs (t, t+m) with t in block j and t+m in block q: the cross sum at δ = m − (o_q − o_j),
  // nonzero for −|block j| < δ < |block q|, which the padding to n ≥ 2·(longest) keeps unaliased.
  for (std::size_t k = 0; k < c.pairs.size(); ++k) {
    const auto [j, q] = c.pairs[k];
    const std::complex<double>* x = c.cross.data() + k * c.spectrum;
    for (std::size_t w = 0; w < c.spectrum; ++w) f[w][0] = x[w].real(), f[w][1] = x[w].imag();
    fftw_execute(c.backward.plan);
    const auto offset = static_cast<std::int64_t>(c.origin[q] - c.origin[j]);
    const auto length_j = static_cast<std::int64_t>(c.origin[j + 1] - c.origin[j]);
    const auto length_q = static_cast<std::int64_t>(c.origin[q + 1] - c.origin[q]);
    const auto n = static_cast<std::int64_t>(c.n);
    for (std::size_t m = 0; m <= c.L; ++m) {
      const std::int64_t delta = static_cast<std::int64_t>(m) - offset;
      if (delta <= -length_j || delta >= length_q) continue;
      out[j][m] += c.lag_value(static_cast<std::size_t>((delta + n) % n)) * scale;
    }
  }
  return out;
}

std::vector<double> FftCorrelator::sums() {
  const auto blocks = block_sums();
  std::vector<double> total(m_impl->L + 1, 0.0);
  for (const auto& b : blocks)
    for (std::size_t m = 0; m < total.size(); ++m) total[m] += b[m];
  return total;
}

void FftCorrelator::reset() {
  std::fill(m_impl->power.begin(), m_impl->power.end(), 0.0);
  std::fill(m_impl->cross.begin(), m_impl->cross.end(), 0.0);
}

}  // namespace granfd
