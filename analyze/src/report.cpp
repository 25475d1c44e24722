#include "granfd/analyze/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <map>

#include "granfd/analyze/kinetic_theory.hpp"
#include "granfd/analyze/mode_sum.hpp"
#include "granfd/core/error.hpp"
#include "granfd/core/method_traits.hpp"
#include "products.hpp"

namespace granfd {

Estimate propagate(const std::vector<Estimate>& x, const std::function<double(const std::vector<double>&)>& f) {
  std::vector<double> v(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) v[k] = x[k].value;
  const double f0 = f(v);
  std::size_t samples = 0;
  std::string warning;
  for (const auto& e : x) {
    if (e.samples > 0) samples = samples == 0 ? e.samples : std::min(samples, e.samples);
    if (!e.warning.empty() && warning.find(e.warning) == std::string::npos)
      warning += (warning.empty() ? "" : "; ") + e.warning;
  }
  // The inputs jackknifed over one set of samples (the set most of them share) are combined
  // sample by sample: f of the k-th leave-one-out values, whose spread carries their correlation
  // (D_s and μ_s of one set of files or origin blocks are correlated: r = 0.67 for B's of the
  // quickstart). The others enter by linear propagation, as independent.
  std::map<std::string, std::size_t> sets;
  for (const auto& e : x)
    if (e.error > 0 && !e.replicates.empty()) ++sets[e.replicate_of];
  std::string joint;
  std::size_t most = 0;
  for (const auto& [set, count] : sets)
    if (count > most) joint = set, most = count;
  std::vector<bool> in_joint(x.size(), false);
  for (std::size_t k = 0; k < x.size(); ++k)
    in_joint[k] = !joint.empty() && x[k].error > 0 && x[k].replicate_of == joint;
  double var = 0;
  Estimate out{f0, 0.0, samples, warning};
  if (!joint.empty()) {
    const std::size_t n =
        x[static_cast<std::size_t>(std::find(in_joint.begin(), in_joint.end(), true) - in_joint.begin())]
            .replicates.size();
    std::vector<double> leave(n);
    for (std::size_t r = 0; r < n; ++r) {
      auto u = v;
      for (std::size_t k = 0; k < x.size(); ++k)
        if (in_joint[k]) u[k] = x[k].replicates[r];
      leave[r] = f(u);
    }
    const double e = student_t_factor(n) * jackknife_error(leave);
    var += e * e;
    out.replicates = std::move(leave);
    out.replicate_of = joint;
  }
  bool independent = false;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (in_joint[k]) continue;
    if (!(x[k].error > 0)) {
      if (std::isnan(x[k].error)) var = std::nan("");
      continue;
    }
    independent = true;
    const double h = 1e-6 * std::max(std::abs(v[k]), x[k].error);
    auto up = v, down = v;
    up[k] += h, down[k] -= h;
    const double derivative = (f(up) - f(down)) / (2 * h);
    var += derivative * derivative * x[k].error * x[k].error;
  }
  // A result that also depends on independent inputs is no longer a function of the set alone.
  if (independent) out.replicates.clear(), out.replicate_of.clear();
  out.error = std::sqrt(var);
  return out;
}

namespace {

std::string sigma_text(double z) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", z);
  return b;
}

// "lhs = rhs within zσ" or "lhs differs from rhs by zσ", from the difference and its error.
Check make_check(const std::string& subject, const std::string& lhs, const std::string& rhs, const Estimate& difference,
                 const std::string& detail) {
  Check c;
  c.subject = subject;
  c.relation = lhs + " = " + rhs;
  c.sigmas = std::abs(difference.value) / difference.error;
  c.verdict = c.sigmas < 2 ? "holds" : c.sigmas < 3 ? "tension" : "violated";
  c.text = subject + ": " +
           (c.sigmas < 2 ? lhs + " = " + rhs + " within " + sigma_text(c.sigmas) + " sigma"
                         : lhs + " differs from " + rhs + " by " + sigma_text(c.sigmas) + " sigma" +
                               (c.sigmas < 3 ? " (below 3 sigma: not decided)" : "")) +
           (detail.empty() ? "" : " (" + detail + ")");
  c.warning = difference.warning;
  if (!c.warning.empty()) c.text += "; NOT TRUSTED: an input is flagged (see warnings)";
  return c;
}

bool usable(const std::optional<Estimate>& e) {
  return e && std::isfinite(e->value) && std::isfinite(e->error) && e->error > 0;
}

// A ratio's distance from 1, with the ratio's error, samples and flags.
Estimate minus_one(const Estimate& ratio) { return {ratio.value - 1, ratio.error, ratio.samples, ratio.warning}; }

// The paper's Eq. (global), D/μ = Σ x_s D_s / Σ x_s D_s/T_s, of v = [D_1, T_1, D_2, T_2, …]
// (anything after the species is not read).
double eq_global(const std::vector<double>& x, const std::vector<double>& v) {
  double num = 0, den = 0;
  for (std::size_t s = 0; s < x.size(); ++s) num += x[s] * v[2 * s], den += x[s] * v[2 * s] / v[2 * s + 1];
  return num / den;
}

}  // namespace

std::vector<std::string> AnalysisReport::warnings() const {
  std::vector<std::string> out;
  auto add = [&](const std::string& name, const std::optional<Estimate>& e) {
    if (e && !e->warning.empty()) out.push_back(name + ": " + e->warning);
  };
  for (const auto& sp : species) {
    add("T_" + sp.name, sp.temperature), add("D_" + sp.name, sp.diffusion), add("mu_" + sp.name, sp.mobility);
    if (!species.empty()) add("T_" + sp.name + "/T_" + species.front().name, sp.temperature_ratio);
    add("T_RC_" + sp.name, sp.rc_temperature);
  }
  add("T", global.temperature), add("D", global.diffusion), add("mu", global.mobility);
  add("T_RC", global.rc_temperature);
  return out;
}

namespace {

// The species rows of the report, and the note on files that hold part of the system.
AnalysisReport species_rows(const Ensemble& ens) {
  AnalysisReport r;
  r.notes = ens.notes();
  const std::size_t S = ens.n_species();
  for (std::size_t s = 0; s < S; ++s) {
    SpeciesReport sp;
    sp.name = ens.species_name(s), sp.count = ens.system_count(s), sp.mass = ens.mass(s), sp.fraction = ens.fraction(s);
    r.species.push_back(sp);
  }
  if (ens.holds_part_of_the_system()) {
    std::string held, absent;  // [output] particles: species written frame by frame, and not
    for (std::size_t s = 0; s < S; ++s) {
      std::string& list = ens.count(s) > 0 ? held : absent;
      list += (list.empty() ? "" : ", ") + ens.species_name(s);
      if (ens.count(s) > 0 && ens.count(s) != ens.system_count(s))
        held += " (" + std::to_string(ens.count(s)) + " of " + std::to_string(ens.system_count(s)) + ")";
    }
    r.notes.push_back("the files hold the particles of " + held +
                      " only ([output] particles): temperatures from /observables" +
                      (absent.empty() ? std::string() : ", no D, mu or global D/mu for " + absent + " or the whole"));
  }
  return r;
}

// Each analysis wanted, in registry order, or a note on why it is skipped (an error when strict).
// An analysis a partial skipped because one of its files could not give it is skipped by the
// merge too, with that file's reason (the error a serial analysis meets first); one whose
// per-file products are all there is reduced again, whatever the partial's reduction said.
// The notes list what was skipped first, then each analysis' method, in registry order.
void run_analyses(Ensemble& ens, const ObservableSet& wanted, bool strict, AnalysisReport& r) {
  std::vector<std::string> methods;
  for (const Analysis& analysis : analyses()) {
    if (!wanted.contains(analysis.name)) continue;
    const std::string skipped = "skipped/" + analysis.name;
    try {
      if (detail::replaying(ens) && ens.products().texts.count(skipped))
        throw InputError(ens.products().texts.at(skipped));
      const std::size_t before = r.notes.size();
      analysis.run(ens, r);
      methods.insert(methods.end(), r.notes.begin() + static_cast<std::ptrdiff_t>(before), r.notes.end());
      r.notes.resize(before);
    } catch (const InputError& e) {
      if (detail::recording(ens)) {
        bool complete = true;
        for (const auto& p : analysis.products(ens)) complete = complete && detail::all_done(ens, p);
        if (!complete) ens.products().texts[skipped] = e.what();
      }
      if (strict) throw;
      r.notes.push_back("skipped " + analysis.name + ": " + e.what());
    }
  }
  r.notes.insert(r.notes.end(), methods.begin(), methods.end());
  // The outputs list the curves per species, in species order, then the global ones.
  std::stable_sort(r.curves.begin(), r.curves.end(),
                   [](const NamedCurve& a, const NamedCurve& b) { return a.species < b.species; });
}

// The Gaussian kinetic theory's T_s, for simulated runs (their parameters in the file).
void add_theory(const Ensemble& ens, AnalysisReport& r) {
  const std::size_t S = ens.n_species();
  if (const auto& physics = ens.info(0).physics; physics && ens.info(0).box.volume() > 0) {
    KineticTheoryInput in;
    in.physics = *physics;
    for (std::size_t s = 0; s < S; ++s) {
      in.mass.push_back(ens.mass(s));
      in.number_density.push_back(static_cast<double>(ens.system_count(s)) / ens.info(0).box.volume());
    }
    if (const auto T = gaussian_temperatures(in)) {
      const auto method = kind_named(physics->method, method_names);
      const bool enskog = method && traits_of(*method).enskog_contact_value;
      for (std::size_t s = 0; s < S; ++s) r.species[s].theory_temperature = (*T)[s];
      r.notes.push_back(std::string("theory: Gaussian Enskog–Boltzmann stationary T_s (Barrat & Trizac 2002), χ = ") +
                        (enskog ? "Henderson" : "1"));
    }
  }
}

// T_Einstein = D/mu, the ratios to T_s, the global D/mu and Eq. (global), with their errors.
void derive_fd_quantities(AnalysisReport& r) {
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
  std::vector<double> x;
  for (const auto& sp : r.species) x.push_back(sp.fraction);
  if (all && !inputs.empty())
    r.global.einstein_prediction = propagate(inputs, [&x](const std::vector<double>& v) { return eq_global(x, v); });
}

// Nothing that is not a number is reported as a result: each goes, with a note.
void drop_nonfinite(AnalysisReport& r) {
  auto drop_nonfinite = [&](std::optional<Estimate>& e, const std::string& name) {
    if (e && !std::isfinite(e->value)) {
      r.notes.push_back("skipped " + name + ": it is not a number (" + (e->warning.empty() ? "no fit" : e->warning) +
                        ")");
      e.reset();
    }
  };
  for (auto& sp : r.species) {
    const std::string n = "_" + sp.name;
    drop_nonfinite(sp.temperature, "T" + n), drop_nonfinite(sp.diffusion, "D" + n);
    drop_nonfinite(sp.temperature_ratio, "T" + n + "/T_" + r.species[0].name);
    drop_nonfinite(sp.mobility, "mu" + n), drop_nonfinite(sp.einstein_temperature, "T_Einstein" + n);
    drop_nonfinite(sp.einstein_ratio, "T_Einstein/T" + n), drop_nonfinite(sp.rc_temperature, "T_RC" + n);
    drop_nonfinite(sp.rc_ratio, "T_RC/T" + n);
  }
  drop_nonfinite(r.global.temperature, "T"), drop_nonfinite(r.global.diffusion, "D");
  drop_nonfinite(r.global.mobility, "mu"), drop_nonfinite(r.global.einstein_temperature, "D/mu");
  drop_nonfinite(r.global.einstein_prediction, "Eq. (global)"), drop_nonfinite(r.global.rc_temperature, "T_RC");
  drop_nonfinite(r.global.rc_curvature, "the R(C) curvature");
}

// An Einstein check that differs, where the longest transverse modes carry more momentum than
// equipartition gives them (S_⊥(k_min) above 1 by 3σ), says so: the modes advect the particles, D
// sees them and μ hardly does, and their share grows with the box (docs/observables.md).
void explain_by_collective_modes(AnalysisReport& r, const Ensemble& ens) {
  if (!r.collective_modes || r.collective_modes->transverse.empty()) {
    // Not measured: where the run's collisions conserve momentum locally, say how to look (the
    // method from the run parameters, which a partial keeps: merge says the same).
    const auto& physics = ens.info(0).physics;
    const auto method = physics ? kind_named(physics->method, method_names) : std::nullopt;
    if (!method || !traits_of(*method).local_momentum_conservation) return;
    for (auto& c : r.checks)
      if (c.relation == "D/mu = T" && c.verdict != "holds")
        c.text += "; " + physics->method +
                  " conserves momentum locally: collective modes may cause it (add currents to --observables "
                  "to measure them and their share of D)";
    return;
  }
  const CollectiveModes& modes = *r.collective_modes;
  const Estimate& S = modes.transverse.front();
  if (!(std::isfinite(S.error) && S.value - 1 > 3 * S.error)) return;
  ModeSumInput in;
  in.dimension = modes.dimension, in.box = modes.box, in.transverse = modes.transverse, in.viscosity = modes.viscosity;
  bool temperatures = true;
  for (const auto& sp : r.species) {
    temperatures = temperatures && sp.temperature && std::isfinite(sp.mass);
    if (!temperatures) break;
    in.momentum_variance += static_cast<double>(sp.count) * sp.mass * sp.temperature->value;
    in.total_mass += static_cast<double>(sp.count) * sp.mass;
  }
  for (auto& c : r.checks) {
    if (!c.relation.starts_with("D/mu =")) continue;
    // The species' mode sum, in the JSON whatever the verdict; in words where the check fails.
    const auto sp =
        std::find_if(r.species.begin(), r.species.end(), [&](const auto& s) { return s.name == c.subject; });
    std::optional<Estimate> predicted;
    if (temperatures && sp != r.species.end() && c.relation == "D/mu = T" && sp->diffusion && sp->mobility &&
        sp->einstein_ratio)
      predicted = mode_sum_excess(in, *sp->diffusion, *sp->temperature, *sp->mobility);
    if (predicted && std::isfinite(predicted->value)) c.predicted_excess = predicted;
    if (c.verdict == "holds") continue;
    c.cause = "collective modes";
    c.text += "; collective modes: S_⊥(k_min) = " + format_estimate(S) +
              " (the longest transverse momentum modes above equipartition)";
    if (predicted && !std::isfinite(predicted->value)) c.text += " (no mode sum: a mode's decay time is unknown)";
    if (c.predicted_excess)
      c.text += ", whose mode sum predicts T_Einstein/T − 1 = " + format_estimate(*c.predicted_excess) +
                (c.predicted_excess->warning.empty() ? "" : " (flagged: " + c.predicted_excess->warning + ")") +
                " against the measured " + format_estimate(minus_one(*sp->einstein_ratio));
    c.text += ": D, hence D/mu, depends on the box size and the fit window";
  }
}

// What the numbers decide: the FD checks per species, and the global ones.
void decide_checks(AnalysisReport& r, const Ensemble& ens) {
  std::vector<double> x;
  for (const auto& sp : r.species) x.push_back(sp.fraction);
  for (const auto& sp : r.species) {
    if (usable(sp.einstein_ratio))
      r.checks.push_back(make_check(sp.name, "D/mu", "T", minus_one(*sp.einstein_ratio),
                                    "T_Einstein/T = " + format_estimate(*sp.einstein_ratio)));
    if (usable(sp.rc_ratio))
      r.checks.push_back(
          make_check(sp.name, "T_RC", "T", minus_one(*sp.rc_ratio), "T_RC/T = " + format_estimate(*sp.rc_ratio)));
  }
  bool inputs_usable = usable(r.global.mobility);
  for (const auto& sp : r.species) inputs_usable = inputs_usable && usable(sp.diffusion) && usable(sp.temperature);
  if (inputs_usable && usable(r.global.einstein_temperature)) {
    // The differences propagated from D_s, T_s and μ jointly (D/μ and Eq. (global) share the D_s).
    // in = [D_1, T_1, D_2, T_2, …, μ]
    std::vector<Estimate> in;
    for (const auto& sp : r.species) in.push_back(*sp.diffusion), in.push_back(*sp.temperature);
    in.push_back(*r.global.mobility);
    const std::size_t n = x.size();
    auto einstein = [&x, n](const std::vector<double>& v) {  // D/μ with D = Σ x_s D_s
      double D = 0;
      for (std::size_t s = 0; s < n; ++s) D += x[s] * v[2 * s];
      return D / v[2 * n];
    };
    auto temperature = [&x, n](const std::vector<double>& v) {
      double T = 0;
      for (std::size_t s = 0; s < n; ++s) T += x[s] * v[2 * s + 1];
      return T;
    };
    const Estimate vs_T = propagate(in, [&](const std::vector<double>& v) { return einstein(v) - temperature(v); });
    const Estimate vs_eq = propagate(in, [&](const std::vector<double>& v) { return einstein(v) - eq_global(x, v); });
    Check a = make_check("global", "D/mu", "T", vs_T,
                         "D/mu = " + format_estimate(*r.global.einstein_temperature) +
                             ", T = " + format_estimate(*r.global.temperature));
    Check b = make_check("global", "D/mu", "Eq. (global)", vs_eq,
                         "Eq. (global) = " + format_estimate(*r.global.einstein_prediction));
    r.checks.push_back(a);
    r.checks.push_back(b);
  }
  if (usable(r.global.rc_curvature))
    r.checks.push_back(make_check("global", "R(C) curvature", "0", *r.global.rc_curvature,
                                  "b/a C(0) = " + format_estimate(*r.global.rc_curvature)));
  explain_by_collective_modes(r, ens);
}

}  // namespace

AnalysisReport analyze(Ensemble& ens, ObservableSet wanted, bool strict) {
  AnalysisReport r = species_rows(ens);
  run_analyses(ens, wanted, strict, r);
  add_theory(ens, r);
  derive_fd_quantities(r);
  drop_nonfinite(r);
  decide_checks(r, ens);
  return r;
}

}  // namespace granfd
