// A ray's per-ray fields, declared once over a storage policy: the ray queue
// holds them in growable vectors, a RayBatch, the run searches and the row
// set-up in fixed, padded lane arrays. Every copy of rays between them goes
// through the one visiting list here, so no field can be left behind.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vismo/vec3.hpp"

namespace vismo::detail {

/// Widest SIMD register in floats that any backend uses (AVX-512: 16).
/// Lane arrays are padded to a multiple of it so kernels never need
/// remainder loops (lanes past the live ones hold harmless, in-bounds rays).
inline constexpr std::size_t kMaxSimdLanes = 16;

/// `lanes` rounded up to a multiple of kMaxSimdLanes.
constexpr std::size_t padded_lanes(std::size_t lanes) {
  return (lanes + kMaxSimdLanes - 1) / kMaxSimdLanes * kMaxSimdLanes;
}

/// Storage of a field as `kLanes` lanes in one cache-line-aligned array.
template <std::size_t Lanes>
struct LaneArrays {
  static constexpr std::size_t kLanes = Lanes;
  template <class T>
  using Array = T[kLanes];
  static constexpr std::size_t kAlignment = 64;
};

/// Storage of a field as a vector (the ray queue, whose length varies).
struct VectorArrays {
  template <class T>
  using Array = std::vector<T>;
  static constexpr std::size_t kAlignment = alignof(std::vector<float>);
};

/// The segment of a ray inside one block, in the block's index space:
/// every structure of rays has it (the row set-up computes it, the run
/// searches walk it, the queue and the batch march it).
template <class Storage>
struct RaySegment {
  using FieldStorage = Storage;
  template <class T>
  using Array = typename Storage::template Array<T>;
  alignas(Storage::kAlignment) Array<float> ox;  ///< entry point, index space
  alignas(Storage::kAlignment) Array<float> oy;
  alignas(Storage::kAlignment) Array<float> oz;
  alignas(Storage::kAlignment) Array<float> dx;  ///< index-space displacement per unit world t
  alignas(Storage::kAlignment) Array<float> dy;
  alignas(Storage::kAlignment) Array<float> dz;
  alignas(Storage::kAlignment) Array<float> t_exit;  ///< world length of the ray inside the block

  /// Ray k's segment: it enters at `origin`, moves `direction` per unit
  /// world t, and leaves the block after `exit`.
  void set_segment(std::size_t k, Vec3f origin, Vec3f direction, float exit) {
    ox[k] = origin.x;
    oy[k] = origin.y;
    oz[k] = origin.z;
    dx[k] = direction.x;
    dy[k] = direction.y;
    dz[k] = direction.z;
    t_exit[k] = exit;
  }
};

/// A queued ray as the batch takes it: its segment, its pixel, the end of
/// the run of active macro cells it marches first and its step. (The run's
/// start decides the batch's marching state and stays in the queue.)
template <class Storage>
struct QueuedRayFields : RaySegment<Storage> {
  template <class T>
  using Array = typename Storage::template Array<T>;
  alignas(Storage::kAlignment) Array<std::int32_t> pixel;  ///< image pixel index
  alignas(Storage::kAlignment) Array<float> t_end;   ///< end of the run of active cells being marched
  alignas(Storage::kAlignment) Array<float> dt;      ///< world step = step in voxels / |d|
  alignas(Storage::kAlignment) Array<float> t_base;  ///< world distance from the eye to the entry
  /// Where samples and hit corrections stop: t_exit, or in a lattice march
  /// (global_frame.hpp) the ray's exit from the global domain.
  alignas(Storage::kAlignment) Array<float> t_stop;
};

/// Calls visit(field of rays...) for each RaySegment field, the same field
/// of every argument at once (one argument: a visit; two: a copy from one
/// storage to another).
template <class Visit, class... Rays>
void for_each_segment_field(Visit&& visit, Rays&... rays) {
  visit(rays.ox...);
  visit(rays.oy...);
  visit(rays.oz...);
  visit(rays.dx...);
  visit(rays.dy...);
  visit(rays.dz...);
  visit(rays.t_exit...);
}

/// for_each_segment_field, then the rest of QueuedRayFields.
template <class Visit, class... Rays>
void for_each_queued_field(Visit&& visit, Rays&... rays) {
  for_each_segment_field(visit, rays...);
  visit(rays.pixel...);
  visit(rays.t_end...);
  visit(rays.dt...);
  visit(rays.t_base...);
  visit(rays.t_stop...);
}

}  // namespace vismo::detail
