# Benchmarks: never part of ctest. Run from build/bin, e.g. `build/bin/bench_h5md`.
add_executable(bench_h5md bench_h5md.cpp)
target_link_libraries(bench_h5md PRIVATE granfd::formats benchmark::benchmark ${HDF5_C_LIBRARIES} granfd_warnings)
target_include_directories(bench_h5md SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})

add_executable(bench_dsmc bench_dsmc.cpp)
target_link_libraries(bench_dsmc PRIVATE granfd::simulate benchmark::benchmark granfd_warnings)
target_include_directories(bench_dsmc PRIVATE ${CMAKE_SOURCE_DIR}/simulate/src)

add_executable(bench_msd bench_msd.cpp)
target_link_libraries(bench_msd PRIVATE granfd::analyze benchmark::benchmark granfd_warnings)

add_executable(bench_edmd bench_edmd.cpp)
target_link_libraries(bench_edmd PRIVATE granfd::simulate benchmark::benchmark granfd_warnings)
target_include_directories(bench_edmd PRIVATE ${CMAKE_SOURCE_DIR}/simulate/src)
