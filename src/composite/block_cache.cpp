// The block cache behind detail::CachedAllocator: a best-fit list of freed
// blocks, in huge pages when the kernel grants them.
#include "vismo/detail/block_cache.hpp"

#include <cstdlib>
#include <mutex>
#include <unordered_map>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vismo::detail {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kSmallPage = std::size_t{4} << 10;

// Under AddressSanitizer nothing is kept, so that a use after free inside a
// recycled block is still caught.
#if defined(__SANITIZE_ADDRESS__)
constexpr std::size_t kCacheLimit = 0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr std::size_t kCacheLimit = 0;
#else
constexpr std::size_t kCacheLimit = BlockCache::kMaxCachedBytes;
#endif
#else
constexpr std::size_t kCacheLimit = BlockCache::kMaxCachedBytes;
#endif

struct Cache {
  std::mutex mutex;
  std::unordered_map<void*, std::size_t> size_of;  // every live or cached block
  std::vector<std::pair<void*, std::size_t>> free;  // cached, oldest first
  std::size_t free_bytes = 0;

  ~Cache() {
    for (auto& [p, bytes] : free) std::free(p);
  }
};

Cache& cache() {
  static Cache c;
  return c;
}

}  // namespace

void* BlockCache::take(std::size_t bytes) {
  Cache& c = cache();
  // Huge pages for image-sized blocks only: a smaller one (the survey's
  // tables and marks, a few hundred KB) in a huge page would hold 2 MiB of
  // memory for what it uses.
  const std::size_t granule = bytes >= kHugePage ? kHugePage : kSmallPage;
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    std::size_t best = c.free.size();
    for (std::size_t i = 0; i < c.free.size(); ++i) {
      const std::size_t s = c.free[i].second;
      if (s >= bytes && s <= 2 * bytes + granule && (best == c.free.size() || s < c.free[best].second)) best = i;
    }
    if (best != c.free.size()) {
      void* p = c.free[best].first;
      c.free_bytes -= c.free[best].second;
      c.free.erase(c.free.begin() + static_cast<std::ptrdiff_t>(best));
      return p;
    }
  }
  const std::size_t rounded = (bytes + granule - 1) / granule * granule;
  void* p = std::aligned_alloc(granule, rounded);
  if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (granule == kHugePage) madvise(p, rounded, MADV_HUGEPAGE);  // advice only
#endif
  std::lock_guard<std::mutex> lock(c.mutex);
  c.size_of[p] = rounded;
  return p;
}

void BlockCache::give(void* block) noexcept {
  if (block == nullptr) return;
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  const auto it = c.size_of.find(block);
  if (it == c.size_of.end()) return;  // not ours: cannot happen through CachedAllocator
  const std::size_t bytes = it->second;
  c.free.emplace_back(block, bytes);
  c.free_bytes += bytes;
  // Over the cap: release the oldest blocks.
  while (c.free_bytes > kCacheLimit && !c.free.empty()) {
    auto [p, s] = c.free.front();
    c.free.erase(c.free.begin());
    c.free_bytes -= s;
    c.size_of.erase(p);
    std::free(p);
  }
}

void BlockCache::release() noexcept {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  for (auto& [p, bytes] : c.free) {
    c.size_of.erase(p);
    std::free(p);
  }
  c.free.clear();
  c.free_bytes = 0;
}

std::size_t BlockCache::cached_bytes() noexcept {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  return c.free_bytes;
}

}  // namespace vismo::detail
