#pragma once
// Everything `granfd analyze` computes from an ensemble: the observables the input allows (or
// those asked for), the per-species FD checks and the global quantities of the paper.
//   Einstein temperature T_E,s = D_s / μ_s (standard convention; = 2D/μ in the paper's)
//   R–C temperature: R_s = C_s / (2T), fitted;  ratios T_E,s / T_s and T_RC,s / T_s
//   global: T = Σ x_s T_s, D = Σ x_s D_s, μ = Σ x_s μ_s, measured D/μ, and the paper's Eq. (global)
//   prediction D/μ = Σ x_s D_s / Σ x_s D_s/T_s (= (x1D1 + x2D2)T1T2 / (x1D1T2 + x2D2T1) for two
//   species), the global R–C temperature and the curvature of the global R(C).
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "granfd/analyze/observables.hpp"
#include "granfd/analyze/registry.hpp"

namespace granfd {

/// A curve of the report, as the outputs name it ("msd_A", "chi_global"): the JSON's series, the
/// results file's /observables/analysis/<name>.
struct NamedCurve {
  std::string name;
  std::size_t species = 0;  ///< its species' index, or the number of species for a global curve
  Curve curve;
};

/// The fit windows of a fitted quantity, per species and of the global curve (when it has one).
struct FitWindows {
  std::vector<LinearFitWindow> species;
  LinearFitWindow global;
  bool with_global = false;
};

struct SpeciesReport {
  std::string name;
  std::size_t count = 0;
  double mass = 0;
  double fraction = 0;
  std::optional<Estimate> temperature, diffusion, mobility, einstein_temperature, einstein_ratio, rc_temperature,
      rc_ratio;
  std::optional<Estimate> temperature_ratio;  ///< T_s / T_0, the first species' (TemperatureResult::ratio)
  std::optional<double> theory_temperature;  ///< Gaussian kinetic theory (kinetic_theory.hpp), for simulated runs
};

struct GlobalReport {
  std::optional<Estimate> temperature, diffusion, mobility, einstein_temperature, einstein_prediction, rc_temperature,
      rc_curvature;
};

/// What the numbers decide: one FD relation tested, in words, with its significance.
struct Check {
  std::string subject;   ///< species name, or "global"
  std::string relation;  ///< "D/mu = T", "T_RC = T", "D/mu = Eq. (global)"
  double sigmas = 0;     ///< |difference| / its standard error
  std::string verdict;   ///< "holds" (< 2σ), "tension" (2–3σ), "violated" (≥ 3σ)
  std::string text;      ///< e.g. "A: D/mu = T within 0.2 sigma (T_Einstein/T = 0.979 ± 0.087)"
  std::string warning;   ///< an input is flagged: the verdict cannot be trusted either
  std::string cause;     ///< what a measurement says causes a violation ("collective modes"), or empty
  /// With cause "collective modes": T_Einstein/T − 1 their mode sum predicts (mode_sum.hpp).
  std::optional<Estimate> predicted_excess;
};

/// The momentum currents of the box's longest wavelengths (current_spectra.cpp), per mode n = 1…4.
struct CollectiveModes {
  std::vector<double> k;                   ///< 2πn/L (the mean over axes)
  std::vector<Estimate> transverse;        ///< S_⊥(k): 1 without collective modes
  std::vector<Estimate> longitudinal;      ///< S_∥(k)
  std::vector<Estimate> viscosity;         ///< ν = 1/(k² τ_k) from the transverse currents' decay
  int dimension = 0;                       ///< d
  double box = 0;                          ///< the mean box edge L
};

struct AnalysisReport {
  std::vector<SpeciesReport> species;
  GlobalReport global;
  std::optional<TemperatureResult> temperature;
  std::optional<DiffusionResult> msd;
  std::optional<MobilityResult> mobility;
  std::optional<ResponseResult> response;
  /// Every curve the analyses give, per species in species order, then the global ones.
  std::vector<NamedCurve> curves;
  std::map<std::string, FitWindows> fits;  ///< "diffusion", "mobility": the windows of D_s and μ_s
  std::optional<CollectiveModes> collective_modes;  ///< with --observables currents
  std::vector<Check> checks;       ///< per species, then global
  std::vector<std::string> notes;  ///< methods, and what was skipped and why
  /// Every flagged number, one line each ("D_A: <why>"), for stderr.
  [[nodiscard]] std::vector<std::string> warnings() const;
};

/// Computes the observables of `wanted`; with `strict` false, those the input cannot give are
/// skipped with a note instead of an error.
[[nodiscard]] AnalysisReport analyze(Ensemble& ensemble, ObservableSet wanted, bool strict);

/// f(x) with its error by linear propagation of independent errors on x (numerical derivatives);
/// it carries the inputs' warnings and the fewest samples among them.
[[nodiscard]] Estimate propagate(const std::vector<Estimate>& x,
                                 const std::function<double(const std::vector<double>&)>& f);

}  // namespace granfd
