#include "granfd/simulate/engines.hpp"

#include "dsmc.hpp"
#include "edmd.hpp"
#include "granfd/core/error.hpp"

namespace granfd {

std::unique_ptr<Integrator> make_integrator(const Scene& scene, ParticleState initial, std::uint64_t realization) {
  switch (scene.method) {
    case Method::dsmc_homogeneous:
      return std::make_unique<Dsmc>(scene, std::move(initial), realization, false);
    case Method::dsmc_cells:
      return std::make_unique<Dsmc>(scene, std::move(initial), realization, true);
    case Method::edmd:
      return std::make_unique<Edmd>(scene, std::move(initial), realization);
  }
  throw InputError(scene.source.string() + ": unknown method");
}

}  // namespace granfd
