find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(Threads REQUIRED)

add_library(granfd_analyze
  src/correlator.cpp
  src/ensemble.cpp
  src/ensemble_archive.cpp
  src/products.cpp
  src/series_correlation.cpp
  src/fit.cpp
  src/temperature.cpp
  src/msd.cpp
  src/mobility.cpp
  src/zero_field_mobility.cpp
  src/response.cpp
  src/report.cpp
  src/kinetic_theory.cpp
  src/stopping_rule.cpp
  src/registry.cpp
  src/velocity_autocorrelation.cpp
  src/current_spectra.cpp
  src/mode_sum.cpp)
add_library(granfd::analyze ALIAS granfd_analyze)
target_include_directories(granfd_analyze PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(granfd_analyze PUBLIC granfd::formats $<BUILD_INTERFACE:granfd_warnings>
                      PRIVATE PkgConfig::FFTW3 Threads::Threads Eigen3::Eigen $<BUILD_INTERFACE:granfd_version>)
set_target_properties(granfd_analyze PROPERTIES EXPORT_NAME analyze)
