#pragma once
// Minimal work sharing over all cores: rows are handed out through an atomic counter so uneven rows
// (early ray termination, empty regions) balance themselves.
#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace lao {

inline unsigned defaultThreadCount() {
  return std::max(1u, std::thread::hardware_concurrency());
}

// Calls fn(item) for item in [0, count) on `threads` threads; stops handing out items once *stop is set.
template <typename Fn>
void parallelFor(long count, unsigned threads, const std::atomic<bool>* stop, Fn&& fn) {
  std::atomic<long> next{0};
  auto worker = [&] {
    for (long i; (i = next.fetch_add(1, std::memory_order_relaxed)) < count;) {
      if (stop && stop->load(std::memory_order_relaxed)) return;
      fn(i);
    }
  };
  threads = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(std::max(1L, count))));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

} // namespace lao
