# The installed CMake package: `find_package(granfd)` gives granfd::core, granfd::formats, granfd::simulate and
# granfd::analyze (static libraries and their public headers), with the dependencies their
# private code links (HDF5, toml11, FFTW3, Threads, Boost headers) found again by the consumer.
include(CMakePackageConfigHelpers)
install(TARGETS granfd_core granfd_formats granfd_simulate granfd_analyze EXPORT granfdTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(lib core formats simulate analyze)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/${lib}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
set(GRANFD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/granfd)
install(EXPORT granfdTargets NAMESPACE granfd:: FILE granfdTargets.cmake DESTINATION ${GRANFD_CMAKE_DIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/granfdConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/generated/granfdConfig.cmake INSTALL_DESTINATION ${GRANFD_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/granfdConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/generated/granfdConfig.cmake ${CMAKE_BINARY_DIR}/generated/granfdConfigVersion.cmake
        DESTINATION ${GRANFD_CMAKE_DIR})
