// One function makes a traversal, whether a frame keeps it or a
// SurveyCache shares it over a publish: both read the same words.
#include "frame/mark_traversal.hpp"

#include <utility>

namespace vismo::detail {

MarkTraversal mark_traversal(const CellMarks& active, const int cells[3], ColumnDirection columns, bool full_leaps,
                             MarkDistances known) {
  MarkTraversal t;
  t.distances.skip = known.skip != nullptr ? std::move(known.skip)
                                           : std::make_shared<const CellMarks>(skip_distances(active, cells, 16));
  if (full_leaps)
    t.distances.full = known.full != nullptr ? std::move(known.full)
                                             : std::make_shared<const CellMarks>(full_distances(active, cells, 16));
  const CellMarks& skip = *t.distances.skip;
  t.column_run = column_runs(active, cells, columns.axis, columns.sign);
  t.wide_run = wide_column_runs(active, cells, columns.axis, columns.sign);
  if (full_leaps) {
    t.active_run = active_column_runs(active, cells, columns.axis, columns.sign, false);
    t.active_wide = active_column_runs(active, cells, columns.axis, columns.sign, true);
  }
  t.skip_words.resize(skip.size());
  pack_skip_words(skip.data(), t.column_run.data(), t.wide_run.data(), skip.size(), t.skip_words.data(),
                  full_leaps ? t.distances.full->data() : nullptr, full_leaps ? t.active_run.data() : nullptr,
                  full_leaps ? t.active_wide.data() : nullptr);
  return t;
}

void point_at(ActiveGrid& grid, const MarkTraversal& t) {
  grid.skip = t.distances.skip->data();
  grid.full = t.distances.full != nullptr ? t.distances.full->data() : nullptr;
  grid.column_run = t.column_run.data();
  grid.wide_run = t.wide_run.data();
  grid.skip_words = t.skip_words.data();
}

}  // namespace vismo::detail
