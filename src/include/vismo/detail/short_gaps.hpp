// The short gaps between a scene's active macro cells that its rays would
// rather march through than search across. A ray that leaves a run of
// active cells pays for a search of the macro grid and a restart on the
// next run (docs/performance.md, "Where the time goes": about 40 ns of CPU
// and a zero-length sample each), where crossing a cell or two of empty
// field with adaptive leaps takes two or three samples. Nested features
// leave such gaps along every ray through them: a translucent isosurface
// around a glowing core (the mixed scene) is a shell of cells holding the
// level, a cell or two of field between it and the volume's visible
// values, then the volume's cells.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vismo/detail/block_table.hpp"

namespace vismo::detail {

/// The widest gap, in macro cells along an axis, that short_gap_cells fills.
/// (Three filled nothing more on `--mixed` K = 1 and 4, nor four at K = 4;
/// wider gaps without the value test cost more samples than they saved
/// searches: docs/performance.md.)
inline constexpr int kWidestShortGap = 2;

/// The inactive macro cells of `active` (one mark per cell of `table`)
/// that lie in a gap of at most kWidestShortGap cells between two active
/// cells along an axis line of the grid, where every cell of the gap holds
/// values between those of the gap's two ends (the lowest and the highest
/// of their ranges in `table`): the field passes from one feature to the
/// next there. Gaps outside everything (between two separate spheres, with
/// values beyond both ends') stay empty, since rays through them would
/// march cells that do not join runs of theirs. Each cell once, in
/// ascending order. Marking them active is always safe for the kernels
/// (they march every active cell, and the slope bounds are read over the
/// marks that include them); it is a trade of samples for searches.
template <class Marks>
std::vector<std::size_t> short_gap_cells(const BlockTable& table, const Marks& active) {
  const std::ptrdiff_t stride[3] = {1, table.cells[0], static_cast<std::ptrdiff_t>(table.cells[0]) * table.cells[1]};
  std::vector<std::uint8_t> fill(table.size(), 0);
  const auto at = [&](std::ptrdiff_t base, int a, int k) { return static_cast<std::size_t>(base + k * stride[a]); };
  // The gap (from, to) of line `base` along axis a, between active cells
  // from - 1 and to.
  const auto fill_between = [&](std::ptrdiff_t base, int a, int from, int to) {
    const std::size_t before = at(base, a, from - 1), after = at(base, a, to);
    const float lo = std::min(table.min[before], table.min[after]);
    const float hi = std::max(table.max[before], table.max[after]);
    for (int k = from; k < to; ++k)
      if (!(table.min[at(base, a, k)] >= lo && table.max[at(base, a, k)] <= hi)) return;
    for (int k = from; k < to; ++k) fill[at(base, a, k)] = 1;
  };
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int j = 0; j < table.cells[v]; ++j)
      for (int i = 0; i < table.cells[u]; ++i) {
        const std::ptrdiff_t base = i * stride[u] + j * stride[v];
        int last = -1;  // the line's latest active cell
        for (int k = 0; k < table.cells[a]; ++k) {
          if (active[at(base, a, k)] == 0) continue;
          if (last >= 0 && k - last - 1 >= 1 && k - last - 1 <= kWidestShortGap) fill_between(base, a, last + 1, k);
          last = k;
        }
      }
  }
  std::vector<std::size_t> cells;
  for (std::size_t m = 0; m < fill.size(); ++m)
    if (fill[m] != 0) cells.push_back(m);
  return cells;
}

}  // namespace vismo::detail
