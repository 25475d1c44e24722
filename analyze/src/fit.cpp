#include <cmath>

#include "granfd/analyze/observables.hpp"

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

Estimate slope_over_samples(const CurveSamples& samples, double lag_step, double begin, double end, double factor) {
  std::vector<double> slopes;
  for (const auto& v : samples.values()) {
    std::vector<double> lag(v.size());
    for (std::size_t m = 0; m < v.size(); ++m) lag[m] = static_cast<double>(m) * lag_step;
    const LineFit f = fit_line(lag, v, begin, end);
    if (f.points >= 2) slopes.push_back(factor * f.slope);
  }
  return sample_mean(slopes);
}

std::pair<double, double> diffusive_window(const Curve& c) {
  const std::size_t n = c.value.size();
  if (n < 4) return {c.lag_time.empty() ? 0.0 : c.lag_time.front(), c.lag_time.empty() ? 0.0 : c.lag_time.back()};
  // Local exponent from lag m to 2m (a factor 2 in τ smooths the noise of neighbouring lags).
  std::size_t start = n / 2;
  for (std::size_t m = 1; 2 * m < n; ++m) {
    const double f1 = c.value[m], f2 = c.value[2 * m];
    if (!(f1 > 0 && f2 > 0)) continue;
    const double exponent = std::log(f2 / f1) / std::log(2.0);
    if (exponent < 1.1) {
      start = m;
      break;
    }
  }
  start = std::min(start, n - 3);
  return {c.lag_time[start], c.lag_time.back()};
}

}  // namespace granfd
