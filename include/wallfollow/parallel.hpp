#pragma once

#include <atomic>
#include <cstddef>
#include <functional>

namespace wallfollow {

// The one way wallfollow runs work on several threads.

// Runs fn(t) for t in [0, threads), the first on the calling thread, and joins them all.
void OnThreads(int threads, const std::function<void(int)>& fn);

// Runs fn(k) for every k in [0, n) over `threads` threads, handing out indices in order
// (dynamic scheduling). Stops handing out indices once *stop is set (stop may be nullptr).
void ParallelFor(size_t n, int threads, const std::function<void(size_t)>& fn,
                 const std::atomic<bool>* stop = nullptr);

}  // namespace wallfollow
