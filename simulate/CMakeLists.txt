find_package(toml11 CONFIG REQUIRED)

add_library(granfd_simulate
  src/random.cpp
  src/scene.cpp
  src/particle_state.cpp
  src/driving.cpp
  src/dsmc.cpp
  src/edmd.cpp
  src/integrator.cpp
  src/run.cpp)
add_library(granfd::simulate ALIAS granfd_simulate)
target_include_directories(granfd_simulate PUBLIC include PRIVATE src)
target_link_libraries(granfd_simulate PUBLIC granfd::formats granfd_warnings PRIVATE toml11::toml11)
