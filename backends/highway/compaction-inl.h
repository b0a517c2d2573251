// Dynamic loop reconstruction (the paper's section 2.1.2 step 3) with
// Highway's compress-store: per field, the live lanes of each vector move
// forward with one CompressBlendedStore (re-included per target).
#if defined(VISMO_BACKENDS_HIGHWAY_COMPACTION_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef VISMO_BACKENDS_HIGHWAY_COMPACTION_INL_H_
#undef VISMO_BACKENDS_HIGHWAY_COMPACTION_INL_H_
#else
#define VISMO_BACKENDS_HIGHWAY_COMPACTION_INL_H_
#endif

#include <cstddef>
#include <cstdint>

#include "hwy/highway.h"
#include "vismo/detail/ray_batch.hpp"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

/// Moves the lanes of `field` that `live` keeps, vectors [first, end), to
/// lane `to` on (in place: the destination never passes the source).
template <class T, class DI>
HWY_INLINE void compress_field(DI di, T* field, const hn::Mask<DI>* live, std::size_t first, std::size_t end,
                               std::size_t to) {
  const hn::Rebind<T, DI> d;
  constexpr std::size_t kLanes = hn::MaxLanes(di);
  for (std::size_t v = first; v < end; ++v) {
    // Blended: lanes past the kept ones stay as they were, so the store
    // never writes past `to + count` (CompressStore may).
    to += hn::CompressBlendedStore(hn::LoadU(d, field + v * kLanes), hn::RebindMask(d, live[v]), d, field + to);
  }
}

/// RayBatch::remove_finished() over whole vectors: same result for lanes
/// [0, size), order kept; lanes past the new size keep stale rays, which
/// the batch's padding contract allows. Returns how many were removed.
/// Batch: RayBatch<N> or a batch extending it (SceneBatch<N>), whose
/// for_each_field lists its own arrays too.
template <class Batch>
HWY_INLINE std::size_t remove_finished_lanes(Batch& b) {
  const hn::ScalableTag<std::int32_t> di;
  constexpr std::size_t kLanes = hn::MaxLanes(di);
  constexpr std::size_t kVectors = Batch::kPadded / kLanes;
  const std::size_t size = b.size;
  const std::size_t vectors = (size + kLanes - 1) / kLanes;

  // The masks first: `state` is itself one of the fields being moved.
  hn::Mask<decltype(di)> live[kVectors];
  std::size_t first_moved = vectors;  // vectors before it stay where they are
  std::size_t kept_before = 0;        // live lanes before first_moved
  std::size_t kept = 0;
  for (std::size_t v = 0; v < vectors; ++v) {
    const std::size_t i = v * kLanes;
    live[v] = hn::And(hn::Eq(hn::LoadU(di, b.state + i), hn::Set(di, ::vismo::detail::kLaneLive)),
                      hn::FirstN(di, size - i));
    const std::size_t count = hn::CountTrue(di, live[v]);
    if (first_moved == vectors && count < kLanes) {
      first_moved = v;
      kept_before = kept;
    }
    kept += count;
  }
  if (kept == size) return 0;
  b.for_each_field([&](auto* field) { compress_field(di, field, live, first_moved, vectors, kept_before); });
  b.size = kept;
  return size - kept;
}

}  // namespace HWY_NAMESPACE
}  // namespace vismo::detail
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
