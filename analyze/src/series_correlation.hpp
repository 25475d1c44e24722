#pragma once
// Per-particle time-series correlations summed per species, the engine behind B_s(τ) (MSD) and
// C_s(τ): for each sample (a file, or a time block of one file) the series of every particle are
// built in batches that fit the memory budget, correlated by FFT (or directly), and summed. The
// MSD leaves out the particles a drag pulls where their species has others.
#include <vector>

#include "granfd/analyze/ensemble.hpp"

namespace granfd::detail {

enum class SeriesKind {
  displacement,  ///< u_a(t) = r_a(t) − r_a(t0), every axis: Σ ⟨(u(t+m) − u(t))²⟩
  transverse,    ///< z(t) = v_y(t) e^{i k x(t)}: Σ Re ⟨z*(t) z(t+m)⟩
};

struct SampleCorrelation {
  std::vector<std::vector<double>> per_species;  ///< [s][m]: Σ over particles of s (and axes), averaged over origins
  std::vector<double> weight;                    ///< [m]: number of origins behind lag m (for weighting samples)
};

struct CorrelationSamples {
  std::vector<SampleCorrelation> samples;
  double lag_step = 0;
  std::string method;  ///< how, including which dragged particles the MSD left out
};

/// Runs the engine over every sample of the ensemble up to the longest lag asked for.
[[nodiscard]] CorrelationSamples correlate_series(Ensemble& ensemble, SeriesKind kind, double wave_number);

}  // namespace granfd::detail
