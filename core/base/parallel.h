#pragma once
// Independent work items over the machine's threads: the calling thread works too, items are
// handed out in chunks from a shared counter, and the first exception any item throws is
// rethrown on the caller once every thread has stopped.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace mg {

/// Calls body(i) for every i in [0, n), each once, over `threads` threads (0: all the machine
/// has). Items must not depend on one another.
template <typename Body>
void parallel_for(std::size_t n, Body&& body, unsigned threads = 0, std::size_t chunk = 256) {
  unsigned t = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
  t = static_cast<unsigned>(std::min<std::size_t>(t, (n + chunk - 1) / std::max<std::size_t>(chunk, 1)));
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    try {
      for (std::size_t b; !stop && (b = next.fetch_add(chunk)) < n;)
        for (std::size_t i = b, e = std::min(n, b + chunk); i < e; ++i) body(i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < t; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace mg
