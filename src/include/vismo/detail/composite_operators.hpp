// The two ways to merge the layers of two ranks: nearest depth (opaque
// scenes, any order) and premultiplied "over" (translucent scenes, front first).
#pragma once

#include "vismo/detail/sparse_image.hpp"

namespace vismo::detail {

enum class CompositeOperator {
  /// Keeps the pixel with the smaller depth (the front one on a tie). Exact
  /// for opaque surfaces whatever the order of the ranks.
  depth,
  /// front + (1 - front.alpha) * back on premultiplied colour, depth of the
  /// front where it shows anything. Needs the ranks in visibility order.
  over,
};

/// Nearest of two pixels; `front` wins ties so that results do not depend
/// on floating-point noise between equal depths.
inline LayerPixel composite_depth(const LayerPixel& front, const LayerPixel& back) {
  return back.depth < front.depth ? back : front;
}

/// `front` over `back`: the same arithmetic as the renderer's blending of a
/// block's ray under the pixel (so two ranks reproduce one process bitwise).
inline LayerPixel composite_over(const LayerPixel& front, const LayerPixel& back) {
  const float keep = 1.0f - front.a;
  LayerPixel out;
  out.r = front.r + keep * back.r;
  out.g = front.g + keep * back.g;
  out.b = front.b + keep * back.b;
  out.a = front.a + keep * back.a;
  out.depth = is_active(front.a, front.depth) ? front.depth : back.depth;
  return out;
}

inline LayerPixel composite_pixel(const LayerPixel& front, const LayerPixel& back, CompositeOperator op) {
  return op == CompositeOperator::depth ? composite_depth(front, back) : composite_over(front, back);
}

/// Merges two sparse images of the same pixel range, `front` nearer the
/// eye. Costs O(runs + active pixels): inactive stretches are never visited
/// pixel by pixel. Throws InvalidArgument when the ranges differ.
SparseImage composite_sparse(const SparseImage& front, const SparseImage& back, CompositeOperator op);

}  // namespace vismo::detail
