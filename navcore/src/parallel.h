// parallel.h (internal): the builders' one threading pattern.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace navcore::detail {

/// The number of threads to use for `items` independent pieces of work:
/// `requested` (0 = the hardware's count), and no more than one per 64 items.
inline unsigned worker_count(unsigned requested, std::size_t items) {
  if (requested == 0) requested = std::max(1u, std::thread::hardware_concurrency());
  return std::min<unsigned>(requested, static_cast<unsigned>(std::max<std::size_t>(1, items / 64)));
}

/// Runs work(t) for t in [0, threads), on the calling thread when there is one.
template <class Work>
void run_on_threads(unsigned threads, Work&& work) {
  if (threads <= 1) {
    work(0u);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work, t);
  for (auto& th : pool) th.join();
}

}  // namespace navcore::detail
