#pragma once
// Per-particle time-series correlations summed per species, the engine behind B_s(τ) (MSD) and
// C_s(τ): for each file the series of every particle over the window are built in batches that
// fit the memory budget, correlated over every pair of frames (all origins; FFT, or directly),
// and summed. The sums are kept per sample: a file of an ensemble, or, for a single file, each
// of `blocks` blocks of origins (pairs whose earlier frame lies in the block), so that the
// weighted mean of the samples is exactly the all-origins estimator and their spread the error
// bar. The MSD and the velocity autocorrelation leave out the particles a drag pulls where their
// species has others.
#include <vector>

#include "granfd/analyze/ensemble.hpp"
#include "granfd/analyze/observables.hpp"

namespace granfd::detail {

enum class SeriesKind {
  displacement,  ///< u_a(t) = r_a(t) − r_a(t0), every axis: Σ ⟨(u(t+m) − u(t))²⟩
  transverse,    ///< z(t) = v_y(t) e^{i k x(t)}: Σ Re ⟨z*(t) z(t+m)⟩
  /// u_a(t) as above and the Malliavin weight Q_a(t) − Q_a(t0): Σ ⟨(u(t+m) − u(t))(Q(t+m) − Q(t))⟩,
  /// as [MSD of u + Q − MSD of u − Q] / 4 (the displacement engine on the series u ± Q)
  displacement_weight,
  /// the velocities as complex pairs z = v_x + i v_y (and v_z + i·0 in d = 3):
  /// Σ Re ⟨z*(t) z(t+m)⟩ = Σ_a ⟨v_a(t) v_a(t+m)⟩, per axis (normalised by d)
  velocity,
};

struct SampleCorrelation {
  std::vector<std::vector<double>> per_species;  ///< [s][m]: Σ over particles of s (and axes), averaged over origins
  std::vector<double> weight;                    ///< [m]: number of origins behind lag m (for weighting samples)
};

struct CorrelationSamples {
  std::vector<SampleCorrelation> samples;
  double lag_step = 0;
  /// Lags up to here have error bars from samples that share no frames at that lag (half an
  /// origin block for one file; every lag for an ensemble of files).
  double trusted_lag = 0;
  /// The time one origin block of one file spans (0 for an ensemble of files: nothing shared).
  double block_span = 0;
  std::string method;                 ///< how, including which dragged particles the MSD left out
  std::vector<std::string> notes;     ///< the max-lag choice and caps
  std::vector<std::string> warnings;  ///< ambiguous unwrapping, one line each
};

/// Runs the engine over every sample of the ensemble up to the longest lag asked for.
[[nodiscard]] CorrelationSamples correlate_series(Ensemble& ensemble, SeriesKind kind, double wave_number);

/// The engine's samples as curves per species and of the global Σ x_s (…)_s, each sample weighted
/// by its origins.
struct SpeciesCurves {
  std::vector<CurveSamples> species;
  CurveSamples global;
};
[[nodiscard]] SpeciesCurves species_curves(const CorrelationSamples& correlation, const Ensemble& ensemble);

/// factor × the long-time slope of one of the engine's curves (`what`, e.g. "B_A(τ)"): its fit
/// window (the options' --fit, else automatic, into `fit`), the jackknifed slope, and the
/// engine's warnings (unwrapping) on it.
[[nodiscard]] Estimate long_time_slope(const CorrelationSamples& correlation, const CurveSamples& samples,
                                       const AnalysisOptions& options, const std::string& what, double factor,
                                       LinearFitWindow& fit);

}  // namespace granfd::detail
