// The index-space view of a block that kernels sample: corner pointers,
// int32 strides and the clamp range of cells.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <limits>

#include "vismo/error.hpp"
#include "vismo/field.hpp"

namespace vismo {

/// Kernel-side access to a field: node (i, j, k) is first[i*sx + j*sy + k*sz].
/// A sample at index-space point x uses cell floor(x) clamped to
/// [cell_lo, cell_hi] per axis, so every sample reads memory that exists
/// (ghost nodes widen the range; interior-only blocks clamp to [0, n-2]).
template <class T>
struct GridAccess {
  const T* corner[8] = {};  ///< first node + offset of each cell corner (x bit 0, y bit 1, z bit 2)
  std::int32_t sx = 0, sy = 0, sz = 0;
  float cell_lo[3] = {0, 0, 0};
  float cell_hi[3] = {0, 0, 0};
  float inv_spacing[3] = {1, 1, 1};  ///< index-space gradient -> world gradient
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
  const std::int64_t g = field.ghost();
  const std::int64_t reach = std::llabs(s.x) * (n.x + g) + std::llabs(s.y) * (n.y + g) +
                             std::llabs(s.z) * (n.z + g);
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
    a.cell_lo[axis] = static_cast<float>(-g);
    a.cell_hi[axis] = static_cast<float>(n[axis] - 2 + g);
    a.inv_spacing[axis] = static_cast<float>(1.0 / field.spacing()[axis]);
  }
  return a;
}

}  // namespace vismo
