# One INTERFACE target carries the warning flags (and the sanitizers) for every granfd target,
# and four code-generation flags that change no result: -fno-math-errno (granfd never reads
# errno; without it every sqrt carries a branch to the libm call that sets it),
# -fno-trapping-math (granfd never enables floating-point traps; without it a select between
# two computed doubles stays a branch) and -fopenmp-simd (honours `#pragma omp simd`, no
# OpenMP runtime), and -ffp-contract=off (no a·b + c fused behind the code's back: GCC fuses
# under target("avx512f"), which implies FMA, so a function cloned for AVX-512 and for AVX2
# would otherwise give other numbers on other machines; an FMA is written as std::fma where
# one is meant). The first three let the EDMD pair scan run without branches (bench_edmd).
add_library(granfd_warnings INTERFACE)
target_compile_options(granfd_warnings INTERFACE -fno-math-errno -fno-trapping-math -fopenmp-simd -ffp-contract=off
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)
if(GRANFD_FUZZ)
  # Coverage for libFuzzer in every library; the fuzz targets add the fuzzer's main.
  target_compile_options(granfd_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(granfd_warnings INTERFACE -fsanitize=address,undefined)
elseif(GRANFD_SANITIZE)
  target_compile_options(granfd_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(granfd_warnings INTERFACE -fsanitize=address,undefined)
endif()
