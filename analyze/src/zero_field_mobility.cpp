// χ_s(τ) = (1/(d N_s)) Σ_{i∈s} Σ_a ⟨[x_i,a(t+τ) − x_i,a(t)] [Q_i,a(t+τ) − Q_i,a(t)]⟩ over all
// origins t, from the Malliavin weights Q of an unperturbed run (fields.hpp, driving.hpp): the
// response to a constant force switched on at t, without applying one.
#include <cmath>

#include "granfd/analyze/observables.hpp"
#include "granfd/core/error.hpp"
#include "series_correlation.hpp"

namespace granfd {

MobilityResult compute_zero_field_mobility(Ensemble& ens) {
  ens.require(Field::position | Field::malliavin_weight, "the zero-field mobility");
  const std::size_t S = ens.n_species();
  // A species the thermostat does not drive has no noise to weigh: its Q stays 0.
  std::vector<bool> driven(S, true);
  for (std::size_t k = 0; k < ens.size(); ++k)
    if (const auto& physics = ens.info(k).physics; physics && physics->coupled.size() == S)
      for (std::size_t s = 0; s < S; ++s) driven[s] = driven[s] && physics->coupled[s] != 0;
  const auto corr = detail::correlate_series(ens, detail::SeriesKind::displacement_weight, 0.0);
  MobilityResult r;
  const auto [per_species, global] = detail::species_curves(corr, ens);
  auto mobility = [&](const CurveSamples& samples, const std::string& name, LinearFitWindow& fit) {
    return detail::long_time_slope(corr, samples, ens.options(), "χ_" + name + "(τ)", 1.0, fit);
  };
  bool all_driven = true;
  r.fits.resize(S);
  for (std::size_t s = 0; s < S; ++s) {
    all_driven = all_driven && driven[s];
    if (driven[s]) {
      r.chi.push_back(per_species[s].result(corr.lag_step));
      r.mobility.push_back(mobility(per_species[s], ens.species_name(s), r.fits[s]));
    } else {
      r.chi.push_back(Curve{});
      r.mobility.push_back(Estimate{std::nan(""), std::nan(""), 0,
                                    "not coupled to the thermostat: no noise to weigh (measure it with a drag)"});
    }
  }
  if (all_driven) {
    r.global_chi = global.result(corr.lag_step);
    r.global_mobility = mobility(global, "global", r.global_fit);
  } else {
    r.global_mobility = Estimate{std::nan(""), std::nan(""), 0, "not every species is driven"};
  }
  r.method = "zero field: Malliavin weights of the thermostat's noise (no drag), " + corr.method;
  for (const auto& n : corr.notes) r.method += "; " + n;
  return r;
}

}  // namespace granfd
