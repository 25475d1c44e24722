# granfd::core — the physics and statistics both sides use, under the file layer: error types,
# estimates and their error bars, the per-frame species temperature, the contact value, the
# vocabulary of methods and thermostats, digests. It includes nothing else of granfd's
# (tests/dependency_rule.sh).
add_library(granfd_core
  src/estimate.cpp
  src/peculiar_temperature.cpp
  src/species_temperature.cpp
  src/memory_budget.cpp)
add_library(granfd::core ALIAS granfd_core)
target_include_directories(granfd_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(granfd_core PRIVATE Boost::headers Eigen3::Eigen PUBLIC $<BUILD_INTERFACE:granfd_warnings>)
set_target_properties(granfd_core PROPERTIES EXPORT_NAME core)
