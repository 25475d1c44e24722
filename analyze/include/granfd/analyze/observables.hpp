#pragma once
// The paper's observables, each from an Ensemble, each with its error bar. Species s, x_s = N_s/N,
// d dimensions; conventions (docs/observables.md):
//   T_s = ⟨m_s |v − V|²⟩ / d with V the centre-of-mass velocity of the frame (peculiar velocities),
//         corrected for the d degrees of freedom V removes (unbiased for any N)
//   B_s(τ) = (1/(d N_s)) Σ_{i∈s} ⟨|r_i(t+τ) − r_i(t)|²⟩ over all origins t (FFT: S1 − 2 S2)
//   D_s from B_s ≈ 2 D_s τ at long τ: the standard convention ⟨|Δr|²⟩ = 2dDτ (the paper's D is half)
//   χ_s(τ) = (1/ξ) ⟨γ_i (x_i(t'+τ) − x_i(t'))⟩ over tagged i ∈ s and switch-on times t'; χ_s ≈ μ_s τ
//            (or, without a drag, from the Malliavin weights: compute_zero_field_mobility)
//   R_s(τ) = (1/(ξ N_s)) Σ_{i∈s} ⟨γ_i ẏ_i(t_k+τ) cos(k x_i(t_k+τ))⟩ over kicks t_k; R_s(0) = 1/(2 m_s)
//   C_s(τ) = (1/N_s) Σ_{i∈s} ⟨ẏ_i(t+τ) ẏ_i(t) cos(k [x_i(t+τ) − x_i(t)])⟩ over origins; C_s(0) = T_s/m_s
// Errors: over realizations (files; kicks or drag segments with fresh signs) where there are
// several, else over time blocks (Ensemble options: blocks) or by blocking (temperature).
#include <optional>
#include <string>
#include <vector>

#include "granfd/analyze/ensemble.hpp"
#include "granfd/core/estimate.hpp"

namespace granfd {

struct TemperatureResult {
  std::vector<Estimate> species;  ///< T_s
  /// T_s / T_0 (the first species; T_0/T_0 = 1 exactly), with the error of the linearised series
  /// (T_s(t) − r T_0(t)) / ⟨T_0⟩ (blocking, or over files): the correlated fluctuations of T_s and T_0
  /// cancel, which propagating their two error bars as independent would miss.
  std::vector<Estimate> ratio;
  Estimate global;                ///< T = Σ x_s T_s
  std::string method;
};
[[nodiscard]] TemperatureResult compute_temperature(Ensemble& ensemble);

/// The lag window of a line fit to a curve that grows like τ at long times (B ≈ 2Dτ, χ ≈ μτ),
/// and whether it lies in that linear regime.
struct LinearFitWindow {
  double begin = 0, end = 0;
  double crossover = 0;  ///< τ_c = −intercept/slope of the line through the window: f ≈ slope·(τ − τ_c)
  std::string warning;   ///< empty when the window is in the linear regime, else why it is not
};

struct DiffusionResult {
  std::vector<Curve> msd;           ///< B_s(τ)
  Curve global_msd;                 ///< B = Σ x_s B_s
  std::vector<Estimate> diffusion;  ///< D_s (standard convention)
  Estimate global_diffusion;        ///< D = Σ x_s D_s
  std::vector<LinearFitWindow> fits;  ///< per species
  LinearFitWindow global_fit;
  std::string method;
  std::vector<std::string> notes;  ///< lag choices and caps
};
[[nodiscard]] DiffusionResult compute_msd(Ensemble& ensemble);

struct MobilityResult {
  std::vector<Curve> chi;          ///< χ_s(τ)
  Curve global_chi;                ///< χ = Σ x_s χ_s
  std::vector<Estimate> mobility;  ///< μ_s
  Estimate global_mobility;        ///< μ = Σ x_s μ_s
  std::vector<LinearFitWindow> fits;  ///< per species
  LinearFitWindow global_fit;
  std::size_t segments = 0;
  std::string method;
};
/// χ_s from the drag markers (above).
[[nodiscard]] MobilityResult compute_mobility(Ensemble& ensemble);
/// χ_s(τ) = (1/(d N_s)) Σ_{i∈s} Σ_a ⟨Δx_i,a(τ) ΔQ_i,a(τ)⟩ over all origins, from the Malliavin weights
/// of an unperturbed run (Field::malliavin_weight): the response to a force never applied. Errors
/// and fit windows as for the MSD (origin blocks or files); species not driven by the thermostat
/// get NaN with a warning.
[[nodiscard]] MobilityResult compute_zero_field_mobility(Ensemble& ensemble);

struct ResponseResult {
  std::vector<Curve> response;     ///< R_s(τ)
  std::vector<Curve> correlation;  ///< C_s(τ)
  Curve global_response, global_correlation;
  std::vector<Estimate> rc_temperature;  ///< T from R_s = C_s / (2T), fitted where C_s > C_s(0)/10
  Estimate global_rc_temperature;
  Estimate global_rc_curvature;  ///< b/a of R = aC + bC² times C(0): 0 for a straight line
  std::size_t kicks = 0;
  int mode = 1;  ///< n_k
  std::string method;
};
[[nodiscard]] ResponseResult compute_response(Ensemble& ensemble);

/// Slope and intercept of y = a + b x by least squares over the points with x in [x0, x1].
struct LineFit {
  double intercept = 0, slope = 0;
  std::size_t points = 0;
};
[[nodiscard]] LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, double x0, double x1);
/// The fit window of a curve f(τ) ≈ a(τ − τ_c) at long τ (an exponentially decaying velocity
/// correlation leaves the slope biased by e^{−τ/τ_c}). Automatic (no `begin`): from 5 (τ_c + 2σ)
/// to the last lag, τ_c estimated from the data as −intercept/slope of the line through the
/// window itself (iterated from the curve's second half; σ by jackknife over the samples), at
/// most from half the last lag; flagged when even 5 (τ_c − 2σ) lies beyond half the last lag (no
/// linear regime yet: the warning gives the lags needed, 10 τ_c). Given: [begin, end]
/// (end capped at the last lag), flagged when it starts before 5 τ_c. Either way flagged when the
/// slopes of the window's two halves differ significantly (two-sided 0.1 %, Student's t), or when the window
/// reaches beyond `trusted_lag` (error bars from samples that share frames there). InputError
/// when a given window holds fewer than 3 lags of the curve.
[[nodiscard]] LinearFitWindow linear_fit_window(const CurveSamples& samples, double lag_step,
                                                std::optional<double> begin, std::optional<double> end,
                                                double trusted_lag, const std::string& what);
/// factor × the slope over lags in [begin, end] of the samples' weighted mean curve, with its
/// jackknife error over the samples, widened by the Student-t factor; a warning where there are
/// fewer than 2 samples. Files and segments are independent samples; the K contiguous origin
/// blocks of one file (samples.block_span() = L_b > 0) are not: a displacement from an origin
/// late in block k shares its time with block k + 1, and for increments of a diffusive process
/// neighbouring blocks' estimates at lag τ correlate by ρ = τ/(8L_b − 2τ) (the overlap of two
/// windows of length τ, squared, integrated over the block edge). The jackknife then misses the
/// covariance: its variance is multiplied by (1 + 2ρ(K − 1)/K)/(1 − 2ρ/K) with τ = end, and its
/// leave-one-out values spread by the square root, so that ratios built from them (propagate)
/// carry it too. Measured: free OU particles (exactly diffusive), D and μ from 8 blocks with lags
/// to half a block covered 63 % at printed/spread 0.95 before (300 runs, bench/coverage.py).
[[nodiscard]] Estimate fitted_slope(const CurveSamples& samples, double lag_step, const LinearFitWindow& window,
                                    double factor);

}  // namespace granfd
