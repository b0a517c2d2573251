// The macro cells of a volume alone (volume_cells.hpp).
#include "volume_cells.hpp"

#include <algorithm>
#include <limits>

namespace vismo::detail {

BlockTable coarser_table(const BlockTable& fine, int factor) {
  BlockTable coarse;
  coarse.block_size = fine.block_size * factor;
  for (int a = 0; a < 3; ++a) coarse.cells[a] = (fine.cells[a] - 1) / factor + 1;
  const std::size_t count = static_cast<std::size_t>(coarse.cells[0]) * static_cast<std::size_t>(coarse.cells[1]) *
                            static_cast<std::size_t>(coarse.cells[2]);
  coarse.min.assign(count, std::numeric_limits<float>::infinity());
  coarse.max.assign(count, -std::numeric_limits<float>::infinity());
  for (int c = 0; c < fine.cells[2]; ++c)
    for (int b = 0; b < fine.cells[1]; ++b)
      for (int a = 0; a < fine.cells[0]; ++a) {
        const std::size_t from = fine.index(a, b, c), to = coarse.index(a / factor, b / factor, c / factor);
        coarse.min[to] = std::min(coarse.min[to], fine.min[from]);
        coarse.max[to] = std::max(coarse.max[to], fine.max[from]);
      }
  return coarse;
}

std::int64_t visible_cell_count(const BlockTable& table, const Dims3& nodes,
                                const std::vector<std::pair<float, float>>& visible) {
  const std::int64_t B = table.block_size;
  const auto span = [&](int axis, int m) {
    return std::max<std::int64_t>(0, std::min<std::int64_t>(B, nodes[axis] - 1 - m * B));
  };
  std::int64_t cells = 0;
  for (int c = 0; c < table.cells[2]; ++c)
    for (int b = 0; b < table.cells[1]; ++b)
      for (int a = 0; a < table.cells[0]; ++a) {
        const std::size_t m = table.index(a, b, c);
        if (meets_visible(visible, table.min[m], table.max[m])) cells += span(0, a) * span(1, b) * span(2, c);
      }
  return cells;
}

std::shared_ptr<const BlockTable> volume_table(std::shared_ptr<const BlockTable> fine, const Dims3& nodes,
                                               const std::vector<std::pair<float, float>>& visible) {
  const std::int64_t base = visible_cell_count(*fine, nodes, visible);
  std::shared_ptr<const BlockTable> chosen = std::move(fine);
  for (int coarsenings = 0; coarsenings < 2; ++coarsenings) {  // to 8, then 16
    BlockTable next = coarser_table(*chosen, 2);
    const std::int64_t cells = visible_cell_count(next, nodes, visible);
    if (static_cast<double>(cells) > kVolumeCellGrowth * static_cast<double>(base)) break;
    chosen = std::make_shared<const BlockTable>(std::move(next));
  }
  return chosen;
}

}  // namespace vismo::detail
