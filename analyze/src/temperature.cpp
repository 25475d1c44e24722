#include <cmath>
#include <cstdio>
#include <optional>

#include "granfd/analyze/observables.hpp"
#include "granfd/core/error.hpp"
#include "granfd/core/peculiar_temperature.hpp"
#include "granfd/core/species_temperature.hpp"
#include "products.hpp"

namespace granfd {

namespace {

// T_s(t) of the whole system as the simulator recorded it (/observables/temperature), over the
// time window of the frames: for files that hold part of the system, whose centre of mass and
// missing species their velocities cannot give.
void system_temperature_series(const Ensemble& ens, std::size_t k, std::vector<std::vector<double>>& series) {
  const auto& info = ens.info(k);
  const std::size_t S = ens.n_species();
  const auto [a, b] = ens.frames(k);
  const double from = info.time[a], to = info.time[b - 1];
  for (std::size_t r = 0; r < info.system_temperature_time.size(); ++r) {
    const double t = info.system_temperature_time[r];
    if (t < from || t > to) continue;
    double global = 0;
    for (std::size_t s = 0; s < S; ++s) {
      const double T = info.system_temperature[r * S + s];
      series[s].push_back(T);
      global += ens.fraction(s) * T;
    }
    series[S].push_back(global);
  }
  if (series[0].size() < 2)
    throw InputError(info.path.string() + ": /observables/temperature has fewer than 2 samples in the window");
}

}  // namespace

TemperatureResult compute_temperature(Ensemble& ens) {
  const bool from_observables = ens.holds_part_of_the_system();
  if (!from_observables) {
    ens.require(Field::velocity, "the temperature");
    ens.require_masses("the temperature");
    std::size_t total = 0;
    for (std::size_t s = 0; s < ens.n_species(); ++s) total += ens.count(s);
    if (total < 2)
      throw InputError(
          ens.info(0).path.string() +
          ": one particle: it is its own centre of mass, so it has no peculiar velocity and no temperature");
  }
  const std::size_t S = ens.n_species();
  const auto d = static_cast<std::size_t>(ens.dimension());
  std::vector<std::vector<double>> file_means(S + 1);
  TemperatureResult result;
  std::vector<TimeAverage> last(S + 1);
  std::vector<std::size_t> counts;
  std::vector<double> masses;
  for (std::size_t s = 0; s < S; ++s) counts.push_back(ens.count(s)), masses.push_back(ens.mass(s));
  const auto& physics = ens.info(0).physics;
  const std::vector<int> test = physics ? physics->test_particles : std::vector<int>{};
  const std::vector<double> unbias =
      from_observables ? std::vector<double>{} : peculiar_temperature_correction(counts, masses, test);
  std::vector<std::vector<double>> all_series(S);  // one file: the frames' T_s, for the ratios
  for (std::size_t k = 0; k < ens.size(); ++k) {
    const std::string key = Ensemble::product_key(k, "temperature/means");  // [S + 1]: T_s, then T
    const std::vector<double> means = detail::per_file(
        ens, k, "temperature",
        [&] {
          auto& reader = ens.reader(k);
          const auto& info = reader.info();
          const auto [a, b] = ens.frames(k);
          std::vector<std::vector<double>> series(S + 1);
          FrameBlock block;
          const std::size_t chunk = reader.preferred_block_frames();
          if (from_observables) system_temperature_series(ens, k, series);
          std::optional<SpeciesTemperature> temperature_of;
          if (!from_observables) {
            std::vector<std::size_t> dragged;
            if (info.markers.has_drag)
              for (auto i : info.markers.drag.tagged) dragged.push_back(static_cast<std::size_t>(i));
            temperature_of.emplace(info.species, info.mass, S, d, test, dragged, true, unbias);
          }
          std::vector<double> T(S);
          for (std::size_t first = a; !from_observables && first < b; first += chunk) {
            block = reader.read(first, std::min(chunk, b - first), Field::velocity, std::move(block));
            for (std::size_t t = 0; t < block.n_frames; ++t) {
              (*temperature_of)({block.velocity.data() + t * block.frame_stride(), info.n_particles * d}, T);
              double global = 0;
              for (std::size_t s = 0; s < S; ++s) {
                series[s].push_back(T[s]);
                global += ens.fraction(s) * T[s];
              }
              series[S].push_back(global);
            }
          }
          std::vector<double> means(S + 1);
          for (std::size_t s = 0; s <= S; ++s) {
            last[s] = time_average(series[s]);
            means[s] = last[s].mean.value;
          }
          if (ens.size() == 1)
            for (std::size_t s = 0; s < S; ++s) all_series[s] = std::move(series[s]);
          return means;
        },
        [&](const std::vector<double>& m) { ens.products().numbers[key] = m; },
        [&] {
          const auto& m = ens.products().number_array(key, ens.product_source(k));
          if (m.size() != S + 1) throw FormatError(ens.product_source(k) + ": " + key + " is not S + 1 means");
          return m;
        });
    for (std::size_t s = 0; s <= S; ++s) file_means[s].push_back(means[s]);
  }
  // The ratios by the delta method on the series z = (T_s − r T_0)/⟨T_0⟩ (frames of one file, or
  // the files' means).
  for (std::size_t s = 0; s < S; ++s) {
    const auto& num = ens.size() > 1 ? file_means[s] : all_series[s];
    const auto& den = ens.size() > 1 ? file_means[0] : all_series[0];
    double a = 0, b = 0;
    for (std::size_t t = 0; t < num.size(); ++t) a += num[t], b += den[t];
    const double r = a / b, mean_den = b / static_cast<double>(den.size());
    std::vector<double> z(num.size());
    for (std::size_t t = 0; t < num.size(); ++t) z[t] = (num[t] - r * den[t]) / mean_den;
    Estimate e = ens.size() > 1 ? sample_mean(z) : time_average(z).mean;
    e.value = r;
    if (s == 0) e.error = 0, e.warning.clear();
    result.ratio.push_back(e);
  }
  for (std::size_t s = 0; s <= S; ++s) {
    const Estimate e = ens.size() > 1 ? sample_mean(file_means[s], "files") : last[s].mean;
    if (s < S)
      result.species.push_back(e);
    else
      result.global = e;
  }
  const auto three_digits = [](double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", x);
    return std::string(text);
  };
  result.method =
      ens.size() > 1
          ? "mean over " + std::to_string(ens.size()) + " realizations (files)"
          : "time average, error from the integrated autocorrelation time (tau_int = " + three_digits(last[0].tau_int) +
                " frames, window " + std::to_string(last[0].window) +
                (last[0].resolved ? ")" : "; unresolved: " + last[0].mean.warning + ")");
  if (from_observables) result.method += "; from /observables/temperature, the simulator's T_s of the whole system";
  return result;
}

}  // namespace granfd
