// Whether two blocks' boxes share cells (touching faces do not), the box
// and the screen rectangle around two, and how error messages print a box.
#pragma once

#include <algorithm>
#include <string>

#include "vismo/detail/ray_queue.hpp"
#include "vismo/detail/visibility.hpp"

namespace vismo::detail {

/// Touching (up to rounding, as visibility_order sees it) is not overlapping.
inline bool boxes_overlap(const Box3& a, const Box3& b) {
  for (int axis = 0; axis < 3; ++axis)
    if (ends_before(a, b, axis) || ends_before(b, a, axis)) return false;
  return true;
}

/// The smallest box holding both.
inline Box3 union_box(const Box3& a, const Box3& b) {
  Box3 out = a;
  for (int axis = 0; axis < 3; ++axis) {
    out.lo[axis] = std::min(a.lo[axis], b.lo[axis]);
    out.hi[axis] = std::max(a.hi[axis], b.hi[axis]);
  }
  return out;
}

/// The smallest rectangle holding both (an empty one holds nothing).
inline PixelRect union_rect(PixelRect a, PixelRect b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

inline std::string box_string(const Box3& b) {
  return "[" + std::to_string(b.lo.x) + ", " + std::to_string(b.hi.x) + "] x [" + std::to_string(b.lo.y) + ", " +
         std::to_string(b.hi.y) + "] x [" + std::to_string(b.lo.z) + ", " + std::to_string(b.hi.z) + "]";
}

}  // namespace vismo::detail
