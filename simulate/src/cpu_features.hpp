#pragma once
// What the processor offers beyond the x86-64 baseline, for the hand-written vector paths (the
// random lanes, the EDMD pair timing) and for the tests that compare them with their portable
// twins. Asked once; false off x86-64 or without GCC/Clang builtins.
namespace granfd::cpu {

#if defined(__x86_64__) && defined(__GNUC__)
inline bool supports_avx2() {
  static const bool has = [] {
    __builtin_cpu_init();  // in case the first call runs in a static constructor
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
}
inline bool supports_avx512f() {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") != 0;
  }();
  return has;
}
#else
inline bool supports_avx2() { return false; }
inline bool supports_avx512f() { return false; }
#endif

}  // namespace granfd::cpu
