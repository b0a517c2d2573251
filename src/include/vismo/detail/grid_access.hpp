// The index-space view of a block that kernels sample: corner pointers,
// int32 strides and the clamp range of cells.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include "vismo/error.hpp"
#include "vismo/field.hpp"

namespace vismo::detail {

/// Kernel-side access to a field: node (i, j, k) is first[i*sx + j*sy + k*sz].
/// A sample at index-space point x uses cell floor(x) clamped to
/// [cell_lo, cell_hi] per axis, so every sample reads memory that exists
/// (ghost nodes beyond the rendered ones widen the range, each side by its
/// own width; blocks without ghosts clamp to [0, n-2]).
template <class T>
struct GridAccess {
  const T* corner[8] = {};  ///< first node + offset of each cell corner (x bit 0, y bit 1, z bit 2)
  std::int32_t sx = 0, sy = 0, sz = 0;
  float cell_lo[3] = {0, 0, 0};
  float cell_hi[3] = {0, 0, 0};
  float inv_spacing[3] = {1, 1, 1};  ///< index-space gradient -> world gradient
  /// inv_spacing times the power of two that brings its largest component
  /// into [0.5, 1): index-space gradient -> a world gradient's direction.
  /// Normals take it so that differences near float's maximum over spacing
  /// down to 1e-20 cannot overflow (FE_OVERFLOW in a host that traps it);
  /// a power of two changes no bit of the direction.
  float normal_scale[3] = {1, 1, 1};
  /// The power of two that brings the largest inv_spacing into [0.5, 1):
  /// a ray's direction in index units per world unit times it has a square
  /// that stays in float at spacing down to 1e-20 (kernels::index_length).
  float direction_scale = 1;
};


/// Throws InvalidArgument naming the field when it has no data (a
/// default-constructed view) or its offsets do not fit the int32 indices
/// that SIMD gathers take (blocks above ~2^31 elements).
template <class T>
GridAccess<T> make_grid_access(const FieldView<T>& field) {
  if (field.first_node() == nullptr)
    throw InvalidArgument("field '" + field.name() + "' has no data (a default-constructed view)");
  const Dims3 n = field.dims();
  const Strides3 s = field.strides();
  std::int64_t reach = 0;
  for (int axis = 0; axis < 3; ++axis)
    reach += std::llabs(s[axis]) * (n[axis] + std::max(field.ghost_below(axis), field.ghost_above(axis)));
  if (reach > std::numeric_limits<std::int32_t>::max())
    throw InvalidArgument("field '" + field.name() +
                          "' is too large for one block (int32 offsets); split it into blocks");
  GridAccess<T> a;
  a.sx = static_cast<std::int32_t>(s.x);
  a.sy = static_cast<std::int32_t>(s.y);
  a.sz = static_cast<std::int32_t>(s.z);
  for (int c = 0; c < 8; ++c)
    a.corner[c] = field.first_node() + ((c & 1) ? s.x : 0) + ((c & 2) ? s.y : 0) + ((c & 4) ? s.z : 0);
  for (int axis = 0; axis < 3; ++axis) {
    a.cell_lo[axis] = static_cast<float>(-field.ghost_below(axis));
    a.cell_hi[axis] = static_cast<float>(n[axis] - 2 + field.ghost_above(axis));
    a.inv_spacing[axis] = static_cast<float>(1.0 / field.spacing()[axis]);
  }
  const double largest = std::max({1.0 / field.spacing().x, 1.0 / field.spacing().y, 1.0 / field.spacing().z});
  for (int axis = 0; axis < 3; ++axis)
    a.normal_scale[axis] = static_cast<float>(std::ldexp(1.0 / field.spacing()[axis], -(std::ilogb(largest) + 1)));
  a.direction_scale = static_cast<float>(std::ldexp(1.0, -(std::ilogb(largest) + 1)));
  return a;
}

}  // namespace vismo::detail
