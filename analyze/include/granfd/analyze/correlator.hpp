#pragma once
// The one FFT correlator of granfd (Wiener–Khinchin): for series x(t), t = 0 … T−1, the sums
//   A(m) = Σ_{t=0}^{T−1−m} x(t) x(t+m)            (real series)
//   A(m) = Re Σ_{t=0}^{T−1−m} z*(t) z(t+m)         (complex series, as re + i·im)
// accumulated over many series in frequency space (|X(ω)|² summed), so that one inverse FFT
// gives the total. Zero padding to the next FFTW-fast size ≥ 2T (a product of 2, 3, 5, 7; not a
// power of two). FFTW plans are made once per correlator and reused; a correlator is used by one
// thread (make one per thread and merge()).
#include <complex>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace granfd {

/// The smallest n ≥ target whose prime factors are 2, 3, 5 and 7.
[[nodiscard]] std::size_t next_fast_size(std::size_t target);

class FftCorrelator {
 public:
  enum class Kind { real, complex };
  FftCorrelator(std::size_t length, Kind kind);
  ~FftCorrelator();
  FftCorrelator(FftCorrelator&&) noexcept;
  FftCorrelator& operator=(FftCorrelator&&) noexcept;

  [[nodiscard]] std::size_t length() const;
  /// Adds the autocorrelation of a real series of `length()` values.
  void add(std::span<const double> x);
  /// Adds the autocorrelation of a complex series re + i·im.
  void add(std::span<const double> re, std::span<const double> im);
  /// Adds another correlator's accumulated spectrum (same length and kind).
  void merge(const FftCorrelator& other);
  /// A(m) for m = 0 … length()−1, summed over every series added.
  [[nodiscard]] std::vector<double> sums();
  void reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace granfd
