// RayBatch<N>: N rays in structure-of-arrays layout, compacted as rays finish
// (the paper's "dynamic loop reconstruction", section 2.1.2 step 3).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "vismo/detail/ray_fields.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace vismo::detail {

/// Lane state flag: a finished ray is removed by the next compaction.
enum LaneState : std::int32_t { kLaneLive = 0, kLaneFinished = 1 };

/// Removes the finished lanes of any batch with `state`, `size`, kPadded
/// and for_each_field (RayBatch and batches extending it), keeping the
/// order of the others; returns how many were removed.
template <class Batch>
std::size_t remove_finished_lanes_of(Batch& b) {
  std::int32_t keep[Batch::kPadded];
  std::size_t kept = 0;
  for (std::size_t i = 0; i < b.size; ++i) {
    keep[kept] = static_cast<std::int32_t>(i);
    kept += b.state[i] == kLaneLive ? 1 : 0;
  }
  const std::size_t removed = b.size - kept;
  if (removed == 0) return 0;
  // keep[j] >= j and increases, so moving forward in place is safe.
  b.for_each_field([&](auto* field) {
    for (std::size_t j = 0; j < kept; ++j) field[j] = field[keep[j]];
  });
  b.size = kept;
  return removed;
}

/// A batch of up to `capacity` rays being marched through one block, in
/// storage for N: the queued rays' fields (QueuedRayFields) and their
/// marching state, per lane. Positions and directions are in the block's
/// index space (voxels); t is world distance from the ray's entry into the
/// block. Every loop over lanes runs to `size`, so a batch marches alike
/// in any storage that holds its capacity: the capacity is the batch size,
/// N only how large it may be (marcher.hpp: kBatchStorages).
template <std::size_t N>
struct RayBatch : QueuedRayFields<LaneArrays<padded_lanes(N)>> {
  static_assert(N >= 1, "a batch holds at least one ray");
  static constexpr std::size_t kPadded = padded_lanes(N);

  // --- marching state ---
  alignas(64) float t[kPadded];  ///< t of the latest sample
  alignas(64) float f[kPadded];  ///< field value at t
  /// A lattice march's index k of the latest sample, t = fl(k * dt)
  /// (global_frame.hpp); unused otherwise.
  alignas(64) float step_index[kPadded];
  alignas(64) std::int32_t state[kPadded];
  // --- what the ray has gathered: premultiplied colour, first hit ---
  alignas(64) float r[kPadded];
  alignas(64) float g[kPadded];
  alignas(64) float b[kPadded];
  alignas(64) float a[kPadded];
  alignas(64) float depth[kPadded];  ///< world distance eye -> first hit, +inf if none
  alignas(64) float nx[kPadded];     ///< world normal at the first hit
  alignas(64) float ny[kPadded];
  alignas(64) float nz[kPadded];

  // --- transient: written by a kernel step, read by the resolve that
  // follows it, dead afterwards; compaction does not move them ---
  alignas(64) float t_prev[kPadded];           ///< t of the sample before t
  alignas(64) float f_prev[kPadded];           ///< field value at t_prev
  alignas(64) std::int32_t event_lane[kPadded];  ///< lanes flagged by the step, ascending
  std::size_t event_count = 0;

  std::size_t size = 0;  ///< live lanes are [0, size)
  /// Lanes refill fills, in [1, N]; set while the batch is empty.
  std::size_t capacity = N;

  RayBatch() { clear(); }

  /// Zeroes every lane, padding included, so that any lane is a valid ray.
  void clear() {
    for_each_field([](auto* field) { std::fill(field, field + kPadded, 0); });
    std::fill(depth, depth + kPadded, std::numeric_limits<float>::infinity());
    std::fill(t_prev, t_prev + kPadded, 0.0f);
    std::fill(f_prev, f_prev + kPadded, 0.0f);
    std::fill(event_lane, event_lane + kPadded, 0);
    event_count = 0;
    size = 0;
  }

  /// Calls visit(array) for every per-lane array that lives across steps:
  /// the queued ray's fields (for_each_queued_field), then the marching
  /// state. Compaction, copy and equality go through it, refill through
  /// the queued fields' list, so no field can be forgotten. (The transient
  /// arrays are rewritten every step.)
  template <class Visit>
  void for_each_field(Visit&& visit) {
    for_each_field_but_normals(visit);
    visit(nx); visit(ny); visit(nz);
  }
  /// for_each_field without the first hit's normal, for batches whose
  /// kernels never set it (SceneBatch: it stays as clear() left it).
  template <class Visit>
  void for_each_field_but_normals(Visit&& visit) {
    for_each_queued_field(visit, *this);
    visit(t); visit(f); visit(step_index); visit(state);
    visit(r); visit(g); visit(b); visit(a); visit(depth);
  }

  /// Removes the finished lanes, keeping the order of the others; returns
  /// how many were removed.
  std::size_t remove_finished() { return remove_finished_lanes_of(*this); }

  /// Fills lanes [size, capacity) with the next rays of the queue, starting
  /// at `next` (advanced past the rays taken); returns how many were added.
  std::size_t refill(const RayQueue& queue, std::size_t& next) {
    const std::size_t take = std::min(capacity - size, queue.size() - next);
    if (take == 0) return 0;
    const std::size_t s = size, q = next;
    for_each_queued_field([&](const auto& from, auto* to) { std::copy_n(from.data() + q, take, to + s); }, queue,
                          *this);
    for (std::size_t i = s; i < s + take; ++i) {
      // The first step lands on the start of the first active run; a NaN
      // "previous value" makes every crossing test of that step false.
      t[i] = queue.t_start[q + (i - s)] - this->dt[i];
      // A lattice march's first sample is the last lattice point at or
      // before the run's start (queue.t_start >= 0, dt > 0).
      step_index[i] = std::floor(queue.t_start[q + (i - s)] / this->dt[i]) - 1.0f;
      f[i] = std::numeric_limits<float>::quiet_NaN();
      state[i] = kLaneLive;
      r[i] = g[i] = b[i] = a[i] = 0.0f;
      depth[i] = std::numeric_limits<float>::infinity();
      nx[i] = ny[i] = nz[i] = 0.0f;
    }
    size += take;
    next += take;
    return take;
  }

  /// remove_finished() then refill(): one dynamic loop reconstruction.
  std::size_t compact(const RayQueue& queue, std::size_t& next) {
    remove_finished();
    return refill(queue, next);
  }
};

}  // namespace vismo::detail
