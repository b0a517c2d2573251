// Opaque slices without marching: each camera ray is intersected with every
// opaque slice plane in set-up (double precision), the nearest point inside
// the data domain wins, and the block owning it samples the slice's field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "backends.hpp"
#include "vismo/detail/frame_band.hpp"
#include "vismo/camera.hpp"
#include "vismo/detail/block_cache.hpp"
#include "vismo/field_set.hpp"
#include "vismo/image.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

/// The data domain slices exist in: the world boxes of every block of every
/// rank, in an order all ranks agree on (rank order, then block order).
/// This rank's blocks are boxes[first_local + i] for its block i.
struct SliceDomain {
  std::vector<Box3> boxes;
  std::size_t first_local = 0;
};

/// The domain of one process: its blocks in block order.
SliceDomain local_slice_domain(const std::vector<FieldSet>& blocks);

/// Per slice: the minimum and maximum of its field over interior nodes of
/// `blocks` (lo = +inf, hi = -inf when there are none), or its own range when
/// it has one, so no field is read for it. Throws InvalidArgument naming the
/// field and node for a non-finite value, or the key for an unknown field.
std::vector<ValueRange> slice_field_extrema(const Scene& scene, const std::vector<FieldSet>& blocks,
                                            int threads);

/// `scene` with every absent slice range set from `extrema` (as from
/// slice_field_extrema, merged over ranks). Throws InvalidArgument naming
/// the slice when its field had no values.
Scene with_slice_ranges(const Scene& scene, const std::vector<ValueRange>& extrema);

/// The opaque slices of one image on this rank.
class OpaqueSlices {
 public:
  /// Intersects the ray of every pixel of `band` with the opaque slices
  /// (opacity 1) of `scene`, whose ranges must be set (with_slice_ranges),
  /// and colours the points this rank's `blocks` own. `backend` samples the
  /// fields. When something marches (`marching`) it keeps clip_depth() and
  /// the colours for blend_under(); otherwise it writes them straight into
  /// the empty `image`, the band's layer.
  OpaqueSlices(const Scene& scene, const Camera& camera, const std::vector<FieldSet>& blocks,
               const SliceDomain& domain, const BackendOps& backend, int threads, bool marching,
               const FrameBand& band, Image& image);

  /// Per pixel of the band, row-major: world distance along the pixel's ray to the
  /// nearest opaque slice point inside the domain, +inf where there is none
  /// (rays march only up to it). Empty unless asked for, or when the scene
  /// has no opaque slice.
  const std::vector<float, CachedAllocator<float>>& clip_depth() const { return clip_; }

  /// Blends each owned slice point's colour (opaque) under its pixel of the
  /// band's layer `image` and
  /// sets the pixel's depth where it had no hit: after all blocks marched
  /// (nothing to do when nothing marched).
  void blend_under(Image& image, int threads) const;

  /// Pixels whose slice point this rank owns.
  std::uint64_t owned_pixels() const;

 private:
  struct Texel {
    std::int32_t pixel;
    float depth;
    float r, g, b;
  };
  std::vector<float, CachedAllocator<float>> clip_;
  // Per worker thread, while colours wait for the marching; reserved for
  // every pixel (huge pages: only the touched ones cost) so they never grow.
  std::vector<std::vector<Texel, CachedAllocator<Texel>>> texels_;
  std::vector<std::uint64_t> written_;  // per worker thread: pixels written straight into the image
};

}  // namespace vismo::detail
