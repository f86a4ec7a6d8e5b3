// training_parallel.h — the one parallel loop of forest training: body(i, worker) for i in
// 0 … n−1 on up to `threads` threads (the caller's among them), items handed out in order.
// Results must not depend on which worker ran an item: `worker` (0 … threads−1) only picks
// the caller's scratch space.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace hotrack::internal {

template <typename Body>
void parallelFor(std::size_t n, int threads, const Body& body) {
  const int workers = static_cast<int>(std::min<std::size_t>(std::size_t(std::max(threads, 1)), n));
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i, 0);
    return;
  }
  std::atomic<std::size_t> next{0};
  auto work = [&](int worker) {
    for (std::size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) body(i, worker);
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (std::thread& t : pool) t.join();
}

}  // namespace hotrack::internal
