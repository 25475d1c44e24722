#include <algorithm>
#include <cmath>

#include "granfd/analyze/observables.hpp"
#include "granfd/core/error.hpp"

namespace granfd {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, double x0, double x1) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size() && k < y.size(); ++k) {
    if (x[k] < x0 || x[k] > x1 || !std::isfinite(y[k])) continue;
    n += 1, sx += x[k], sy += y[k], sxx += x[k] * x[k], sxy += x[k] * y[k];
  }
  LineFit f;
  f.points = static_cast<std::size_t>(n);
  const double det = n * sxx - sx * sx;
  if (n < 2 || det == 0) {
    f.slope = f.intercept = std::nan("");
    return f;
  }
  f.slope = (n * sxy - sx * sy) / det;
  f.intercept = (sy - f.slope * sx) / n;
  return f;
}

namespace {

std::vector<double> lags(std::size_t n, double lag_step) {
  std::vector<double> t(n);
  for (std::size_t m = 0; m < n; ++m) t[m] = static_cast<double>(m) * lag_step;
  return t;
}

// A statistic of the weighted mean curve, with its jackknife error over the samples (widened by
// the Student-t factor).
template <class F>
Estimate jackknife_curve(const CurveSamples& samples, F statistic) {
  Estimate e;
  e.value = statistic(samples.mean());
  e.samples = samples.samples();
  const std::size_t n = samples.samples();
  if (n < 2) {
    e.error = std::nan("");
    e.warning = n == 1 ? "one sample: no error bar" : "no sample";
    return e;
  }
  std::vector<double> leave(n);
  for (std::size_t k = 0; k < n; ++k) leave[k] = statistic(samples.mean(k));
  e.error = student_t_factor(n) * jackknife_error(leave);
  if (!samples.source().empty()) {
    e.replicates = std::move(leave);
    e.replicate_of = samples.source() + ":" + std::to_string(n);
  }
  return e;
}

}  // namespace

Estimate fitted_slope(const CurveSamples& samples, double lag_step, const LinearFitWindow& window, double factor) {
  Estimate e = jackknife_curve(samples, [&](const std::vector<double>& curve) {
    return factor * fit_line(lags(curve.size(), lag_step), curve, window.begin, window.end).slope;
  });
  if (const double Lb = samples.block_span(); Lb > 0 && samples.samples() >= 2 && std::isfinite(e.error)) {
    const double K = static_cast<double>(samples.samples()), tau = std::min(window.end, 2 * Lb);
    const double rho = tau / (8 * Lb - 2 * tau);
    const double inflation = std::sqrt((1 + 2 * rho * (K - 1) / K) / (1 - 2 * rho / K));
    e.error *= inflation;
    if (!e.replicates.empty()) {
      double mean = 0;
      for (double x : e.replicates) mean += x / K;
      for (double& x : e.replicates) x = mean + inflation * (x - mean);
    }
  }
  add_warning(e, window.warning);
  if (!std::isfinite(e.value)) add_warning(e, "no line could be fitted");
  return e;
}

LinearFitWindow linear_fit_window(const CurveSamples& samples, double lag_step, std::optional<double> begin,
                                  std::optional<double> end, double trusted_lag, const std::string& what) {
  const std::vector<double> curve = samples.mean();
  std::size_t n = 0;  // lags with a value
  while (n < curve.size() && std::isfinite(curve[n])) ++n;
  const std::vector<double> t = lags(n, lag_step);
  const double last = n > 0 ? t[n - 1] : 0.0;
  LinearFitWindow w;
  auto crossover_of = [&](const std::vector<double>& c, double b, double e) {
    const LineFit f = fit_line(lags(c.size(), lag_step), c, b, e);
    return f.slope > 0 ? -f.intercept / f.slope : std::nan("");
  };
  auto crossover = [&](double b, double e) { return crossover_of(curve, b, e); };
  // τ_c ∓ two standard errors (jackknife): the smallest and largest crossovers the data allow.
  auto crossover_bound = [&](double b, double e, double sign) {
    const Estimate tc = jackknife_curve(samples, [&](const std::vector<double>& c) { return crossover_of(c, b, e); });
    return std::isfinite(tc.error) ? tc.value + sign * 2 * tc.error : tc.value;
  };
  auto lower_crossover = [&](double b, double e) { return crossover_bound(b, e, -1.0); };
  auto upper_crossover = [&](double b, double e) { return crossover_bound(b, e, +1.0); };
  if (begin) {
    w.begin = *begin;
    w.end = std::min(end.value_or(last), last);
    std::size_t points = 0;
    for (double x : t) points += (x >= w.begin && x <= w.end) ? 1 : 0;
    if (points < 3)
      throw InputError(option_name("fit") + " " + short_number(*begin) + ":" +
                       (end ? short_number(*end) : std::string()) + ": " + what + " has lags 0 … " +
                       short_number(last) + ", " + std::to_string(points) +
                       " of them in the fit window (at least 3 needed)");
    w.crossover = crossover(w.begin, w.end);
    // The crossover seen from the curve's own tail, to judge a window that starts earlier.
    const double tail = lower_crossover(0.5 * last, last);
    if (std::isfinite(tail) && w.begin < 5 * tail)
      w.warning = "the fit window starts at " + short_number(w.begin) + ", before 5 τ_c = " + short_number(5 * tail) +
                  " (τ_c from the curve's second half): the slope is biased low";
  } else {
    w.end = last;
    double b = 0.5 * last;
    bool linear = false;
    for (int iteration = 0; iteration < 50; ++iteration) {
      w.crossover = crossover(b, w.end);
      if (!std::isfinite(w.crossover)) break;
      // From 5 times the largest crossover the data allow (τ_c + 2σ): a noisy curve, whose τ_c
      // is poorly known, is fitted over its later lags rather than from where it still bends.
      const double next = std::max(5 * upper_crossover(b, w.end), lag_step);
      if (next > 0.5 * last * (1 + 1e-12)) break;
      linear = true;
      if (std::abs(next - b) < 0.5 * lag_step) break;
      b = next;
    }
    w.begin = b;
    // A crossover beyond the curve's reach, or one the noise cannot tell from a shorter one:
    // with τ_c − 2σ within reach the curve is taken as linear over its second half (the
    // curvature test below still looks at it).
    if (!linear && std::isfinite(w.crossover) && lower_crossover(0.5 * last, last) <= 0.1 * last) linear = true;
    if (!std::isfinite(w.crossover))
      w.warning = what + " does not grow over the lags " + short_number(b) + " … " + short_number(last);
    else if (!linear)
      w.warning = "no linear regime: " + what + " still bends at the longest lag τ = " + short_number(last) +
                  " (crossover τ_c ≥ " + short_number(w.crossover) + "); a fit needs lags to about 10 τ_c ≥ " +
                  short_number(10 * w.crossover) + ", a window " + short_number(10 * w.crossover / last) +
                  " times as long";
  }
  // Linearity: the slopes of the window's two halves, their difference jackknifed.
  if (w.warning.empty() && samples.samples() >= 2) {
    const double mid = 0.5 * (w.begin + w.end);
    const Estimate bend = jackknife_curve(samples, [&](const std::vector<double>& c) {
      const auto x = lags(c.size(), lag_step);
      return fit_line(x, c, mid, w.end).slope / fit_line(x, c, w.begin, mid).slope - 1.0;
    });
    // Significant at the two-sided 0.1 % level of Student's t with the samples' degrees of freedom
    // (3.3σ for many samples, 5σ for 8): a handful of fits per analysis stay clear of false flags.
    const double threshold = student_t_quantile(bend.samples, 0.9995) / student_t_factor(bend.samples);
    if (std::isfinite(bend.value) && std::isfinite(bend.error) && std::abs(bend.value) > threshold * bend.error)
      w.warning = "not linear over the fit window [" + short_number(w.begin) + ", " + short_number(w.end) +
                  "]: the slope of its second half differs from the first's by " + short_number(100 * bend.value) +
                  " % (" + short_number(std::abs(bend.value) / bend.error) + " σ)";
  }
  if (w.end > trusted_lag * (1 + 1e-9) && samples.samples() >= 2) {
    const std::string why = "the fit window reaches lag " + short_number(w.end) + ", beyond " +
                            short_number(trusted_lag) +
                            " where the error bars come from blocks sharing frames: "
                            "the error is too small";
    w.warning += (w.warning.empty() ? "" : "; ") + why;
  }
  return w;
}

}  // namespace granfd
