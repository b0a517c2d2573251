// The lattice march of placed blocks: every block of a decomposition (and
// the assembled grid, given a placement covering it) samples a ray at the
// same points with the same float operations, so that their images are
// those of the assembled grid bit for bit.
//
// A ray's frame is global: its origin O is its entry into the global domain
// (from the GridPlacement) in global grid units, t the world distance from
// there, d its direction in grid units. A sample at t is fma(t, d, O) minus
// the block's integer node offset (GridAccess::node_offset), exact at every
// point a block samples, so its trilinear weights are the assembled grid's.
// Samples sit on the lattice t_k = fl(k * dt) (a product, not a running sum,
// so every block reaches the same t_k from wherever it starts); runs of
// active macro cells are rounded out to lattice points, so a crossing is
// bracketed by the same two samples in every block that marches its step,
// and the step that straddles a block face is marched whole. A hit is
// recorded only by the block whose half-open region (its box, infinite at
// the domain's faces) holds the hit's point, decided on that float point,
// so every block decides alike. Samples reach one step beyond the block's
// box: bitwise images need step <= 1 voxel, one low ghost layer and two
// high ones (the second also gives the gap cell central normals).
// Scenes of the mixed-scene marcher (volumes, translucent slices, several
// fields) go segment by segment instead: kernels/volume.hpp, scene_step.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "vismo/detail/block_table.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "vismo/field.hpp"

namespace vismo::detail {

/// How a placed block marches in its global frame, and which block keeps
/// what a ray meets there.
enum class GlobalMarch {
  /// The exact mode's cell walk (no lattice) through the block's own
  /// cells, which finds each hit in one block only.
  cell_walk,
  /// Isosurfaces on the lattice: a straddling step's hit is found by every
  /// block that marches it, and kept by the one whose half-open region
  /// holds its point (GridAccess::lattice).
  hits_by_point,
  /// Mixed scenes on the lattice: a segment, and what it meets, is kept by
  /// the segment's owner (kernels/volume.hpp, scene_step), not by the hit's
  /// point.
  segments_by_owner,
};

/// The global frame of a placed block: its world domain box (the global
/// grid's: node 0 to the last node, or on a periodic axis to the wrap copy
/// of node 0) and its node offset, into `frame`; the same offset and its
/// half-open region into `grid`, as `march` says.
template <class T>
void enter_global_frame(const FieldView<T>& field, GlobalMarch march, BlockFrame& frame, GridAccess<T>& grid) {
  const GridPlacement& p = *field.placement();
  const Dims3 n = field.dims();
  frame.lattice = true;
  frame.lattice_steps = march != GlobalMarch::cell_walk;
  const float infinity = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double h = field.spacing()[a];
    const double lo = field.origin()[a] - static_cast<double>(p.offset[a]) * h;
    const std::int64_t last = p.global[a] - 1 + (p.periodic[a] ? 1 : 0);
    frame.domain.lo[a] = lo;
    frame.domain.hi[a] = lo + static_cast<double>(last) * h;
    frame.node_offset[a] = static_cast<double>(p.offset[a]);
    const float offset = static_cast<float>(p.offset[a]);
    grid.node_offset[a] = offset;
    grid.own_lo[a] = p.offset[a] == 0 ? -infinity : offset;
    grid.own_hi[a] = p.offset[a] + n[a] - 1 >= last ? infinity : offset + static_cast<float>(n[a] - 1);
  }
  grid.lattice = march == GlobalMarch::hits_by_point;
}

/// The traversal's side of enter_global_frame: `active` takes the rays'
/// global origins and steps on the lattice as `frame` says.
inline void enter_global_frame(const BlockFrame& frame, ActiveGrid& active) {
  for (int a = 0; a < 3; ++a) active.node_offset[a] = static_cast<float>(frame.node_offset[a]);
  active.lattice = frame.lattice_steps;
}

}  // namespace vismo::detail
