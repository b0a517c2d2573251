// Whether two blocks' boxes share cells (touching faces do not), and how
// error messages print a box.
#pragma once

#include <string>

#include "vismo/detail/visibility.hpp"

namespace vismo::detail {

/// Touching (up to rounding, as visibility_order sees it) is not overlapping.
inline bool boxes_overlap(const Box3& a, const Box3& b) {
  for (int axis = 0; axis < 3; ++axis)
    if (ends_before(a, b, axis) || ends_before(b, a, axis)) return false;
  return true;
}

inline std::string box_string(const Box3& b) {
  return "[" + std::to_string(b.lo.x) + ", " + std::to_string(b.hi.x) + "] x [" + std::to_string(b.lo.y) + ", " +
         std::to_string(b.hi.y) + "] x [" + std::to_string(b.lo.z) + ", " + std::to_string(b.hi.z) + "]";
}

}  // namespace vismo::detail
