// Front-to-back order of disjoint boxes (the blocks of a Cartesian
// decomposition) as seen from a camera: exact, not a distance guess.
#pragma once

#include <cstddef>
#include <vector>

#include "vismo/camera.hpp"
#include "vismo/vec3.hpp"

namespace vismo {

/// -1 if box a may hide part of box b for this camera (so a must be drawn
/// first), +1 if b may hide part of a, 0 if neither can hide the other or no
/// face plane separates them (overlapping boxes). Boxes that touch on a face
/// are separated by that face's plane.
///
/// A ray runs monotonically along every axis, so it can meet a before b only
/// if the viewer is on a's side of every plane that separates them. Boxes
/// separated along two or three axes with the viewer on a's side of one and
/// b's side of another cannot hide each other: answering -1 or +1 for them
/// (as the first separating plane alone would) can contradict the order of
/// other pairs and make the sort cycle.
inline int box_order(const Box3& a, const Box3& b, const Camera& camera) {
  bool a_first = false, b_first = false;
  for (int axis = 0; axis < 3; ++axis) {
    // a lies below b along axis: the plane x_axis = a.hi separates them.
    int sign = 0;
    double plane = 0;
    if (a.hi[axis] <= b.lo[axis]) {
      sign = 1;
      plane = a.hi[axis];
    } else if (b.hi[axis] <= a.lo[axis]) {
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
    if (viewer == 0.0) continue;  // the eye lies in the plane: this plane decides nothing
    if ((viewer < 0.0) == (sign > 0)) {
      a_first = true;
    } else {
      b_first = true;
    }
  }
  if (a_first == b_first) return 0;  // no separating plane decides, or they disagree: no ray meets both
  return a_first ? -1 : 1;
}

/// Indices of `boxes` front to back. Uses a topological sort of the pairwise
/// separating-plane order, which is exact and acyclic for the blocks of any
/// Cartesian decomposition (a before b implies a is nearer the viewer along
/// every axis where they differ); unordered boxes keep their given order.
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

}  // namespace vismo
