// Counting the cores this process may run on.
#include "thread_count.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#if defined(__linux__)
#include <sched.h>
#endif

namespace vismo::detail {

int resolve_thread_count(int requested) {
  if (requested > 0) return requested;
#if defined(__linux__)
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
#endif
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? static_cast<int>(n) : 1;
}

void run_workers(int threads, const std::function<void(int)>& work) {
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto guarded = [&](int index) {
    try {
      work(index);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  try {
    for (int t = 1; t < threads; ++t) pool.emplace_back(guarded, t);
  } catch (const std::system_error&) {
    // A process or cgroup thread limit: the started threads share the work.
  }
  guarded(0);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

void run_in_bands(int threads, std::size_t count, std::size_t band,
                  const std::function<void(std::size_t begin, std::size_t end)>& work) {
  const std::size_t bands = (count + band - 1) / band;
  std::atomic<std::size_t> next{0};
  const int workers = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), bands));
  run_workers(std::max(1, workers), [&](int) {
    for (std::size_t b = next++; b < bands; b = next++) work(b * band, std::min(count, (b + 1) * band));
  });
}

}  // namespace vismo::detail
