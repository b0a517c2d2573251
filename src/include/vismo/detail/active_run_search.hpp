// next_active_run for many rays at once. The traversal of the macro grid is
// the costliest scalar code of a render with many small features (a
// quarter of the profile of 128 spheres): branchy, it mispredicts on every
// cell. Batched, a backend runs it over SIMD lanes instead.
#pragma once

#include <cstddef>
#include <cstdint>

#include "vismo/detail/block_table.hpp"
#include "vismo/detail/ray_fields.hpp"
#include "vismo/vec3.hpp"
#include "vismo/walk_counters.hpp"

namespace vismo::detail {

/// Up to kMax rays of one batched search, structure of arrays padded so
/// that SIMD implementations need no remainder loop. Inputs and outputs
/// as next_active_run's: the ray's segment (in; t_exit: where the search
/// ends) searched from t_from on.
struct RunQueries : RaySegment<LaneArrays<64 + kMaxSimdLanes>> {
  static constexpr std::size_t kPadded = FieldStorage::kLanes;
  static constexpr std::size_t kMax = kPadded - kMaxSimdLanes;
  alignas(64) float t_from[kPadded];                        ///< in: where the search starts
  alignas(64) float t_start[kPadded];                       ///< out: the run found (where found)
  alignas(64) float t_end[kPadded];
  alignas(64) std::int32_t found[kPadded];  ///< out: 1 where a run was found, else 0
  WalkCounters walk;                        ///< out: added to by every search

  /// Query k: the ray o + t d searched over [t_from, t_exit].
  void set(std::size_t k, Vec3f o, Vec3f d, float from, float exit) {
    set_segment(k, o, d, exit);
    t_from[k] = from;
  }
};

/// The reference ActiveRunSearch: next_active_run for queries [0, count).
inline void next_active_runs(const ActiveGrid& grid, std::size_t count, RunQueries& q) {
  for (std::size_t k = 0; k < count; ++k)
    q.found[k] = next_active_run(grid, {q.ox[k], q.oy[k], q.oz[k]}, {q.dx[k], q.dy[k], q.dz[k]}, q.t_from[k],
                                 q.t_exit[k], q.t_start[k], q.t_end[k])
                     ? 1
                     : 0;
}

/// Queries [0, count) through the grid's own search where it has one, else
/// the reference: the results are the same either way.
inline void find_active_runs(const ActiveGrid& grid, std::size_t count, RunQueries& q) {
  if (count == 0) return;
  q.walk.queries += count;
  if (grid.search_runs != nullptr && grid.skip_words != nullptr)
    grid.search_runs(grid, count, q);
  else
    next_active_runs(grid, count, q);
}

}  // namespace vismo::detail
