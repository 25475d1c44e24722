# One INTERFACE target carries the warning flags (and the sanitizers) for every granfd target,
# and three code-generation flags that change no result: -fno-math-errno (granfd never reads
# errno; without it every sqrt carries a branch to the libm call that sets it),
# -fno-trapping-math (granfd never enables floating-point traps; without it a select between
# two computed doubles stays a branch) and -fopenmp-simd (honours `#pragma omp simd`, no
# OpenMP runtime). Together they let the EDMD pair scan run without branches (bench_edmd).
add_library(granfd_warnings INTERFACE)
target_compile_options(granfd_warnings INTERFACE -fno-math-errno -fno-trapping-math -fopenmp-simd
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)
if(GRANFD_SANITIZE)
  target_compile_options(granfd_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(granfd_warnings INTERFACE -fsanitize=address,undefined)
endif()
