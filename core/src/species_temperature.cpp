#include "granfd/core/species_temperature.hpp"

namespace granfd {

SpeciesTemperature::SpeciesTemperature(std::vector<std::int32_t> species, std::vector<double> mass,
                                       std::size_t n_species, std::size_t dimension, std::vector<int> test_species,
                                       std::span<const std::size_t> dragged, bool relative_to_centre_of_mass,
                                       std::vector<double> unbias)
    : m_species(std::move(species)), m_mass(std::move(mass)), m_n_species(n_species), m_dimension(dimension),
      m_test(n_species, 0), m_left_out(m_species.size(), 0), m_kept(n_species, 0),
      m_relative(relative_to_centre_of_mass), m_unbias(std::move(unbias)), m_sum(n_species), m_raw(n_species) {
  for (std::size_t s = 0; s < n_species && s < test_species.size(); ++s) m_test[s] = test_species[s] != 0 ? 1 : 0;
  std::vector<std::size_t> pushed(n_species, 0), count(n_species, 0);
  for (const std::size_t i : dragged)
    if (i < m_left_out.size() && !m_left_out[i]) m_left_out[i] = 1, ++pushed[static_cast<std::size_t>(m_species[i])];
  for (std::size_t i = 0; i < m_species.size(); ++i) ++count[static_cast<std::size_t>(m_species[i])];
  for (std::size_t i = 0; i < m_species.size(); ++i) {
    const auto s = static_cast<std::size_t>(m_species[i]);
    if (pushed[s] == count[s]) m_left_out[i] = 0;  // all dragged: all kept
    m_kept[s] += m_left_out[i] ? 0 : 1;
  }
}

void SpeciesTemperature::operator()(std::span<const double> v, std::span<double> temperature) const {
  const std::size_t S = m_n_species, d = m_dimension, n = m_species.size();
  double momentum[3] = {0, 0, 0}, total_mass = 0;
  if (m_relative)
    for (std::size_t i = 0; i < n; ++i) {
      if (m_test[static_cast<std::size_t>(m_species[i])]) continue;
      total_mass += m_mass[i];
      for (std::size_t ax = 0; ax < d; ++ax) momentum[ax] += m_mass[i] * v[i * d + ax];
    }
  std::fill(m_sum.begin(), m_sum.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (m_left_out[i]) continue;
    const auto s = static_cast<std::size_t>(m_species[i]);
    const double shift = !m_relative || m_test[s] ? 0.0 : 1.0 / total_mass;
    double v2 = 0;
    for (std::size_t ax = 0; ax < d; ++ax) {
      const double u = v[i * d + ax] - shift * momentum[ax];
      v2 += u * u;
    }
    m_sum[s] += m_mass[i] * v2;
  }
  for (std::size_t s = 0; s < S; ++s) m_raw[s] = m_sum[s] / (static_cast<double>(d) * static_cast<double>(m_kept[s]));
  for (std::size_t s = 0; s < S; ++s) {
    if (m_unbias.empty()) {
      temperature[s] = m_raw[s];
      continue;
    }
    double T = 0;
    for (std::size_t r = 0; r < S; ++r) T += m_unbias[s * S + r] * m_raw[r];
    temperature[s] = T;
  }
}

}  // namespace granfd
