#include <algorithm>
#include <cmath>
#include <numbers>

#include "granfd/analyze/observables.hpp"
#include "granfd/core/error.hpp"
#include "products.hpp"
#include "series_correlation.hpp"

namespace granfd {

namespace {

// T from R = C/(2T) by least squares through the origin over the lags where C > C(0)/10.
double rc_temperature(const std::vector<double>& R, const std::vector<double>& C) {
  double rc = 0, cc = 0;
  const std::size_t n = std::min(R.size(), C.size());
  for (std::size_t m = 0; m < n; ++m) {
    if (!(C[m] > 0.1 * C[0]) || !std::isfinite(R[m])) break;
    rc += R[m] * C[m], cc += C[m] * C[m];
  }
  return rc > 0 ? cc / (2.0 * rc) : std::nan("");
}

// b/a · C(0) of R = aC + bC² over the same lags: how far R(C) is from a straight line.
double rc_curvature(const std::vector<double>& R, const std::vector<double>& C) {
  double s11 = 0, s12 = 0, s22 = 0, r1 = 0, r2 = 0;
  const std::size_t n = std::min(R.size(), C.size());
  for (std::size_t m = 0; m < n; ++m) {
    if (!(C[m] > 0.1 * C[0]) || !std::isfinite(R[m])) break;
    const double c = C[m], c2 = c * c;
    s11 += c2, s12 += c2 * c, s22 += c2 * c2, r1 += R[m] * c, r2 += R[m] * c2;
  }
  const double det = s11 * s22 - s12 * s12;
  if (det == 0) return std::nan("");
  const double a = (r1 * s22 - r2 * s12) / det, b = (s11 * r2 - s12 * r1) / det;
  return b / a * C[0];
}

// A statistic of (mean R, mean C) with its jackknife error over the R samples (kicks) and the C
// samples (origin blocks or files, weighted by their origins: the mean is the all-origins C),
// added in quadrature since the two sets are independent; widened by the Student-t factor of the
// smaller set.
template <class F>
Estimate jackknife(const CurveSamples& R, const CurveSamples& C, F statistic) {
  const auto Rm = R.mean(), Cm = C.mean();
  Estimate e{statistic(Rm, Cm), 0.0, std::min(R.samples(), C.samples()), {}};
  for (const CurveSamples* set : {&R, &C}) {
    const std::size_t n = set->samples();
    if (n < 2) {
      e.error = std::nan("");
      e.warning = std::string("one ") + (set == &R ? "kick" : "sample of C") + ": no error bar";
      return e;
    }
    std::vector<double> leave(n);
    for (std::size_t k = 0; k < n; ++k) leave[k] = set == &R ? statistic(R.mean(k), Cm) : statistic(Rm, C.mean(k));
    e.error = std::hypot(e.error, jackknife_error(leave));
  }
  e.error *= student_t_factor(e.samples);
  if (!std::isfinite(e.value)) e.warning = "R and C give no positive slope where C > C(0)/10";
  return e;
}

// One file's kicks: R_s(τ) of each kick with a frame at its time inside the window ([kick][s or
// global][m]), its control variate Y ([kick][s or global]), whether the file allows the control
// variate (a granfd file with masses), and its kicks' mode n_k.
struct FileKicks {
  std::vector<std::vector<std::vector<double>>> R;
  std::vector<std::vector<double>> Y;
  bool control_variate = false;
  int mode = 0;
};

FileKicks kicks_of(Ensemble& ens, std::size_t k) {
  const std::size_t S = ens.n_species();
  const auto d = static_cast<std::size_t>(ens.dimension());
  const auto spacing = ens.frame_spacing();
  const auto& options = ens.options();
  FileKicks out;
  auto& reader = ens.reader(k);
  const auto& info = reader.info();
  if (!info.markers.has_kicks || info.markers.kick.kicks.empty())
    throw InputError(info.path.string() +
                     ": the response needs kick markers (/parameters/granfd/perturbation/kick), which the file lacks");
  const auto& kicks = info.markers.kick.kicks;
  const auto [a, b] = ens.frames(k);
  // ẏ(t_k⁻) = ẏ(t_k⁺) − ξγ cos(kx)/m needs the masses, and a frame at a kick that shows the
  // velocities just after it, which is how granfd writes them (run.hpp).
  // The pre-kick velocities come from the frame at the kick, which shows them just after it in
  // granfd's runs and by a protocol's definition.
  out.control_variate = (info.creator == "granfd" || info.markers.from_protocol) && info.has_mass();
  const bool control_variate = options.response_control_variate && out.control_variate;
  for (std::size_t j = 0; j < kicks.size(); ++j) {
    const Kick& kick = kicks[j];
    if (out.mode == 0) out.mode = kick.mode;
    if (kick.mode != out.mode)
      throw FormatError(info.path.string() + ": kicks with different modes n_k (" + std::to_string(out.mode) + ", " +
                        std::to_string(kick.mode) + ")");
    const auto origin =
        static_cast<std::size_t>(std::lower_bound(info.step.begin(), info.step.end(), kick.step) - info.step.begin());
    if (origin >= b || origin < a || info.step[origin] != kick.step) continue;  // no frame at the kick
    std::size_t end = b;
    if (j + 1 < kicks.size())
      end = std::min(end,
                     static_cast<std::size_t>(std::lower_bound(info.step.begin(), info.step.end(), kicks[j + 1].step) -
                                              info.step.begin()));
    if (options.max_lag)
      end = std::min(end, origin + static_cast<std::size_t>(std::floor(*options.max_lag / *spacing + 1e-9)) + 1);
    const double k_x =
        2.0 * std::numbers::pi * kick.mode / info.box.edges[static_cast<std::size_t>(info.markers.kick.wave_axis)];
    const auto block = reader.read(origin, end - origin, Field::position | Field::velocity);
    std::vector<std::vector<double>> curve(S + 1, std::vector<double>(end - origin, 0.0));
    // Y = R(0) − (1/N_s) Σ cos²(k x_i)/m_i (the kick's own part of R(0), ξγ_i² cos²/m_i per ξ).
    std::vector<double> Y(S + 1, 0.0);
    if (control_variate) {
      const double* x = block.position.data();
      for (std::size_t i = 0; i < info.n_particles; ++i) {
        const auto s = static_cast<std::size_t>(info.species[i]);
        const double c = std::cos(k_x * x[i * d + static_cast<std::size_t>(info.markers.kick.wave_axis)]);
        Y[s] -= c * c / (info.mass[i] * static_cast<double>(ens.count(s)));
      }
    }
    for (std::size_t t = 0; t < block.n_frames; ++t) {
      const double* x = block.position.data() + t * block.frame_stride();
      const double* v = block.velocity.data() + t * block.frame_stride();
      for (std::size_t i = 0; i < info.n_particles; ++i) {
        const auto s = static_cast<std::size_t>(info.species[i]);
        const double term = kick.sign[i] * v[i * d + static_cast<std::size_t>(info.markers.kick.kick_axis)] *
                            std::cos(k_x * x[i * d + static_cast<std::size_t>(info.markers.kick.wave_axis)]);
        curve[s][t] += term / (kick.amplitude * static_cast<double>(ens.count(s)));
      }
    }
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t t = 0; t < curve[S].size(); ++t) curve[S][t] += ens.fraction(s) * curve[s][t];
    for (std::size_t s = 0; s < S; ++s) {
      Y[s] += curve[s][0];
      Y[S] += ens.fraction(s) * Y[s];
    }
    out.R.push_back(std::move(curve)), out.Y.push_back(std::move(Y));
  }
  return out;
}

void put_kicks(Ensemble& ens, std::size_t k, const FileKicks& f) {
  Archive& a = ens.products();
  const std::string key = Ensemble::product_key(k, "response");
  detail::put_curve_sets(a, key + "/R", f.R);  // [kick][s or global][m]
  detail::put_curves(a, key + "/Y", f.Y);      // [kick][s or global]
  a.numbers[key + "/control_variate"] = {f.control_variate ? 1.0 : 0.0};
  a.numbers[key + "/mode"] = {static_cast<double>(f.mode)};
}

FileKicks get_kicks(const Ensemble& ens, std::size_t k) {
  const Archive& a = ens.products();
  const std::string where = ens.product_source(k), key = Ensemble::product_key(k, "response");
  FileKicks f;
  f.R = detail::get_curve_sets(a, key + "/R", where);
  f.Y = detail::get_curves(a, key + "/Y", where);
  if (f.Y.size() != f.R.size()) throw FormatError(where + ": " + key + " has R and Y of other numbers of kicks");
  for (std::size_t j = 0; j < f.R.size(); ++j)
    if (f.R[j].size() != ens.n_species() + 1 || f.Y[j].size() != ens.n_species() + 1)
      throw FormatError(where + ": " + key + " is for other species");
  f.control_variate = a.number(key + "/control_variate", where) != 0;
  f.mode = static_cast<int>(a.number(key + "/mode", where));
  return f;
}

}  // namespace

ResponseResult compute_response(Ensemble& ens) {
  ens.require(Field::position | Field::velocity, "the response and correlation");
  if (ens.dimension() < 2)
    throw InputError(ens.info(0).path.string() + ": R and C need d ≥ 2 (a kick along y, a wave along x)");
  const std::size_t S = ens.n_species();
  const auto spacing = ens.frame_spacing();
  if (!spacing)
    throw InputError(ens.info(0).path.string() + ": frame times are not uniform; R and C need uniform sampling");
  const auto& options = ens.options();
  ResponseResult r;
  std::vector<std::vector<std::vector<double>>> R_samples(S + 1);  // [s or global][kick][m]
  // The control variate of each kick: the pre-kick part Y = (1/ξN_s) Σ γ_i ẏ_i(t_k⁻) cos(k x_i), of
  // mean zero (the signs are drawn independently of the state), [s or global][kick].
  std::vector<std::vector<double>> Y_samples(S + 1);
  std::vector<std::size_t> kick_file;  // the file of each kick
  bool control_variate = options.response_control_variate;
  const double L = ens.info(0).box.edges.empty() ? 0.0 : ens.info(0).box.edges[0];
  int mode = 0;
  for (std::size_t k = 0; k < ens.size(); ++k) {
    FileKicks f = detail::per_file(
        ens, k, "response", [&] { return kicks_of(ens, k); }, [&](const FileKicks& p) { put_kicks(ens, k, p); },
        [&] { return get_kicks(ens, k); });
    control_variate = control_variate && f.control_variate;
    if (mode == 0) mode = f.mode;
    if (f.mode != mode)
      throw FormatError(ens.info(k).path.string() + ": kicks with different modes n_k (" + std::to_string(mode) + ", " +
                        std::to_string(f.mode) + ")");
    for (std::size_t j = 0; j < f.R.size(); ++j) {
      for (std::size_t s = 0; s <= S; ++s)
        R_samples[s].push_back(std::move(f.R[j][s])), Y_samples[s].push_back(f.Y[j][s]);
      kick_file.push_back(k);
      ++r.kicks;
    }
  }
  if (r.kicks == 0) throw InputError(ens.info(0).path.string() + ": no kick has a frame at its time inside the window");
  // R_j(τ) − β(τ) Y_j with β(τ) = Cov(R(τ), Y)/Var(Y) over the kicks that reach lag τ: unbiased for
  // any fixed β since ⟨Y⟩ = 0 (β fitted from the same kicks: a bias of order 1/kicks), and at
  // τ = 0 (β = 1) it leaves the exact (1/N_s) Σ cos²(kx_i)/m_i ≈ 1/(2m_s).
  control_variate = control_variate && r.kicks >= 8;
  if (control_variate)
    for (std::size_t s = 0; s <= S; ++s) {
      auto& Rs = R_samples[s];
      const auto& Ys = Y_samples[s];
      std::size_t longest = 0;
      for (const auto& c : Rs) longest = std::max(longest, c.size());
      for (std::size_t m = 0; m < longest; ++m) {
        double n = 0, mr = 0, my = 0;
        for (std::size_t j = 0; j < Rs.size(); ++j)
          if (m < Rs[j].size()) n += 1, mr += Rs[j][m], my += Ys[j];
        if (n < 8) break;
        mr /= n, my /= n;
        double cov = 0, var = 0;
        for (std::size_t j = 0; j < Rs.size(); ++j)
          if (m < Rs[j].size()) cov += (Rs[j][m] - mr) * (Ys[j] - my), var += (Ys[j] - my) * (Ys[j] - my);
        if (!(var > 0)) break;
        const double beta = cov / var;
        for (std::size_t j = 0; j < Rs.size(); ++j)
          if (m < Rs[j].size()) Rs[j][m] -= beta * Ys[j];
      }
    }
  r.mode = mode;
  const double k_x = 2.0 * std::numbers::pi * mode / L;
  const auto corr = detail::correlate_series(ens, detail::SeriesKind::transverse, k_x);
  std::vector<std::vector<std::vector<double>>> C_samples(S + 1);
  for (const auto& sample : corr.samples) {
    std::vector<double> g(sample.weight.size(), 0.0);
    for (std::size_t s = 0; s < S; ++s) {
      C_samples[s].push_back(sample.per_species[s]);
      for (std::size_t m = 0; m < g.size(); ++m) g[m] += ens.fraction(s) * sample.per_species[s][m];
    }
    C_samples[S].push_back(g);
  }
  // R's samples: the kicks of each file (an ensemble), or for one file `blocks` runs of
  // consecutive kicks. Kicks are not independent samples of R: the control variate leaves at
  // τ = 0 the exact (1/N_s) Σ cos²(kx_i)/m_i, a function of positions that change little from
  // one kick to the next (its spread over kicks made R(0)'s error bar half the true one).
  const std::size_t groups = ens.size() > 1 ? ens.size() : std::min<std::size_t>(options.blocks, r.kicks);
  std::vector<std::size_t> group_of(r.kicks);
  for (std::size_t j = 0; j < r.kicks; ++j) group_of[j] = ens.size() > 1 ? kick_file[j] : j * groups / r.kicks;
  auto kick_groups = [&](const std::vector<std::vector<double>>& per_kick) {
    CurveSamples out;
    for (std::size_t g = 0; g < groups; ++g) {
      std::vector<double> sum, count;
      for (std::size_t j = 0; j < per_kick.size(); ++j) {
        if (group_of[j] != g) continue;
        if (per_kick[j].size() > sum.size()) sum.resize(per_kick[j].size(), 0.0), count.resize(per_kick[j].size(), 0.0);
        for (std::size_t m = 0; m < per_kick[j].size(); ++m) sum[m] += per_kick[j][m], count[m] += 1;
      }
      if (sum.empty()) continue;
      for (std::size_t m = 0; m < sum.size(); ++m) sum[m] /= count[m];
      out.add(sum, count);
    }
    return out;
  };
  for (std::size_t s = 0; s <= S; ++s) {
    CurveSamples Rs = kick_groups(R_samples[s]), Cs;
    for (std::size_t k = 0; k < C_samples[s].size(); ++k) Cs.add(C_samples[s][k], corr.samples[k].weight);
    Estimate T = jackknife(Rs, Cs, rc_temperature);
    // The lags the fit uses (C > C(0)/10) must have trustworthy error bars on C.
    const auto Cm = Cs.mean();
    std::size_t used = 0;
    while (used < Cm.size() && Cm[used] > 0.1 * Cm[0]) ++used;
    const std::string beyond =
        used > 0 && static_cast<double>(used - 1) * corr.lag_step > corr.trusted_lag * (1 + 1e-9) && Cs.samples() >= 2
            ? "the R-C fit reaches lag " + short_number(static_cast<double>(used - 1) * corr.lag_step) + ", beyond " +
                  short_number(corr.trusted_lag) +
                  " where the error bars of C come from blocks sharing frames: the "
                  "error is too small"
            : std::string();
    add_warning(T, beyond);
    if (s < S) {
      r.response.push_back(Rs.result(*spacing));
      r.correlation.push_back(Cs.result(corr.lag_step));
      r.rc_temperature.push_back(T);
    } else {
      r.global_response = Rs.result(*spacing);
      r.global_correlation = Cs.result(corr.lag_step);
      r.global_rc_temperature = T;
      r.global_rc_curvature = jackknife(Rs, Cs, rc_curvature);
      add_warning(r.global_rc_curvature, beyond);
    }
  }
  r.method = "R over " + std::to_string(r.kicks) + " kicks (fresh signs each" +
             (control_variate ? "; control variate: the pre-kick part subtracted with its coefficient fitted per lag"
              : options.response_control_variate ? "; no control variate (needs a granfd file or a protocol, with "
                                                   "masses and at least 8 kicks)"
                                                 : "; plain, no control variate") +
             "; error bars over " +
             (ens.size() > 1 ? std::to_string(groups) + " files"
                             : std::to_string(groups) + " runs of consecutive kicks (kicks are not independent)") +
             "), C " + corr.method + ", n_k = " + std::to_string(mode);
  return r;
}

}  // namespace granfd
