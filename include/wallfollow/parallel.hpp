#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace wallfollow {

// The one way wallfollow runs work on several threads.

// The threads worth starting for `requested`: at most twice the machine's hardware threads (at
// least 1 and 4), since more cannot run sooner and each may hold its own copy of the worlds. The
// trainers' results never depend on the thread count, so this only bounds time and memory.
int UsableThreads(int requested);

// Runs fn(t) for t in [0, threads), the first on the calling thread, and joins them all.
void OnThreads(int threads, const std::function<void(int)>& fn);

// Runs fn(k) for every k in [0, n) over `threads` threads, handing out indices in order
// (dynamic scheduling), on at most UsableThreads(threads). Stops handing out indices once *stop
// is set (stop may be nullptr).
void ParallelFor(size_t n, int threads, const std::function<void(size_t)>& fn,
                 const std::atomic<bool>* stop = nullptr);

// A fixed set of worker threads for many small parallel loops (a vectorised environment's steps):
// Run() splits [0, n) into one contiguous chunk per thread, the calling thread taking the first,
// without creating threads each time. Workers spin briefly before sleeping, so back-to-back
// calls do not pay a wake-up each. Not reentrant; one Run at a time.
class WorkerPool {
 public:
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Runs fn(k) for every k in [0, n) and returns when all are done.
  void Run(size_t n, const std::function<void(size_t)>& fn);
  int threads() const { return static_cast<int>(workers_.size()) + 1; }

 private:
  void Work(int index);
  void Chunk(int index) const;

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_;
  const std::function<void(size_t)>* fn_ = nullptr;
  size_t n_ = 0;
  std::atomic<int> busy_{0};
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<bool> quit_{false};
};

}  // namespace wallfollow
