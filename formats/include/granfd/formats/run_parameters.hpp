#pragma once
// The physical parameters of a granfd run, stored in /parameters/granfd/physics so that an
// analysis can put kinetic theory beside its measurements without parsing the scene (the
// simulator and the analysis share only the file). Symbols as in the paper; reduced units.
#include <cstddef>
#include <string>
#include <vector>

namespace granfd {

struct RunParameters {
  std::string method;  ///< dsmc-homogeneous, dsmc-cells, edmd
  int dimension = 2;
  double number_density = 0;                    ///< n = N / L^d
  double packing_fraction = 0;                  ///< φ
  std::vector<double> diameter;                 ///< σ_s
  /// N_s of the simulated system; the file's particle group may hold fewer ([output] particles).
  /// Empty in files written before 2026-12-16.
  std::vector<std::size_t> count;
  std::vector<double> mass;  ///< m_s (the same empty case)
  std::vector<int> coupled;                     ///< 1 when species s is driven
  /// 1 when species s are test particles (scene.hpp: they act on no one, n and φ leave them out).
  /// All 0 for files without the dataset (written before 2026-12-16).
  std::vector<int> test_particles;
  std::vector<std::vector<double>> alpha;       ///< α_rs
  std::string thermostat;                       ///< white-noise, heat-bath, none
  double xi0_squared = 0, zeta = 0;             ///< white noise
  double bath_temperature = 0, bath_gamma = 0;  ///< heat bath

  [[nodiscard]] bool are_test_particles(std::size_t s) const {
    return s < test_particles.size() && test_particles[s] != 0;
  }
};

}  // namespace granfd
