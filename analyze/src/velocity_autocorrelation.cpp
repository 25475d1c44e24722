// The velocity autocorrelation per species, Z_s(τ) = (1/(d N_s)) Σ_i ⟨v_i(t)·v_i(t+τ)⟩ over every
// origin (the correlation engine's velocity kind: FFT, origin blocks or files as samples), and its
// running Green–Kubo integral D_s(t) = ∫_0^t Z_s(τ) dτ (trapezoids), whose plateau is D_s in the
// standard convention (⟨|Δr|²⟩ = 2dDt): B_s(t) = 2 ∫_0^t (t − τ) Z_s(τ) dτ. Each sample's curve
// is integrated, so D_s(t)'s error bar is over the same samples as Z_s's. With a drag, the
// dragged particles of a species that has others are left out (their drift adds (μξ)²).
#include "granfd/analyze/observables.hpp"
#include "granfd/analyze/report.hpp"
#include "granfd/core/error.hpp"
#include "series_correlation.hpp"

namespace granfd {

namespace {

// ∫_0^{mΔ} of one sample's curve, by trapezoids (NaN from the first lag without a value).
std::vector<double> running_integral(const std::vector<double>& z, double step) {
  std::vector<double> out(z.size(), 0.0);
  for (std::size_t m = 1; m < z.size(); ++m) out[m] = out[m - 1] + 0.5 * (z[m - 1] + z[m]) * step;
  return out;
}

}  // namespace

void report_velocity_autocorrelation(Ensemble& ens, AnalysisReport& r) {
  ens.require(Field::velocity, "the velocity autocorrelation");
  const auto corr = detail::correlate_series(ens, detail::SeriesKind::velocity, 0.0);
  const std::size_t S = ens.n_species();
  const auto [per_species, global] = detail::species_curves(corr, ens);
  auto green_kubo = [&](const CurveSamples& z) {
    CurveSamples d;
    d.set_source(z.source());
    for (std::size_t k = 0; k < corr.samples.size(); ++k)
      d.add(running_integral(z.values()[k], corr.lag_step), corr.samples[k].weight);
    return d.result(corr.lag_step);
  };
  for (std::size_t s = 0; s < S; ++s) {
    r.curves.push_back({"vacf_" + ens.species_name(s), s, per_species[s].result(corr.lag_step)});
    r.curves.push_back({"green_kubo_" + ens.species_name(s), s, green_kubo(per_species[s])});
  }
  r.curves.push_back({"vacf_global", S, global.result(corr.lag_step)});
  r.curves.push_back({"green_kubo_global", S, green_kubo(global)});
  r.notes.push_back("vacf: " + corr.method +
                    "; Z_s(τ) = ⟨v(t)·v(t+τ)⟩/d per particle, and the running Green–Kubo D_s(t) = ∫_0^t Z_s "
                    "(standard convention)");
  for (const auto& n : corr.notes) r.notes.push_back("vacf: " + n);
}

}  // namespace granfd
