// The momentum currents of the box's longest wavelengths, the collective modes behind an Einstein
// ratio above 1 where momentum is conserved locally (dsmc-cells, EDMD): for a wave vector k = 2πn/L_a
// along axis a (n = 1 … 4) and the particles' momenta,
//   j_⊥(k, t) = Σ_i m_i v_i,b e^{i k x_i,a}  (b ≠ a: transverse),  j_∥(k, t) = Σ_i m_i v_i,a e^{i k x_i,a},
//   S_⊥(k) = ⟨|j_⊥(k)|²⟩ / ⟨Σ_i m_i² v_i,b²⟩,  and S_∥ likewise:
// 1 when the particles' momenta are uncorrelated (equipartition over the particles, homogeneous
// DSMC), above 1 when long-wavelength shear modes driven by the noise and damped only by
// viscosity are "hotter" than the particles. Averaged over the d axes and their polarisations.
// A transverse mode decays as e^{−ν k² τ}: the 1/e time τ_k of its autocorrelation (about zero,
// the current's mean by symmetry; Re and Im j_⊥ of one wave axis pooled) gives the kinematic
// viscosity ν = 1/(k² τ_k); where the correlation does not fall to 1/e within half the run, τ_k
// from an exponential fitted to it there (flagged: extrapolated).
// Errors: S from the linearised series (|j|² − S·self)/⟨self⟩ of one file (its τ_int), or over
// files; ν over the d wave axes of one file (flagged: few, and not independent), or over files.
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "granfd/analyze/correlator.hpp"
#include "granfd/analyze/report.hpp"
#include "granfd/core/error.hpp"
#include "granfd/core/estimate.hpp"
#include "products.hpp"

namespace granfd {

namespace {

struct FileSpectra {
  // [polarisation: 0 transverse, 1 longitudinal][n]: S of the file, its error, and for the
  // transverse the viscosity of each wave axis
  std::vector<double> S[2], S_error[2];
  std::vector<std::vector<double>> viscosity;     // [n][wave axis]
  std::vector<std::vector<double>> extrapolated;  // [n][wave axis]: 1 where τ_k came from the fit
  std::vector<double> k;                          // [n], the mean over axes of 2πn/L_a
};

// The 1/e time (in frames) of the autocorrelation of a mode's currents (Re and Im j, by the one
// FFT correlator, pooled over the currents given): a
// current at k ≠ 0 has mean zero by symmetry, so the correlation is taken about zero (a sample
// mean subtracted would bias a correlation time of a tenth of the run low by tens of per cent).
// A mode that outlives half the run has its τ from log ρ(t) = −t/τ fitted over the lags there
// (least squares through ρ(0) = 1), marked extrapolated; NaN when nothing is left to fit.
struct DecayTime {
  double tau = NAN;  // in frames
  bool extrapolated = false;
};

DecayTime decay_time(const std::vector<std::pair<const std::vector<double>*, const std::vector<double>*>>& currents) {
  const std::size_t n = currents.front().first->size();
  FftCorrelator correlator(n, FftCorrelator::Kind::complex, 1, n / 2);
  for (const auto& [re, im] : currents) correlator.add(*re, *im);
  const std::vector<double> sums = correlator.sums();  // Σ_t Re z*(t) z(t + m), m = 0 … n/2
  auto correlation = [&](std::size_t lag) { return sums[lag] / static_cast<double>(n - lag); };
  const double c0 = correlation(0);
  if (!(c0 > 0)) return {};
  double previous = 1.0, st2 = 0, st_log = 0;
  for (std::size_t lag = 1; lag < sums.size(); ++lag) {
    const double rho = correlation(lag) / c0;
    if (rho < 1 / std::numbers::e)
      return {static_cast<double>(lag - 1) + (previous - 1 / std::numbers::e) / (previous - rho), false};
    const auto t = static_cast<double>(lag);
    st2 += t * t, st_log += t * std::log(rho);
    previous = rho;
  }
  return st_log < 0 ? DecayTime{-st2 / st_log, true} : DecayTime{};
}

FileSpectra file_spectra(Ensemble& ens, std::size_t file) {
  const std::size_t modes = ens.options().current_modes;  // n = 1 … modes: the box's longest wavelengths
  auto& reader = ens.reader(file);
  const auto& info = reader.info();
  const auto d = static_cast<std::size_t>(info.dimension);
  if (d < 2) throw InputError(info.path.string() + ": the current spectra need d ≥ 2 (a transverse axis)");
  if (info.box.edges.size() != d) throw InputError(info.path.string() + ": the current spectra need a periodic box");
  const auto [a0, b0] = ens.frames(file);
  const std::size_t T = b0 - a0, N = info.n_particles;
  // Series per frame, per (wave axis a, polarisation b) pair: |j|² and the self term, and Re, Im j.
  const std::size_t pairs = d * d;  // (a, b): b == a longitudinal
  std::vector<std::vector<double>> power(pairs * modes), self(pairs), re(pairs * modes), im(pairs * modes);
  FrameBlock block;
  const std::size_t chunk = reader.preferred_block_frames();
  std::vector<std::complex<double>> j(pairs * modes);
  std::vector<double> s(pairs);
  for (std::size_t first = a0; first < b0; first += chunk) {
    block = reader.read(first, std::min(chunk, b0 - first), Field::position | Field::velocity, std::move(block));
    for (std::size_t t = 0; t < block.n_frames; ++t) {
      const double* x = block.position.data() + t * block.frame_stride();
      const double* v = block.velocity.data() + t * block.frame_stride();
      std::fill(j.begin(), j.end(), 0.0);
      std::fill(s.begin(), s.end(), 0.0);
      for (std::size_t i = 0; i < N; ++i) {
        const double m = info.mass[i];
        for (std::size_t a = 0; a < d; ++a) {
          const double theta = 2 * std::numbers::pi * x[i * d + a] / info.box.edges[a];
          const std::complex<double> e1(std::cos(theta), std::sin(theta));
          std::complex<double> e = e1;
          for (std::size_t n = 0; n < modes; ++n, e *= e1)
            for (std::size_t b = 0; b < d; ++b) j[(a * d + b) * modes + n] += m * v[i * d + b] * e;
          for (std::size_t b = 0; b < d; ++b) s[a * d + b] += m * m * v[i * d + b] * v[i * d + b];
        }
      }
      for (std::size_t p = 0; p < pairs; ++p) {
        self[p].push_back(s[p]);
        for (std::size_t n = 0; n < modes; ++n) {
          const auto& c = j[p * modes + n];
          power[p * modes + n].push_back(std::norm(c));
          re[p * modes + n].push_back(c.real()), im[p * modes + n].push_back(c.imag());
        }
      }
    }
  }
  if (T < 2) throw InputError(info.path.string() + ": the current spectra need 2 frames or more");
  const double spacing = ens.frame_spacing().value_or(NAN);
  FileSpectra out;
  out.viscosity.resize(modes);
  out.extrapolated.resize(modes);
  for (std::size_t n = 0; n < modes; ++n) {
    double k = 0;
    for (std::size_t a = 0; a < d; ++a) k += 2 * std::numbers::pi * static_cast<double>(n + 1) / info.box.edges[a];
    out.k.push_back(k / static_cast<double>(d));
    for (int pol = 0; pol < 2; ++pol) {
      // The pairs of this polarisation, averaged frame by frame.
      std::vector<double> A(T, 0.0), B(T, 0.0);
      double count = 0;
      for (std::size_t a = 0; a < d; ++a)
        for (std::size_t b = 0; b < d; ++b) {
          if ((a == b) != (pol == 1)) continue;
          const std::size_t p = a * d + b;
          for (std::size_t t = 0; t < T; ++t) A[t] += power[p * modes + n][t], B[t] += self[p][t];
          count += 1;
        }
      if (pol == 0)
        for (std::size_t a = 0; a < d; ++a) {
          std::vector<std::pair<const std::vector<double>*, const std::vector<double>*>> currents;
          for (std::size_t b = 0; b < d; ++b)
            if (b != a) currents.emplace_back(&re[(a * d + b) * modes + n], &im[(a * d + b) * modes + n]);
          const double k_a = 2 * std::numbers::pi * static_cast<double>(n + 1) / info.box.edges[a];
          const DecayTime decay = decay_time(currents);
          out.viscosity[n].push_back(1.0 / (k_a * k_a * decay.tau * spacing));
          out.extrapolated[n].push_back(decay.extrapolated ? 1.0 : 0.0);
        }
      double sum_a = 0, sum_b = 0;
      for (std::size_t t = 0; t < T; ++t) sum_a += A[t] / count, sum_b += B[t] / count;
      const double S = sum_a / sum_b, mean_b = sum_b / static_cast<double>(T);
      std::vector<double> z(T);
      for (std::size_t t = 0; t < T; ++t) z[t] = (A[t] - S * B[t]) / count / mean_b;
      out.S[pol].push_back(S);
      out.S_error[pol].push_back(time_average(z).mean.error);
    }
  }
  return out;
}

// Kept per file for merge: [S_⊥ (modes), S_⊥ error, S_∥, S_∥ error, k], and the viscosities.
void put(Archive& a, std::size_t file, const FileSpectra& f) {
  const std::string key = Ensemble::product_key(file, "currents/");
  a.numbers[key + "spectra"].clear();
  for (const auto* v : {&f.S[0], &f.S_error[0], &f.S[1], &f.S_error[1], &f.k})
    a.numbers[key + "spectra"].insert(a.numbers[key + "spectra"].end(), v->begin(), v->end());
  detail::put_curves(a, key + "viscosity", f.viscosity);
  detail::put_curves(a, key + "viscosity_extrapolated", f.extrapolated);
}

FileSpectra get(const Archive& a, std::size_t file, const std::string& where) {
  const std::string key = Ensemble::product_key(file, "currents/");
  const auto& v = a.number_array(key + "spectra", where);
  const std::size_t modes = v.size() / 5;
  if (v.size() != 5 * modes || modes == 0)
    throw FormatError(where + ": " + key + "spectra is not 5 lists of one value per mode");
  FileSpectra f;
  for (int pol = 0; pol < 2; ++pol) {
    f.S[pol].assign(v.begin() + (2 * pol) * modes, v.begin() + (2 * pol + 1) * modes);
    f.S_error[pol].assign(v.begin() + (2 * pol + 1) * modes, v.begin() + (2 * pol + 2) * modes);
  }
  f.k.assign(v.begin() + 4 * modes, v.end());
  f.viscosity = detail::get_curves(a, key + "viscosity", where);
  if (f.viscosity.size() != modes) throw FormatError(where + ": " + key + "viscosity is not one list per mode");
  // Partials written before the fit (2026-12-24) have no marks: nothing was extrapolated there.
  f.extrapolated = a.has(key + "viscosity_extrapolated/lengths")
                       ? detail::get_curves(a, key + "viscosity_extrapolated", where)
                       : std::vector<std::vector<double>>(modes);
  if (f.extrapolated.size() != modes)
    throw FormatError(where + ": " + key + "viscosity_extrapolated is not one list per mode");
  return f;
}

Curve curve_of(const std::vector<double>& k, const std::vector<Estimate>& e) {
  Curve c;
  for (std::size_t n = 0; n < e.size(); ++n) {
    c.lag_time.push_back(k[n]);
    c.value.push_back(e[n].value), c.error.push_back(e[n].error);
    c.count.push_back(e[n].samples);
  }
  return c;
}

}  // namespace

void report_current_spectra(Ensemble& ens, AnalysisReport& r) {
  ens.require(Field::position | Field::velocity, "the current spectra");
  ens.require_masses("the current spectra");
  if (ens.holds_part_of_the_system())
    throw InputError(ens.info(0).path.string() + ": the current spectra need every particle ([output] particles)");
  std::vector<FileSpectra> files;
  for (std::size_t k = 0; k < ens.size(); ++k) {
    files.push_back(detail::per_file(
        ens, k, "currents", [&] { return file_spectra(ens, k); },
        [&](const FileSpectra& f) { put(ens.products(), k, f); },
        [&] { return get(ens.products(), k, ens.product_source(k)); }));
  }
  const std::size_t modes = files.front().k.size();
  for (std::size_t k = 1; k < files.size(); ++k)
    if (files[k].k.size() != modes)
      throw FormatError(ens.info(k).path.string() + ": its current spectra have " + std::to_string(files[k].k.size()) +
                        " modes, " + ens.info(0).path.string() + "'s " + std::to_string(modes));
  CollectiveModes modes_report;
  modes_report.k = files.front().k;
  modes_report.dimension = ens.dimension();
  for (double L : ens.info(0).box.edges) modes_report.box += L / static_cast<double>(ens.info(0).box.edges.size());
  for (std::size_t n = 0; n < modes; ++n) {
    for (int pol = 0; pol < 2; ++pol) {
      Estimate S;
      if (files.size() > 1) {
        std::vector<double> per_file;
        for (const auto& f : files) per_file.push_back(f.S[pol][n]);
        S = sample_mean(per_file);
      } else {
        S = Estimate(files[0].S[pol][n], files[0].S_error[pol][n], 0);
      }
      (pol == 0 ? modes_report.transverse : modes_report.longitudinal).push_back(S);
    }
    std::vector<double> nu;
    for (const auto& f : files) {
      double mean = 0;
      for (double x : f.viscosity[n]) mean += x / static_cast<double>(f.viscosity[n].size());
      if (files.size() > 1) nu.push_back(mean);
    }
    Estimate viscosity = files.size() > 1 ? sample_mean(nu) : sample_mean(files[0].viscosity[n]);
    if (files.size() == 1)
      add_warning(viscosity, "from the " + std::to_string(files[0].viscosity[n].size()) +
                                 " wave axes of one file: few, and not independent; give several realizations");
    bool extrapolated = false;
    for (const auto& f : files)
      for (double x : f.extrapolated[n]) extrapolated = extrapolated || x != 0;
    if (extrapolated)
      add_warning(viscosity, "mode " + std::to_string(n + 1) +
                                 " outlives half the run: its decay time extrapolated from an exponential fit");
    modes_report.viscosity.push_back(viscosity);
  }
  r.curves.push_back(
      {"transverse_current_spectrum", ens.n_species(), curve_of(modes_report.k, modes_report.transverse)});
  r.curves.push_back(
      {"longitudinal_current_spectrum", ens.n_species(), curve_of(modes_report.k, modes_report.longitudinal)});
  r.curves.push_back({"transverse_viscosity", ens.n_species(), curve_of(modes_report.k, modes_report.viscosity)});
  r.notes.push_back("currents: S_⊥(k), S_∥(k) = ⟨|j(k)|²⟩/⟨Σ m²v²⟩ of the momentum current at k = 2πn/L, n = 1…" +
                    std::to_string(modes) + " (series *_current_spectrum, lag_time = k), and ν = 1/(k² τ_k) from the " +
                    "transverse currents' 1/e decay times (transverse_viscosity); S_⊥(k_min) = " +
                    format_estimate(modes_report.transverse.front()));
  // A curve carries no flag of its own: a flagged ν says so here.
  for (const auto& nu : modes_report.viscosity)
    if (!nu.warning.empty() &&
        std::find(r.notes.begin(), r.notes.end(), "currents: ν(k) " + nu.warning) == r.notes.end())
      r.notes.push_back("currents: ν(k) " + nu.warning);
  r.collective_modes = std::move(modes_report);
}

}  // namespace granfd
