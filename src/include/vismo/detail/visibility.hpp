// Front-to-back order of disjoint boxes (the blocks of a Cartesian
// decomposition) as seen from a camera: exact, not a distance guess.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "vismo/camera.hpp"
#include "vismo/vec3.hpp"

namespace vismo::detail {

/// -1 if box a is in front of box b for this camera, +1 if behind, 0 if
/// neither can occlude the other or no face plane separates them
/// (overlapping boxes). Boxes that touch on a face are separated by that
/// face's plane. A ray that meets b before a crosses every plane separating
/// them from b's side, so the eye lies on b's side of all of them; when the
/// separating planes disagree no ray meets both, and claiming an order
/// anyway could close a cycle with other pairs (diagonal neighbours of a
/// k-d or Cartesian decomposition).
/// Whether box a ends where box b begins along `axis`, or before. Neighbouring
/// blocks meet where origin + (n - 1) * spacing of one is the origin of the
/// next, which rounding can put a few ulps apart: an overlap below 1e-9 of
/// the boxes' extent (plus coordinate ulps) counts as touching.
inline bool ends_before(const Box3& a, const Box3& b, int axis) {
  const double extent = std::max(a.hi[axis] - a.lo[axis], b.hi[axis] - b.lo[axis]);
  const double tolerance = 1e-9 * extent + 1e-14 * std::max(std::fabs(a.hi[axis]), std::fabs(b.lo[axis]));
  return a.hi[axis] <= b.lo[axis] + tolerance;
}

inline int box_order(const Box3& a, const Box3& b, const Camera& camera) {
  int order = 0;
  for (int axis = 0; axis < 3; ++axis) {
    // a lies below b along axis: the plane x_axis = a.hi separates them.
    int sign = 0;
    double plane = 0;
    if (ends_before(a, b, axis)) {
      sign = 1;
      plane = a.hi[axis];
    } else if (ends_before(b, a, axis)) {
      sign = -1;
      plane = a.lo[axis];
    } else {
      continue;
    }
    // Which side of the plane the viewer is on decides the order.
    double viewer;
    if (camera.projection() == Projection::perspective) {
      viewer = camera.eye()[axis] - plane;
    } else {
      viewer = -camera.forward()[axis];
    }
    if (viewer == 0.0) continue;  // the eye lies in the plane: no ray crosses it from one box to the other
    const int here = (viewer < 0.0) == (sign > 0) ? -1 : 1;
    if (order != 0 && here != order) return 0;
    order = here;
  }
  return order;
}

/// Indices of `boxes` front to back. Uses a topological sort of the pairwise
/// separating-plane order, which is exact for the blocks of any Cartesian
/// decomposition; boxes no plane separates keep their given order.
inline std::vector<std::size_t> visibility_order(const std::vector<Box3>& boxes, const Camera& camera) {
  const std::size_t n = boxes.size();
  std::vector<std::vector<std::size_t>> behind(n);  // behind[i]: boxes that i occludes
  std::vector<std::size_t> in_front_count(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const int o = box_order(boxes[i], boxes[j], camera);
      if (o < 0) {
        behind[i].push_back(j);
        ++in_front_count[j];
      } else if (o > 0) {
        behind[j].push_back(i);
        ++in_front_count[i];
      }
    }
  }
  std::vector<std::size_t> order;
  order.reserve(n);
  std::vector<bool> placed(n, false);
  while (order.size() < n) {
    std::size_t pick = n;
    for (std::size_t i = 0; i < n; ++i) {
      if (!placed[i] && in_front_count[i] == 0) {
        pick = i;
        break;
      }
    }
    if (pick == n) {  // a cycle (not a Cartesian decomposition): take the first left
      for (std::size_t i = 0; i < n && pick == n; ++i)
        if (!placed[i]) pick = i;
    }
    placed[pick] = true;
    order.push_back(pick);
    for (std::size_t j : behind[pick])
      if (in_front_count[j] > 0) --in_front_count[j];
  }
  return order;
}

}  // namespace vismo::detail
