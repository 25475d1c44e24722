# The code version stored in every output file: `git describe` at configure and build time.
set(GRANFD_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/granfd/version.hpp)
add_custom_target(granfd_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${GRANFD_VERSION_HEADER}
          -DFALLBACK=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${GRANFD_VERSION_HEADER}
  COMMENT "granfd version header")
add_library(granfd_version INTERFACE)
target_include_directories(granfd_version INTERFACE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(granfd_version granfd_version_header)
