# libFuzzer targets, one per reader and one for the scene parser (scripts/fuzz). Built with clang
# and GRANFD_FUZZ=ON: every granfd library is then instrumented for coverage (and ASan + UBSan).
foreach(target h5md lammps extxyz scene)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE granfd::formats granfd::simulate granfd_warnings)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
