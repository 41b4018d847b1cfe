#pragma once
// Volume-sized buffers on transparent huge pages where the kernel offers them (THP in
// "madvise" mode, as on Debian): the first touch of a fresh buffer costs a page fault per
// 4 KiB page, which on a virtual machine is most of the time of filling it (64 MiB: ~200 ms
// here against ~10 ms on 2 MiB pages; docs/performance.md, "How cost grows"). Advice only:
// where it is refused the buffer is the same, on small pages. INCISE_HUGE_PAGES=0 in the
// environment turns the advice off (for an A/B).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace incise {

inline bool hugePagesAdvised() {
  static const bool on = [] {
    const char* e = std::getenv("INCISE_HUGE_PAGES");
    return !(e && std::strcmp(e, "0") == 0);
  }();
  return on;
}

// A vector of n value-initialized elements whose storage was advised huge pages before its
// first touch (buffers of 4 MiB and more).
template <typename T>
std::vector<T> largeVector(size_t n) {
  std::vector<T> v;
  v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr uintptr_t kHuge = uintptr_t(2) << 20;
  const size_t bytes = n * sizeof(T);
  if (bytes >= 2 * kHuge && hugePagesAdvised()) {
    const uintptr_t begin = (uintptr_t(v.data()) + kHuge - 1) & ~(kHuge - 1);
    const uintptr_t end = (uintptr_t(v.data()) + bytes) & ~(kHuge - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
#endif
  v.resize(n);
  return v;
}

}  // namespace incise
