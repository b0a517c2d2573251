// Counting the cores this process may run on.
#include "thread_count.hpp"

#include <thread>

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

}  // namespace vismo::detail
