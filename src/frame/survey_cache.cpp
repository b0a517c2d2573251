// The surveys of one publish: lookups under the lock, the work outside it.
#include "frame/survey_cache.hpp"

#include <algorithm>

namespace vismo::detail {

std::vector<std::uint32_t> SurveyCache::level_bits(const float* levels, int count) {
  std::vector<std::uint32_t> bits(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) std::memcpy(&bits[static_cast<std::size_t>(k)], &levels[k], sizeof(float));
  return bits;
}

const LevelSurvey* SurveyCache::find(const LevelKey& key) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = levels_.find(key);
  return it == levels_.end() ? nullptr : &it->second;
}

std::shared_ptr<const BlockTable> SurveyCache::stored_table(const LevelKey& key) {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [k, survey] : levels_)
    if (!(k.field < key.field) && !(key.field < k.field) && k.edge == key.edge && k.rows == key.rows)
      return survey.table;
  return nullptr;
}

// A survey made twice meanwhile (cannot happen within a frame: one thread
// surveys each block) keeps the first: the two are the same.
const LevelSurvey& SurveyCache::store(LevelKey key, LevelSurvey survey) {
  const std::lock_guard<std::mutex> lock(mutex_);
  return levels_.emplace(std::move(key), std::move(survey)).first->second;
}

SurveyCache::MarksEntry* SurveyCache::find_marks(const CellMarks& active, const int cells[3]) {
  const std::array<int, 3> shape{cells[0], cells[1], cells[2]};
  for (const std::unique_ptr<MarksEntry>& e : marks_)
    if (e->cells == shape && e->active.size() == active.size() &&
        std::equal(active.begin(), active.end(), e->active.begin()))
      return e.get();
  return nullptr;
}

// Skip distances and runs are made outside the lock, so that blocks
// surveyed side by side on the threads do not wait for each other.
const MarkTraversal& SurveyCache::traversal(const CellMarks& active, const int cells[3], ColumnDirection columns,
                                            bool full_leaps) {
  const std::tuple<int, int, bool> direction{columns.axis, columns.sign, full_leaps};
  CellMarks skip, full;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const MarksEntry* e = find_marks(active, cells)) {
      if (const auto it = e->by_direction.find(direction); it != e->by_direction.end()) return it->second;
      skip = e->skip;
      full = e->full;
    }
  }
  if (skip.empty() && !active.empty()) skip = skip_distances(active, cells, 16);
  if (full_leaps && full.empty() && !active.empty()) full = full_distances(active, cells, 16);
  MarkTraversal t;
  t.column_run = column_runs(active, cells, columns.axis, columns.sign);
  t.wide_run = wide_column_runs(active, cells, columns.axis, columns.sign);
  t.skip_words.resize(skip.size());
  pack_skip_words(skip.data(), t.column_run.data(), t.wide_run.data(), skip.size(), t.skip_words.data(),
                  full_leaps ? full.data() : nullptr);
  const std::lock_guard<std::mutex> lock(mutex_);
  MarksEntry* e = find_marks(active, cells);
  if (e == nullptr) {
    marks_.push_back(std::make_unique<MarksEntry>());
    e = marks_.back().get();
    e->cells = {cells[0], cells[1], cells[2]};
    e->active = active;
    e->skip = std::move(skip);
  }
  if (full_leaps && e->full.empty()) e->full = std::move(full);
  t.skip = &e->skip;
  t.full = full_leaps ? &e->full : nullptr;
  return e->by_direction.try_emplace(direction, std::move(t)).first->second;
}

}  // namespace vismo::detail
