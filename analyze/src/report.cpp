#include "granfd/analyze/report.hpp"

#include <cmath>

#include "granfd/analyze/kinetic_theory.hpp"
#include "granfd/formats/error.hpp"

namespace granfd {

Estimate propagate(const std::vector<Estimate>& x, const std::function<double(const std::vector<double>&)>& f) {
  std::vector<double> v(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) v[k] = x[k].value;
  const double f0 = f(v);
  double var = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!(x[k].error > 0)) {
      if (std::isnan(x[k].error)) var = std::nan("");
      continue;
    }
    const double h = 1e-6 * std::max(std::abs(v[k]), x[k].error);
    auto up = v, down = v;
    up[k] += h, down[k] -= h;
    const double derivative = (f(up) - f(down)) / (2 * h);
    var += derivative * derivative * x[k].error * x[k].error;
  }
  return {f0, std::sqrt(var)};
}

AnalysisReport analyze(Ensemble& ens, ObservableSet wanted, bool strict) {
  AnalysisReport r;
  const std::size_t S = ens.n_species();
  for (std::size_t s = 0; s < S; ++s) {
    SpeciesReport sp;
    sp.name = ens.species_name(s), sp.count = ens.count(s), sp.mass = ens.mass(s), sp.fraction = ens.fraction(s);
    r.species.push_back(sp);
  }
  auto attempt = [&](bool want, const char* name, auto compute, auto& into) {
    if (!want) return;
    try {
      into = compute(ens);
    } catch (const InputError& e) {
      if (strict) throw;
      r.notes.push_back(std::string("skipped ") + name + ": " + e.what());
    }
  };
  attempt(wanted.temperature, "temperature", compute_temperature, r.temperature);
  attempt(wanted.msd, "msd", compute_msd, r.msd);
  attempt(wanted.mobility, "mobility", compute_mobility, r.mobility);
  attempt(wanted.response, "response", compute_response, r.response);

  if (r.temperature) {
    r.notes.push_back("temperature: " + r.temperature->method);
    for (std::size_t s = 0; s < S; ++s) r.species[s].temperature = r.temperature->species[s];
    r.global.temperature = r.temperature->global;
  }
  if (r.msd) {
    r.notes.push_back("msd: " + r.msd->method +
                      "; D from B(τ) ≈ 2Dτ (standard convention ⟨|Δr|²⟩ = 2dDτ; the paper's D is half) over τ in [" +
                      number_text(r.msd->fit_begin) + ", " + number_text(r.msd->fit_end) + "]");
    for (std::size_t s = 0; s < S; ++s) r.species[s].diffusion = r.msd->diffusion[s];
    r.global.diffusion = r.msd->global_diffusion;
  }
  if (r.mobility) {
    r.notes.push_back("mobility: " + r.mobility->method + ", μ from χ(τ) ≈ μτ over τ in [" +
                      number_text(r.mobility->fit_begin) + ", " + number_text(r.mobility->fit_end) + "]");
    for (std::size_t s = 0; s < S; ++s)
      if (std::isfinite(r.mobility->mobility[s].value)) r.species[s].mobility = r.mobility->mobility[s];
    if (std::isfinite(r.mobility->global_mobility.value)) r.global.mobility = r.mobility->global_mobility;
  }
  if (r.response) {
    r.notes.push_back("response: " + r.response->method);
    for (std::size_t s = 0; s < S; ++s) r.species[s].rc_temperature = r.response->rc_temperature[s];
    r.global.rc_temperature = r.response->global_rc_temperature;
    r.global.rc_curvature = r.response->global_rc_curvature;
  }
  if (const auto& physics = ens.info(0).physics; physics && ens.info(0).box.volume() > 0) {
    KineticTheoryInput in;
    in.physics = *physics;
    for (std::size_t s = 0; s < S; ++s) {
      in.mass.push_back(ens.mass(s));
      in.number_density.push_back(static_cast<double>(ens.count(s)) / ens.info(0).box.volume());
    }
    if (const auto T = gaussian_temperatures(in)) {
      for (std::size_t s = 0; s < S; ++s) r.species[s].theory_temperature = (*T)[s];
      r.notes.push_back(std::string("theory: Gaussian Enskog–Boltzmann stationary T_s (Barrat & Trizac 2002), χ = ") +
                        (physics->method == "edmd" ? "Henderson" : "1"));
    }
  }
  auto ratio = [](const std::vector<double>& v) { return v[0] / v[1]; };
  for (auto& sp : r.species) {
    if (sp.diffusion && sp.mobility) sp.einstein_temperature = propagate({*sp.diffusion, *sp.mobility}, ratio);
    if (sp.einstein_temperature && sp.temperature)
      sp.einstein_ratio = propagate({*sp.einstein_temperature, *sp.temperature}, ratio);
    if (sp.rc_temperature && sp.temperature) sp.rc_ratio = propagate({*sp.rc_temperature, *sp.temperature}, ratio);
  }
  if (r.global.diffusion && r.global.mobility)
    r.global.einstein_temperature = propagate({*r.global.diffusion, *r.global.mobility}, ratio);
  bool all = true;
  std::vector<Estimate> inputs;
  for (const auto& sp : r.species) {
    all = all && sp.diffusion && sp.temperature;
    if (sp.diffusion && sp.temperature) inputs.push_back(*sp.diffusion), inputs.push_back(*sp.temperature);
  }
  if (all && !inputs.empty()) {
    std::vector<double> x;
    for (const auto& sp : r.species) x.push_back(sp.fraction);
    r.global.einstein_prediction = propagate(inputs, [x](const std::vector<double>& v) {
      double num = 0, den = 0;
      for (std::size_t s = 0; s < x.size(); ++s) num += x[s] * v[2 * s], den += x[s] * v[2 * s] / v[2 * s + 1];
      return num / den;
    });
  }
  return r;
}

}  // namespace granfd
