#include <algorithm>
#include <thread>
#include <vector>
#include <wallfollow/parallel.hpp>

namespace wallfollow {

int UsableThreads(int requested) {
  const int machine = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, std::min(requested, std::max(4, 2 * machine)));
}

void OnThreads(int threads, const std::function<void(int)>& fn) {
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(fn, t);
  fn(0);
  for (auto& th : pool) th.join();
}

void ParallelFor(size_t n, int threads, const std::function<void(size_t)>& fn,
                 const std::atomic<bool>* stop) {
  std::atomic<size_t> next{0};
  const int used =
      static_cast<int>(std::max<size_t>(1, std::min<size_t>(n, UsableThreads(threads))));
  OnThreads(used, [&](int) {
    for (size_t k = next++; k < n; k = next++) {
      if (stop != nullptr && stop->load(std::memory_order_relaxed)) return;
      fn(k);
    }
  });
}

WorkerPool::WorkerPool(int threads) {
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { Work(t); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  start_.notify_all();
  for (auto& w : workers_) w.join();
}

void WorkerPool::Chunk(int index) const {
  const auto t = static_cast<size_t>(threads());
  const size_t begin = n_ * static_cast<size_t>(index) / t;
  const size_t end = n_ * static_cast<size_t>(index + 1) / t;
  for (size_t k = begin; k < end; ++k) (*fn_)(k);
}

void WorkerPool::Work(int index) {
  constexpr int kSpins = 20000;  // about 50-100 microseconds of polling before sleeping
  std::uint64_t seen = 0;
  while (true) {
    std::uint64_t g = generation_.load(std::memory_order_acquire);
    for (int s = 0; g == seen && s < kSpins && !quit_.load(std::memory_order_relaxed); ++s) {
      g = generation_.load(std::memory_order_acquire);
    }
    if (g == seen) {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return quit_ || generation_.load() != seen; });
      g = generation_.load();
    }
    if (quit_) return;
    seen = g;
    Chunk(index);
    busy_.fetch_sub(1, std::memory_order_acq_rel);
  }
}

void WorkerPool::Run(size_t n, const std::function<void(size_t)>& fn) {
  fn_ = &fn;
  n_ = n;
  busy_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  start_.notify_all();
  Chunk(0);
  while (busy_.load(std::memory_order_acquire) != 0) std::this_thread::yield();
}

}  // namespace wallfollow
