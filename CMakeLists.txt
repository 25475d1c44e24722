cmake_minimum_required(VERSION 3.25)
project(granfd VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(GRANFD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRANFD_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)

include(cmake/warnings.cmake)
include(cmake/version.cmake)

find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 CONFIG REQUIRED)
find_package(Boost REQUIRED)  # header-only: Boost.Math (Student-t quantiles)
find_package(GTest REQUIRED)

add_subdirectory(formats)
add_subdirectory(simulate)
add_subdirectory(analyze)
add_subdirectory(tools)

enable_testing()
add_subdirectory(tests)

if(GRANFD_BUILD_BENCH)
  find_package(benchmark CONFIG)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is not built")
  endif()
endif()
