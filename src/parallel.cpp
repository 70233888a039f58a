#include <algorithm>
#include <thread>
#include <vector>
#include <wallfollow/parallel.hpp>

namespace wallfollow {

void OnThreads(int threads, const std::function<void(int)>& fn) {
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(fn, t);
  fn(0);
  for (auto& th : pool) th.join();
}

void ParallelFor(size_t n, int threads, const std::function<void(size_t)>& fn,
                 const std::atomic<bool>* stop) {
  std::atomic<size_t> next{0};
  const int used = static_cast<int>(std::max<size_t>(1, std::min<size_t>(n, threads)));
  OnThreads(used, [&](int) {
    for (size_t k = next++; k < n; k = next++) {
      if (stop != nullptr && stop->load(std::memory_order_relaxed)) return;
      fn(k);
    }
  });
}

}  // namespace wallfollow
