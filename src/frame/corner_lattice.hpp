// The screen footprints of a block's macro cells from their shared corners:
// neighbouring cells share corners, so projecting each corner once (rather
// than the 8 of every cell) gives the same rectangles, bit for bit, for a
// quarter of the projections when the binned cells form a thin shell.
#pragma once

#include <cstdint>
#include <vector>

#include "vismo/camera.hpp"
#include "vismo/detail/block_cache.hpp"
#include "vismo/detail/block_table.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace vismo::detail {

/// The projected corners of one block's macro cells for one camera.
class CornerLattice {
 public:
  /// The corner coordinates of `table`'s macro cells in `frame`, each
  /// cell's box clamped to the block's box.
  CornerLattice(const BlockTable& table, const BlockFrame& frame);

  /// The world box of macro cell (a, b, c), clamped to the block's box.
  Box3 cell_box(int a, int b, int c) const;

  /// Projects the corners of the cells `marks` (one byte a macro cell, in
  /// BlockTable order) holds, a plane of corners at a time on `threads`.
  void project(const Camera& camera, int width, int height, const std::uint8_t* marks, int threads);

  /// screen_footprint of cell (a, b, c), whose corners project() projected.
  PixelRect footprint(const Camera& camera, int width, int height, int a, int b, int c) const;

 private:
  // The footprint edges of one corner (footprint_low_edge and high edge of
  // its pixel coordinates), or x0 at a sentinel.
  struct Edges {
    std::int32_t x0, y0, x1, y1;
  };
  static constexpr std::int32_t kBehind = -2;       // not in front of the eye: the whole image
  static constexpr std::int32_t kUnprojected = -3;  // not finite: the cell is projected alone

  std::size_t corner_index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * corners_[1] + static_cast<std::size_t>(j)) * corners_[0] +
           static_cast<std::size_t>(i);
  }

  int cells_[3];
  int corners_[3];
  // Per axis, macro cell a spans [lo_[a], hi_[a]] (clamped to the box); the
  // corner coordinates are lo_ and the last hi_. A cell is regular on an
  // axis when its hi is its neighbour's lo (clamping moved neither).
  std::vector<double> lo_[3], hi_[3];
  std::vector<std::uint8_t> regular_[3];
  std::vector<Edges, UninitializedCachedAllocator<Edges>> edges_;
};

}  // namespace vismo::detail
