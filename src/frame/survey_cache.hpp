// The block surveys of one publish, shared by every scene and view that
// asks for the same one: a survey's block table, active marks and
// difference bounds depend only on the array, the macro cell size, the
// levels and which bounds it reads; skip distances only on the active
// marks, and column runs on them and the column direction (the one part a
// camera chooses). The automatic volume step's gradient of a block depends
// only on the array and the transfer function's extinction support.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "frame/mark_traversal.hpp"
#include "vismo/detail/block_table.hpp"
#include "vismo/detail/normal_turn_row.hpp"
#include "vismo/detail/visible_gradient_row.hpp"
#include "vismo/field.hpp"

namespace vismo::detail {

/// Which array a survey read: the first node, the extent and the strides of
/// its view, and the element size. The cache is dropped before the arrays
/// may change (when publish returns), so equal identities mean equal values.
struct FieldIdentity {
  std::uintptr_t first = 0;
  std::array<std::int64_t, 7> shape{};  // dims, strides, element size

  template <class T>
  static FieldIdentity of(const FieldView<T>& view) {
    const Dims3 n = view.dims();
    const Strides3 s = view.strides();
    return {reinterpret_cast<std::uintptr_t>(view.first_node()), {n.x, n.y, n.z, s.x, s.y, s.z, sizeof(T)}};
  }
  bool operator<(const FieldIdentity& o) const { return std::tie(first, shape) < std::tie(o.first, o.shape); }
};

/// What survey_active_cells made of one block for one set of levels.
/// Frames of the publish share them (SurveyedBlock, PreparedBlock) and so
/// keep them for as long as they read them.
struct LevelSurvey {
  std::shared_ptr<const BlockTable> table;
  std::shared_ptr<const CellMarks> active_cells;
  float max_difference[3] = {0, 0, 0};
  float second[3] = {0, 0, 0};
};

/// The surveys asked for by the frames of one publish. Blocks are surveyed
/// on several threads at once: lookups and insertions are locked, the
/// surveys themselves run outside the lock. Entries never move once stored.
class SurveyCache {
 public:
  /// survey_active_cells of `view` with macro cells of `edge` nodes for
  /// `levels`, with the first (`differences`) and second (`second`)
  /// difference bounds when asked for; made on first use.
  template <class T>
  const LevelSurvey& level_survey(const FieldView<T>& view, int edge, const float* levels, int level_count,
                                  bool differences, bool second, int threads, SurveyRowsFloat rows,
                                  BoxDifferencesFloat boxes) {
    LevelKey key{FieldIdentity::of(view), edge, reinterpret_cast<std::uintptr_t>(rows),
                 reinterpret_cast<std::uintptr_t>(boxes), level_bits(levels, level_count), differences, second};
    if (const LevelSurvey* found = find(key)) return *found;
    // The table does not depend on the levels: a survey of the same array
    // for other levels (another scene, a volume's field) made it already,
    // and the marks and bounds follow from it as the one pass makes them
    // (holds_a_level per cell; the bounds, maxima over the marked cells'
    // nodes, read from those cells alone), bit for bit.
    if (std::shared_ptr<const BlockTable> table = stored_table(key)) {
      LevelSurvey s;
      s.table = std::move(table);
      const BlockTable& t = *s.table;
      CellMarks marks(t.size());
      for (std::size_t m = 0; m < t.size(); ++m)
        marks[m] = holds_a_level(t.min[m], t.max[m], levels, level_count) ? 1 : 0;
      if (differences || second)
        active_max_difference(view, t, marks, s.max_difference, threads, second ? s.second : nullptr, boxes);
      s.active_cells = std::make_shared<const CellMarks>(std::move(marks));
      return store(std::move(key), std::move(s));
    }
    LevelSurvey s;
    CellMarks marks;
    s.table = std::make_shared<const BlockTable>(
        survey_active_cells(view, edge, levels, level_count, marks, differences || second ? s.max_difference : nullptr,
                            second ? s.second : nullptr, threads, rows, boxes));
    s.active_cells = std::make_shared<const CellMarks>(std::move(marks));
    return store(std::move(key), std::move(s));
  }

  /// The traversal marks of `active` (of `cells` macro cells) for columns
  /// along `columns`. Keyed by the marks themselves, so that any survey with
  /// the same marks (another block, a scene of other levels) finds them.
  /// With `full_leaps`, the full distances too (scenes with a volume,
  /// whose runs are long).
  const MarkTraversal& traversal(const CellMarks& active, const int cells[3], ColumnDirection columns,
                                 bool full_leaps);

  /// visible_gradient of `field` over [lo, hi] through `rows`; made on
  /// first use.
  double visible_gradient(const AnyField& field, double lo, double hi, int threads, VisibleGradientRowFloat rows);
  /// How many gradients visible_gradient has made (rather than found).
  int gradient_passes();
  /// visible_normal_turn of `field` over [lo, hi] through `rows`; made on
  /// first use.
  double visible_normal_turn(const AnyField& field, double lo, double hi, int threads, VisibleNormalTurnRowFloat rows);
  /// How many turns visible_normal_turn has made (rather than found).
  int normal_turn_passes();

 private:
  struct LevelKey {
    FieldIdentity field;
    int edge = 0;
    std::uintptr_t rows = 0, boxes = 0;  // the backend's folds
    std::vector<std::uint32_t> levels;   // the float bits the survey compares against
    bool differences = false, second = false;
    bool operator<(const LevelKey& o) const {
      return std::tie(field, edge, rows, boxes, levels, differences, second) <
             std::tie(o.field, o.edge, o.rows, o.boxes, o.levels, o.differences, o.second);
    }
  };
  struct GradientKey {
    FieldIdentity field;
    std::uint64_t lo = 0, hi = 0;  // the bits of the bounds
    std::uintptr_t rows = 0;       // the backend's fold
    bool operator<(const GradientKey& o) const {
      return std::tie(field, lo, hi, rows) < std::tie(o.field, o.lo, o.hi, o.rows);
    }
  };
  // Per set of marks (a few per publish: blocks x level sets), the
  // distances (the same for every direction) and the traversal of each
  // direction asked for.
  struct MarksEntry {
    std::array<int, 3> cells{};
    CellMarks active;
    MarkDistances distances;
    std::map<std::tuple<int, int, bool>, MarkTraversal> by_direction;  // axis, sign, full_leaps
  };

  static std::vector<std::uint32_t> level_bits(const float* levels, int count);
  const LevelSurvey* find(const LevelKey& key);
  // The table of a stored survey of key's array, macro cells and rows fold;
  // none when there is no such survey.
  std::shared_ptr<const BlockTable> stored_table(const LevelKey& key);
  const LevelSurvey& store(LevelKey key, LevelSurvey survey);
  MarksEntry* find_marks(const CellMarks& active, const int cells[3]);  // with mutex_ held

  // The entry of `key` in `made` (a map of GradientKey to double), made by
  // `make` outside the lock on first use and counted in `passes`.
  template <class Make>
  double stored_or_made(std::map<GradientKey, double>& made, int& passes, const GradientKey& key, Make make);
  static GradientKey gradient_key(const AnyField& field, double lo, double hi, std::uintptr_t rows);

  std::mutex mutex_;
  std::map<LevelKey, LevelSurvey> levels_;
  std::vector<std::unique_ptr<MarksEntry>> marks_;
  std::map<GradientKey, double> gradients_;
  int gradient_passes_ = 0;
  std::map<GradientKey, double> normal_turns_;
  int normal_turn_passes_ = 0;
};

}  // namespace vismo::detail
