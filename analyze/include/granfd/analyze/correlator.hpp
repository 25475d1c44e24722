#pragma once
// The one FFT correlator of granfd (Wiener–Khinchin): for series x(t), t = 0 … T−1, the sums
//   A(m) = Σ_{t=0}^{T−1−m} x(t) x(t+m)            (real series)
//   A(m) = Re Σ_{t=0}^{T−1−m} z*(t) z(t+m)         (complex series, as re + i·im)
// over every origin t, accumulated over many series in frequency space, so that a few inverse
// FFTs at the end give the totals.
//
// Origin blocks: with K > 1 blocks the sums are kept per block of origins,
//   A_j(m) = Σ_{t ∈ [o_j, o_{j+1}), t+m < T} x(t) x(t+m),   o_j = ⌊j T / K⌋,
// for m ≤ max_lag, so that Σ_j A_j(m) = A(m) exactly (every origin in exactly one block) and the
// spread of the blocks' means gives an error bar (batch means) without changing the value. Each
// series is cut into its K blocks, each zero-padded to the next FFTW-fast size ≥ 2·(longest
// block) (a product of 2, 3, 5, 7; not a power of two) and transformed once; a block's sum is its
// own power spectrum plus the cross spectra with the later blocks its lags reach. K = 1 is the
// plain all-origins correlation with one padded transform of size ≥ 2T.
//
// FFTW plans are made once per correlator and reused; a correlator is used by one thread (make
// one per thread and merge()).
#include <complex>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace granfd {

/// The smallest n ≥ target whose prime factors are 2, 3, 5 and 7.
[[nodiscard]] std::size_t next_fast_size(std::size_t target);

class FftCorrelator {
 public:
  enum class Kind { real, complex };
  /// Series of `length` values; `blocks` origin blocks (≥ 1, at most `length`); lags
  /// 0 … min(max_lag, length − 1).
  FftCorrelator(std::size_t length, Kind kind, std::size_t blocks = 1, std::size_t max_lag = SIZE_MAX);
  ~FftCorrelator();
  FftCorrelator(FftCorrelator&&) noexcept;
  FftCorrelator& operator=(FftCorrelator&&) noexcept;

  [[nodiscard]] std::size_t length() const;
  [[nodiscard]] std::size_t blocks() const;
  [[nodiscard]] std::size_t max_lag() const;
  /// o_j, the first origin of block j (o_K = length()).
  [[nodiscard]] std::size_t block_begin(std::size_t j) const;
  /// Adds the autocorrelation of a real series of `length()` values.
  void add(std::span<const double> x);
  /// Adds the autocorrelation of a complex series re + i·im.
  void add(std::span<const double> re, std::span<const double> im);
  /// Adds another correlator's accumulated spectra (same length, kind, blocks and lags).
  void merge(const FftCorrelator& other);
  /// A_j(m) for each block j and m = 0 … max_lag(), summed over every series added.
  [[nodiscard]] std::vector<std::vector<double>> block_sums();
  /// A(m) = Σ_j A_j(m), m = 0 … max_lag().
  [[nodiscard]] std::vector<double> sums();
  void reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace granfd
