// The macro cells of a volume alone (RenderOptions::block_size automatic):
// the 4-cell survey's table coarsened, and the edge that marches the
// volume's visible cells with the fewest walks for few more samples.
#pragma once

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "vismo/detail/block_table.hpp"
#include "vismo/field.hpp"

namespace vismo::detail {

/// How many times the grid cells of the 4-cell table's visible macro cells
/// a coarser table's may hold (volume_table).
inline constexpr double kVolumeCellGrowth = 1.3;

/// The most optical depth across a voxel, at the transfer function's
/// largest extinction, of a volume that takes coarser macro cells: denser
/// ones stop their rays within the first cells they meet, whose extra
/// samples in front of the visible values cost more than the walks saved.
inline constexpr double kMostCoarseCellDepth = 0.1;

/// Whether a volume of largest extinction `extinction` (per world length;
/// negative: none may) on voxels of `spacing` takes coarser macro cells.
inline bool takes_coarse_volume_cells(double extinction, const Vec3d& spacing) {
  const double voxel = std::max({spacing.x, spacing.y, spacing.z});
  return extinction >= 0.0 && extinction * voxel <= kMostCoarseCellDepth;
}

/// Whether values [lo, hi] meet one of the `visible` intervals (the values
/// the transfer function makes visible).
inline bool meets_visible(const std::vector<std::pair<float, float>>& visible, float lo, float hi) {
  for (const auto& [from, to] : visible)
    if (from <= hi && to >= lo) return true;
  return false;
}

/// `fine`'s table with macro cells `factor` times as long along each axis:
/// each takes the ranges of the fine cells it covers, so it holds what a
/// survey at that edge makes, bit for bit (neighbouring macro cells share
/// their face nodes either way).
BlockTable coarser_table(const BlockTable& fine, int factor);

/// How many of the grid cells (`nodes` - 1 per axis) lie in the macro cells
/// of `table` whose range meets one of the `visible` value intervals.
std::int64_t visible_cell_count(const BlockTable& table, const Dims3& nodes,
                                const std::vector<std::pair<float, float>>& visible);

/// The table of a volume alone: of `fine` (macro cells of 4) and its
/// coarsenings to 8 and 16, the coarsest whose visible macro cells hold at
/// most kVolumeCellGrowth times the grid cells of fine's. Larger macro cells
/// march more samples in empty space but walk fewer cells between runs,
/// which is what a volume's long runs at large steps spend most on
/// (docs/performance.md, "The macro cells of a volume").
std::shared_ptr<const BlockTable> volume_table(std::shared_ptr<const BlockTable> fine, const Dims3& nodes,
                                               const std::vector<std::pair<float, float>>& visible);

}  // namespace vismo::detail
