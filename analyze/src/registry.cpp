#include "granfd/analyze/registry.hpp"

#include <cmath>
#include <sstream>

#include "granfd/analyze/report.hpp"
#include "granfd/core/error.hpp"

namespace granfd {

namespace {

// "A [37.5, 125] (τ_c 6.45), B […], global [49.6, 125]": the fit windows, for the method notes.
std::string window_text(const Ensemble& ens, const std::vector<LinearFitWindow>& fits, const LinearFitWindow& global,
                        bool with_global) {
  std::string text;
  for (std::size_t s = 0; s < ens.n_species() && s < fits.size(); ++s)
    if (ens.count(s) > 0)
      text += (text.empty() ? "" : ", ") + ens.species_name(s) + " [" + short_number(fits[s].begin) + ", " +
              short_number(fits[s].end) + "] (τ_c " + short_number(fits[s].crossover) + ")";
  if (with_global && !ens.holds_part_of_the_system())
    text += ", global [" + short_number(global.begin) + ", " + short_number(global.end) + "]";
  return text;
}

void add_curve(AnalysisReport& r, std::string name, std::size_t species, const Curve& c) {
  r.curves.push_back({std::move(name), species, c});
}

void report_temperature(Ensemble& ens, AnalysisReport& r) {
  r.temperature = compute_temperature(ens);
  const std::size_t S = ens.n_species();
  r.notes.push_back("temperature: " + r.temperature->method);
  for (std::size_t s = 0; s < S; ++s) r.species[s].temperature = r.temperature->species[s];
  for (std::size_t s = 1; s < S; ++s) r.species[s].temperature_ratio = r.temperature->ratio[s];
  r.global.temperature = r.temperature->global;
}

void report_msd(Ensemble& ens, AnalysisReport& r) {
  r.msd = compute_msd(ens);
  const std::size_t S = ens.n_species();
  const auto& m = *r.msd;
  r.notes.push_back("msd: " + m.method +
                    "; D from B(τ) ≈ 2D(τ − τ_c) (standard convention ⟨|Δr|²⟩ = 2dDτ; the paper's D is half), "
                    "fitted over τ in " +
                    window_text(ens, m.fits, m.global_fit, true));
  for (const auto& n : m.notes) r.notes.push_back("msd: " + n);
  for (std::size_t s = 0; s < S; ++s)
    if (ens.count(s) > 0) r.species[s].diffusion = m.diffusion[s];
  if (!ens.holds_part_of_the_system()) r.global.diffusion = m.global_diffusion;
  for (std::size_t s = 0; s < S; ++s) add_curve(r, "msd_" + ens.species_name(s), s, m.msd[s]);
  add_curve(r, "msd_global", S, m.global_msd);
  r.fits["diffusion"] = {m.fits, m.global_fit, true};
}

bool zero_field(const Ensemble& ens) {
  bool weights = true;
  for (std::size_t k = 0; k < ens.size(); ++k) weights = weights && ens.info(k).fields.contains(Field::malliavin_weight);
  const MobilityMethod m = ens.options().mobility;
  return m == MobilityMethod::zero_field || (m == MobilityMethod::automatic && weights);
}

void report_mobility(Ensemble& ens, AnalysisReport& r) {
  r.mobility = zero_field(ens) ? compute_zero_field_mobility(ens) : compute_mobility(ens);
  const std::size_t S = ens.n_species();
  const auto& m = *r.mobility;
  const bool global = std::isfinite(m.global_mobility.value);
  r.notes.push_back("mobility: " + m.method + ", μ from χ(τ) ≈ μ(τ − τ_c) over τ in " +
                    window_text(ens, m.fits, m.global_fit, global));
  for (std::size_t s = 0; s < S; ++s)
    if (ens.count(s) > 0 && std::isfinite(m.mobility[s].value)) r.species[s].mobility = m.mobility[s];
  if (!ens.holds_part_of_the_system() && global) r.global.mobility = m.global_mobility;
  for (std::size_t s = 0; s < S; ++s) add_curve(r, "chi_" + ens.species_name(s), s, m.chi[s]);
  if (!m.global_chi.value.empty()) add_curve(r, "chi_global", S, m.global_chi);
  r.fits["mobility"] = {m.fits, m.global_fit, global};
}

void report_response(Ensemble& ens, AnalysisReport& r) {
  r.response = compute_response(ens);
  const std::size_t S = ens.n_species();
  const auto& m = *r.response;
  r.notes.push_back("response: " + m.method);
  for (std::size_t s = 0; s < S; ++s) r.species[s].rc_temperature = m.rc_temperature[s];
  r.global.rc_temperature = m.global_rc_temperature;
  r.global.rc_curvature = m.global_rc_curvature;
  for (std::size_t s = 0; s < S; ++s) {
    add_curve(r, "response_" + ens.species_name(s), s, m.response[s]);
    add_curve(r, "correlation_" + ens.species_name(s), s, m.correlation[s]);
  }
  add_curve(r, "response_global", S, m.global_response);
  add_curve(r, "correlation_global", S, m.global_correlation);
}

using Products = std::vector<std::string>;

}  // namespace

void report_velocity_autocorrelation(Ensemble& ens, AnalysisReport& r);  // velocity_autocorrelation.cpp
void report_current_spectra(Ensemble& ens, AnalysisReport& r);           // current_spectra.cpp

const std::vector<Analysis>& analyses() {
  static const std::vector<Analysis> table = {
      {"temperature", "partial temperatures T_s and the global T", [](const Ensemble&) { return Products{"temperature"}; },
       report_temperature},
      {"msd", "mean-square displacement B_s(t) and D_s", [](const Ensemble&) { return Products{"msd"}; }, report_msd},
      {"mobility", "mobility chi_s(t) and mu_s from the drag markers or the Malliavin weights (zero field)",
       [](const Ensemble& e) { return Products{zero_field(e) ? "zero_field" : "drag"}; }, report_mobility},
      {"response", "staggered response R_s(t) and correlation C_s(t) from the kick markers",
       [](const Ensemble&) { return Products{"response", "transverse"}; }, report_response},
      {"vacf", "velocity autocorrelation Z_s(t) and the running Green-Kubo D_s(t) (asked for by name)",
       [](const Ensemble&) { return Products{"vacf"}; }, report_velocity_autocorrelation, false},
      {"currents", "momentum current spectra S_perp(k), S_par(k) and the viscosity of the longest wavelengths (asked "
                   "for by name)",
       [](const Ensemble&) { return Products{"currents"}; }, report_current_spectra, false},
  };
  return table;
}

std::string analysis_names() {
  std::string out;
  for (const auto& a : analyses()) out += (out.empty() ? "" : ", ") + a.name;
  return out;
}

ObservableSet::ObservableSet() : m_on(analyses().size(), 0) {}

ObservableSet ObservableSet::defaults() {
  ObservableSet s;
  for (std::size_t k = 0; k < analyses().size(); ++k) s.m_on[k] = analyses()[k].by_default ? 1 : 0;
  return s;
}

ObservableSet ObservableSet::of(const std::vector<std::string>& names, const std::string& option) {
  ObservableSet s;
  for (const auto& name : names) {
    std::size_t k = 0;
    while (k < analyses().size() && analyses()[k].name != name) ++k;
    if (k == analyses().size()) throw InputError(option + ": '" + name + "' is not one of " + analysis_names());
    s.m_on[k] = 1;
  }
  return s;
}

ObservableSet ObservableSet::parse(const std::string& comma_list, const std::string& option) {
  std::vector<std::string> names;
  std::stringstream list(comma_list);
  std::string item;
  while (std::getline(list, item, ',')) names.push_back(item);
  return of(names, option);
}

bool ObservableSet::contains(std::string_view name) const {
  for (std::size_t k = 0; k < analyses().size(); ++k)
    if (analyses()[k].name == name) return m_on[k] != 0;
  return false;
}

std::vector<double> ObservableSet::flags() const { return {m_on.begin(), m_on.end()}; }

ObservableSet ObservableSet::from_flags(const std::vector<double>& flags, const std::string& where) {
  if (flags.size() != analyses().size())
    throw FormatError(where + ": analysis/wanted has " + std::to_string(flags.size()) + " flags, this granfd has " +
                      std::to_string(analyses().size()) + " analyses (" + analysis_names() + ")");
  ObservableSet s;
  for (std::size_t k = 0; k < flags.size(); ++k) s.m_on[k] = flags[k] != 0 ? 1 : 0;
  return s;
}

}  // namespace granfd
