// What a ray traversal derives from a block's active marks for one column
// direction: skip and full distances, column runs and their packed words.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "vismo/detail/block_table.hpp"

namespace vismo::detail {

/// The distances of a set of marks, the same for every column direction:
/// skip distances, and full distances where runs leap through active cells.
/// Shared, so that the traversals of several directions (in a SurveyCache)
/// read one copy.
struct MarkDistances {
  std::shared_ptr<const CellMarks> skip;
  std::shared_ptr<const CellMarks> full;  // null: no leaps through active cells
};

/// The traversal of a block's active marks for one column direction. An
/// ActiveGrid points at it (point_at) rather than copying it.
struct MarkTraversal {
  MarkDistances distances;
  CellMarks column_run, wide_run;
  /// With the full distances: active_column_runs, narrow and wide, packed
  /// into the active cells' words (runs leap along the columns too).
  CellMarks active_run, active_wide;
  std::vector<std::int32_t, UninitializedCachedAllocator<std::int32_t>> skip_words;
};

/// The traversal of `active` (of `cells` macro cells) for columns along
/// `columns`, with the full distances when `full_leaps`. The distances in
/// `known` (made earlier for the same marks) are taken as they are; the
/// missing ones are made here.
MarkTraversal mark_traversal(const CellMarks& active, const int cells[3], ColumnDirection columns, bool full_leaps,
                             MarkDistances known = {});

/// Points `grid`'s distances, runs and words at `t`'s, which must outlive
/// every read of `grid`.
void point_at(ActiveGrid& grid, const MarkTraversal& t);

}  // namespace vismo::detail
