#include "granfd/simulate/integrator.hpp"

#include "granfd/simulate/driving.hpp"

namespace granfd {

Integrator::~Integrator() = default;

Integrator::Integrator(ParticleState state, std::unique_ptr<Driving> driving)
    : m_state(std::move(state)), m_driving(std::move(driving)) {}

}  // namespace granfd
