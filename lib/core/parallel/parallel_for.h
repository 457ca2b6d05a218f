#pragma once
// An OpenMP loop that carries exceptions out. An exception must not leave an
// OpenMP region (the runtime calls std::terminate, and the tool's one-line
// error is lost): each index keeps its own, every index runs, and the first
// in index order is rethrown after the loop, so the error reported does not
// depend on the thread count or schedule.

#include <omp.h>

#include <exception>
#include <vector>

namespace pullbounds::parallel {

// Calls body(i) for i in [0, n) on `threads` threads (dynamic schedule, one
// index per chunk). threads <= 0: OpenMP's default.
template <class Body>
void for_each_index(long n, int threads, const Body& body) {
  if (n <= 0) return;
  std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
  const int t = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(t)
  for (long i = 0; i < n; ++i) {
    try {
      body(i);
    } catch (...) {
      errors[static_cast<size_t>(i)] = std::current_exception();
    }
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace pullbounds::parallel
