#include <cmath>

#include "granfd/analyze/observables.hpp"
#include "series_correlation.hpp"

namespace granfd {

DiffusionResult compute_msd(Ensemble& ens) {
  ens.require(Field::position, "the MSD");
  const auto corr = detail::correlate_series(ens, detail::SeriesKind::displacement, 0.0);
  const std::size_t S = ens.n_species();
  DiffusionResult r;
  r.method = corr.method;
  std::vector<CurveSamples> per_species(S);
  CurveSamples global;
  for (const auto& sample : corr.samples) {
    std::vector<double> g(sample.weight.size(), 0.0);
    for (std::size_t s = 0; s < S; ++s) {
      per_species[s].add(sample.per_species[s], sample.weight);
      for (std::size_t m = 0; m < g.size(); ++m) g[m] += ens.fraction(s) * sample.per_species[s][m];
    }
    global.add(g, sample.weight);
  }
  for (std::size_t s = 0; s < S; ++s) r.msd.push_back(per_species[s].result(corr.lag_step));
  r.global_msd = global.result(corr.lag_step);
  const auto& options = ens.options();
  const auto window = diffusive_window(r.global_msd);
  r.fit_begin = options.fit_begin.value_or(window.first);
  r.fit_end = options.fit_end.value_or(window.second);
  // D per sample from the slope of its own curve over the window (B ≈ 2Dτ), then mean ± error
  // over the independent samples.
  auto diffusion = [&](const CurveSamples& samples) {
    return slope_over_samples(samples, corr.lag_step, r.fit_begin, r.fit_end, 0.5);
  };
  for (std::size_t s = 0; s < S; ++s) r.diffusion.push_back(diffusion(per_species[s]));
  r.global_diffusion = diffusion(global);
  return r;
}

}  // namespace granfd
