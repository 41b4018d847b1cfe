#pragma once
// A minimal parallel-for over an index range on std::thread (no pool: the work items
// here are whole passes of seconds, so thread start-up is noise).
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace incise {

inline int resolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hc = std::thread::hardware_concurrency();
  return hc == 0 ? 1 : int(hc);
}

// Calls fn(begin, end) on `threads` contiguous chunks of [0, n); rethrows the first
// exception of any worker on the calling thread.
template <class Fn>
void parallelFor(size_t n, int threads, Fn&& fn) {
  const size_t t = std::min<size_t>(size_t(resolveThreads(threads)), std::max<size_t>(n, 1));
  if (t <= 1) {
    fn(size_t(0), n);
    return;
  }
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(t);
  for (size_t w = 0; w < t; ++w) {
    workers.emplace_back([&, w] {
      try {
        fn(n * w / t, n * (w + 1) / t);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  }
  for (auto& th : workers) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace incise
