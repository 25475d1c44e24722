#include "granfd/analyze/kinetic_theory.hpp"

#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "granfd/core/method_traits.hpp"
#include "granfd/core/vocabulary.hpp"

namespace granfd {

namespace {

std::vector<double> balance(const std::vector<double>& T, const KineticTheoryInput& in, ThermostatKind driving,
                            double chi) {
  const auto& p = in.physics;
  const std::size_t S = T.size();
  const double d = 2.0;
  std::vector<double> f(S, 0.0);
  for (std::size_t s = 0; s < S; ++s) {
    const double m = in.mass[s];
    if (p.coupled[s]) {
      if (driving == ThermostatKind::white_noise)
        f[s] += 0.5 * d * (m * p.xi0_squared - 2.0 * p.zeta * T[s] / m);
      else if (driving == ThermostatKind::heat_bath)
        f[s] += d * p.bath_gamma * (p.bath_temperature - T[s]) / m;
    }
    for (std::size_t r = 0; r < S; ++r) {
      if (p.are_test_particles(r)) continue;  // no one feels a test particle
      const double M = m + in.mass[r], mu = in.mass[r] / M, tau = T[s] / m + T[r] / in.mass[r];
      const double sigma = 0.5 * (p.diameter[s] + p.diameter[r]);
      const double a = p.alpha[s][r];
      f[s] += in.number_density[r] * chi * sigma * 4.0 * std::sqrt(std::numbers::pi / 2.0) * std::pow(tau, 1.5) *
              (1.0 + a) * m * mu * (0.5 * mu * (a - 1.0) - (T[s] - T[r]) / (M * tau));
    }
  }
  return f;
}

}  // namespace

std::optional<std::vector<double>> gaussian_temperatures(const KineticTheoryInput& in) {
  const auto& p = in.physics;
  const std::size_t S = in.mass.size();
  // The names through the one table the simulator wrote them with: an unknown name gives no theory.
  const auto driving = kind_named(p.thermostat, thermostat_names);
  const auto method = kind_named(p.method, method_names);
  if (!driving || !method || *driving == ThermostatKind::none) return std::nullopt;
  if (p.dimension != 2 || S == 0 || p.diameter.size() != S || p.alpha.size() != S) return std::nullopt;
  bool driven = false;
  for (auto c : p.coupled) driven = driven || c != 0;
  if (!driven) return std::nullopt;
  const double phi = p.packing_fraction;
  const double chi = contact_value(*method, phi);
  // Start from the driving's own scale and iterate Newton with a numerical Jacobian.
  std::vector<double> T(S, *driving == ThermostatKind::heat_bath ? p.bath_temperature : 1.0);
  for (int iteration = 0; iteration < 200; ++iteration) {
    const auto f = balance(T, in, *driving, chi);
    const auto n = static_cast<Eigen::Index>(S);
    Eigen::MatrixXd J(n, n);
    for (Eigen::Index c = 0; c < n; ++c) {
      auto up = T;
      const auto uc = static_cast<std::size_t>(c);
      const double h = 1e-7 * std::max(T[uc], 1e-12);
      up[uc] += h;
      const auto g = balance(up, in, *driving, chi);
      for (Eigen::Index r = 0; r < n; ++r)
        J(r, c) = (g[static_cast<std::size_t>(r)] - f[static_cast<std::size_t>(r)]) / h;
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(J);
    if (!lu.isInvertible()) return std::nullopt;
    const Eigen::VectorXd step = lu.solve(Eigen::Map<const Eigen::VectorXd>(f.data(), n));
    const std::vector<double> delta(step.data(), step.data() + n);
    double change = 0;
    for (std::size_t s = 0; s < S; ++s) {
      // Damped: temperatures stay positive.
      const double next = T[s] - delta[s];
      T[s] = next > 0 ? next : 0.5 * T[s];
      change = std::max(change, std::abs(delta[s]) / T[s]);
    }
    if (change < 1e-13) return T;
  }
  return std::nullopt;
}

}  // namespace granfd
