// An allocator for compositing's image-sized buffers that keeps freed
// blocks for the next frame: faulting in fresh pages (often no faster with
// huge-page advice under memory pressure) can cost several times the
// compositing itself (docs/performance.md, "Memory").
#pragma once

#include <cstddef>
#include <new>

namespace vismo::detail {

/// Process-wide cache of large blocks (thread-safe). Blocks of at least
/// kMinBytes come from it; freed ones stay mapped, up to kMaxCachedBytes in
/// total, and are handed out again for requests they fit (at most twice as
/// large), so steady-state frames touch no fresh pages.
class BlockCache {
 public:
  /// glibc's first mmap threshold: larger requests than this get fresh
  /// pages from malloc, and at small macro cells the survey's per-cell
  /// tables and marks (a few hundred KB) faulted in on every frame.
  static constexpr std::size_t kMinBytes = std::size_t{128} << 10;
  static constexpr std::size_t kMaxCachedBytes = std::size_t{512} << 20;
  /// Throws std::bad_alloc.
  static void* take(std::size_t bytes);
  static void give(void* block) noexcept;
  /// Bytes held for reuse right now.
  static std::size_t cached_bytes() noexcept;
  /// Frees every block held for reuse (blocks in use stay valid).
  static void release() noexcept;
};

template <class T>
struct CachedAllocator {
  using value_type = T;

  CachedAllocator() = default;
  template <class U>
  CachedAllocator(const CachedAllocator<U>&) {}  // NOLINT(google-explicit-constructor)

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < BlockCache::kMinBytes) return static_cast<T*>(::operator new(bytes));
    return static_cast<T*>(BlockCache::take(bytes));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < BlockCache::kMinBytes) ::operator delete(p);
    else BlockCache::give(p);
  }

  template <class U>
  bool operator==(const CachedAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const CachedAllocator<U>&) const {
    return false;
  }
};

/// CachedAllocator whose containers default-initialise their elements:
/// resize() leaves floats as they are, for buffers that their owner fills
/// itself (in parallel, where one thread filling 40 MB would be slow).
template <class T>
struct UninitializedCachedAllocator : CachedAllocator<T> {
  UninitializedCachedAllocator() = default;
  template <class U>
  UninitializedCachedAllocator(const UninitializedCachedAllocator<U>&) {}  // NOLINT(google-explicit-constructor)
  template <class U>
  struct rebind {
    using other = UninitializedCachedAllocator<U>;
  };
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(static_cast<Args&&>(args)...);
  }
};

}  // namespace vismo::detail
