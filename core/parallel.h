#pragma once
// Data-parallel loops for the model build: contiguous chunks of an index range, one per
// hardware thread, results independent of the thread count (each index is computed alone).
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace dg {

// Calls fn(begin, end) on disjoint chunks covering [0, n), the calling thread taking the first;
// runs serially below `grain` indices per thread. fn must be safe to run concurrently on
// disjoint ranges. The first exception thrown by any chunk is rethrown after all have ended.
template <class F>
void parallelChunks(std::size_t n, std::size_t grain, F&& fn) {
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t chunks = std::clamp<std::size_t>(n / std::max<std::size_t>(grain, 1), 1, hw);
  if (chunks <= 1) {
    fn(std::size_t(0), n);
    return;
  }
  std::vector<std::exception_ptr> errors(chunks);
  std::vector<std::thread> pool;
  auto run = [&](std::size_t c) {
    try {
      fn(n * c / chunks, n * (c + 1) / chunks);
    } catch (...) {
      errors[c] = std::current_exception();
    }
  };
  for (std::size_t c = 1; c < chunks; ++c) pool.emplace_back(run, c);
  run(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace dg
