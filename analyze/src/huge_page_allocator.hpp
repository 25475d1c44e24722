#pragma once
// An allocator for the large per-particle time series of the analysis (hundreds of MB): above
// 4 MiB it asks the kernel for transparent huge pages (madvise, Linux), so that the first touch
// of the buffer takes a fault per 2 MiB instead of per 4 KiB. On a virtual machine those faults
// cost a third of an MSD run (bench_msd, perf: page faults and the zeroing inside them).
// Elsewhere, or below the threshold, it is plain operator new.
#include <cstddef>
#include <cstdlib>
#include <new>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace granfd::detail {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t huge_page = std::size_t{2} << 20U;

  HugePageAllocator() = default;
  template <class U>
  explicit HugePageAllocator(const HugePageAllocator<U>& /*other*/) {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < 2 * huge_page) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
    void* p = std::aligned_alloc(huge_page, rounded);
    if (p == nullptr) throw std::bad_alloc();
#ifdef __linux__
    (void)madvise(p, rounded, MADV_HUGEPAGE);  // a hint: refused, the pages are ordinary ones
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < 2 * huge_page)
      ::operator delete(p);
    else
      std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>& /*other*/) const {
    return true;
  }
};

}  // namespace granfd::detail
