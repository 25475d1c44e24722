#include "granfd/analyze/correlator.hpp"

#include <fftw3.h>

#include <algorithm>
#include <mutex>
#include <utility>

#include "granfd/formats/error.hpp"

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
  explicit Buffer(std::size_t bytes) : data(fftw_malloc(bytes)) {
    if (!data) throw StateError("FFT buffer: out of memory");
  }
  Buffer(Buffer&& o) noexcept : data(std::exchange(o.data, nullptr)) {}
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
  std::size_t T, n;
  Kind kind;
  Buffer time, freq;
  Plan forward, backward;
  std::vector<double> power;  // Σ |X(ω)|², ω = 0 … n/2 (real) or n−1 (complex)
  Impl(std::size_t length, Kind k)
      : T(length),
        n(next_fast_size(2 * length)),
        kind(k),
        time(sizeof(fftw_complex) * n),
        freq(sizeof(fftw_complex) * n) {
    std::lock_guard lock(planner_mutex());
    auto* t = static_cast<double*>(time.data);
    auto* tc = static_cast<fftw_complex*>(time.data);
    auto* f = static_cast<fftw_complex*>(freq.data);
    const int size = static_cast<int>(n);
    if (kind == Kind::real) {
      forward = Plan(fftw_plan_dft_r2c_1d(size, t, f, FFTW_ESTIMATE));
      backward = Plan(fftw_plan_dft_c2r_1d(size, f, t, FFTW_ESTIMATE));
      power.assign(n / 2 + 1, 0.0);
    } else {
      forward = Plan(fftw_plan_dft_1d(size, tc, f, FFTW_FORWARD, FFTW_ESTIMATE));
      backward = Plan(fftw_plan_dft_1d(size, f, tc, FFTW_BACKWARD, FFTW_ESTIMATE));
      power.assign(n, 0.0);
    }
    if (!forward.plan || !backward.plan)
      throw StateError("FFTW could not plan a transform of size " + std::to_string(n));
  }
};

FftCorrelator::FftCorrelator(std::size_t length, Kind kind) : m_impl(std::make_unique<Impl>(length, kind)) {}
FftCorrelator::~FftCorrelator() = default;
FftCorrelator::FftCorrelator(FftCorrelator&&) noexcept = default;
FftCorrelator& FftCorrelator::operator=(FftCorrelator&&) noexcept = default;

std::size_t FftCorrelator::length() const { return m_impl->T; }

void FftCorrelator::add(std::span<const double> x) {
  Impl& c = *m_impl;
  auto* t = static_cast<double*>(c.time.data);
  std::copy(x.begin(), x.end(), t);
  std::fill(t + x.size(), t + c.n, 0.0);
  fftw_execute(c.forward.plan);
  const auto* f = static_cast<const fftw_complex*>(c.freq.data);
  for (std::size_t w = 0; w < c.power.size(); ++w) c.power[w] += f[w][0] * f[w][0] + f[w][1] * f[w][1];
}

void FftCorrelator::add(std::span<const double> re, std::span<const double> im) {
  Impl& c = *m_impl;
  auto* t = static_cast<fftw_complex*>(c.time.data);
  for (std::size_t k = 0; k < re.size(); ++k) t[k][0] = re[k], t[k][1] = im[k];
  for (std::size_t k = re.size(); k < c.n; ++k) t[k][0] = t[k][1] = 0.0;
  fftw_execute(c.forward.plan);
  const auto* f = static_cast<const fftw_complex*>(c.freq.data);
  for (std::size_t w = 0; w < c.power.size(); ++w) c.power[w] += f[w][0] * f[w][0] + f[w][1] * f[w][1];
}

void FftCorrelator::merge(const FftCorrelator& other) {
  for (std::size_t w = 0; w < m_impl->power.size(); ++w) m_impl->power[w] += other.m_impl->power[w];
}

std::vector<double> FftCorrelator::sums() {
  Impl& c = *m_impl;
  auto* f = static_cast<fftw_complex*>(c.freq.data);
  for (std::size_t w = 0; w < c.power.size(); ++w) f[w][0] = c.power[w], f[w][1] = 0.0;
  fftw_execute(c.backward.plan);
  std::vector<double> out(c.T);
  const double scale = 1.0 / static_cast<double>(c.n);
  if (c.kind == Kind::real) {
    const auto* t = static_cast<const double*>(c.time.data);
    for (std::size_t m = 0; m < c.T; ++m) out[m] = t[m] * scale;
  } else {
    // FFTW's backward transform is e^{+iωm}: Σ_ω |Z(ω)|² e^{iωm} = n Σ_t z(t+m) z*(t).
    const auto* t = static_cast<const fftw_complex*>(c.time.data);
    for (std::size_t m = 0; m < c.T; ++m) out[m] = t[m][0] * scale;
  }
  return out;
}

void FftCorrelator::reset() { std::fill(m_impl->power.begin(), m_impl->power.end(), 0.0); }

}  // namespace granfd
