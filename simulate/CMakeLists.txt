find_package(toml11 CONFIG REQUIRED)

add_library(granfd_simulate
  src/random.cpp
  src/scene.cpp
  src/particle_state.cpp
  src/driving.cpp
  src/dsmc.cpp
  src/cell_grid.cpp
  src/edmd.cpp
  src/pair_timing.cpp
  src/integrator.cpp
  src/engines.cpp
  src/initial_state.cpp
  src/protocol.cpp
  src/run.cpp)
add_library(granfd::simulate ALIAS granfd_simulate)
target_include_directories(granfd_simulate PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(granfd_simulate PUBLIC granfd::formats $<BUILD_INTERFACE:granfd_warnings> PRIVATE toml11::toml11)
set_target_properties(granfd_simulate PROPERTIES EXPORT_NAME simulate)
