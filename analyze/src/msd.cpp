#include <cmath>

#include "granfd/analyze/observables.hpp"
#include "granfd/core/error.hpp"
#include "series_correlation.hpp"

namespace granfd {

DiffusionResult compute_msd(Ensemble& ens) {
  ens.require(Field::position, "the MSD");
  const auto corr = detail::correlate_series(ens, detail::SeriesKind::displacement, 0.0);
  const std::size_t S = ens.n_species();
  DiffusionResult r;
  r.method = corr.method;
  r.notes = corr.notes;
  const auto [per_species, global] = detail::species_curves(corr, ens);
  // D from the slope of the all-origins curve over its window (B ≈ 2Dτ), the error by jackknife
  // over the independent samples; each curve its own window.
  auto diffusion = [&](const CurveSamples& samples, const std::string& name, LinearFitWindow& fit) {
    return detail::long_time_slope(corr, samples, ens.options(), "B_" + name + "(τ)", 0.5, fit);
  };
  r.fits.resize(S);
  for (std::size_t s = 0; s < S; ++s) {
    r.msd.push_back(per_species[s].result(corr.lag_step));
    r.diffusion.push_back(diffusion(per_species[s], ens.species_name(s), r.fits[s]));
  }
  r.global_msd = global.result(corr.lag_step);
  r.global_diffusion = diffusion(global, "global", r.global_fit);
  return r;
}

}  // namespace granfd
