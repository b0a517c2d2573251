// The surveys of one publish: lookups under the lock, the work outside it.
#include "frame/survey_cache.hpp"

#include <algorithm>
#include <variant>

#include "frame/normal_turn.hpp"
#include "frame/volume_step.hpp"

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

// Distances and runs are made outside the lock, so that blocks surveyed
// side by side on the threads do not wait for each other.
const MarkTraversal& SurveyCache::traversal(const CellMarks& active, const int cells[3], ColumnDirection columns,
                                            bool full_leaps) {
  const std::tuple<int, int, bool> direction{columns.axis, columns.sign, full_leaps};
  MarkDistances known;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const MarksEntry* e = find_marks(active, cells)) {
      if (const auto it = e->by_direction.find(direction); it != e->by_direction.end()) return it->second;
      known = e->distances;
    }
  }
  MarkTraversal t = mark_traversal(active, cells, columns, full_leaps, std::move(known));
  const std::lock_guard<std::mutex> lock(mutex_);
  MarksEntry* e = find_marks(active, cells);
  if (e == nullptr) {
    marks_.push_back(std::make_unique<MarksEntry>());
    e = marks_.back().get();
    e->cells = {cells[0], cells[1], cells[2]};
    e->active = active;
    e->distances.skip = t.distances.skip;
  }
  if (full_leaps && e->distances.full == nullptr) e->distances.full = t.distances.full;
  return e->by_direction.try_emplace(direction, std::move(t)).first->second;
}

SurveyCache::GradientKey SurveyCache::gradient_key(const AnyField& field, double lo, double hi,
                                                   std::uintptr_t rows) {
  GradientKey key;
  key.field = std::visit([](const auto& v) { return FieldIdentity::of(v); }, field);
  std::memcpy(&key.lo, &lo, sizeof lo);
  std::memcpy(&key.hi, &hi, sizeof hi);
  key.rows = rows;
  return key;
}

// Made outside the lock: the blocks of a frame are summarised one after
// another, each on every thread, so no two threads ask at once; a value
// made twice (frames of a publish on threads of their own) is the same.
template <class Make>
double SurveyCache::stored_or_made(std::map<GradientKey, double>& made, int& passes, const GradientKey& key,
                                   Make make) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = made.find(key); it != made.end()) return it->second;
  }
  const double value = make();
  const std::lock_guard<std::mutex> lock(mutex_);
  ++passes;
  return made.try_emplace(key, value).first->second;
}

double SurveyCache::visible_gradient(const AnyField& field, double lo, double hi, int threads,
                                     VisibleGradientRowFloat rows) {
  return stored_or_made(gradients_, gradient_passes_,
                        gradient_key(field, lo, hi, reinterpret_cast<std::uintptr_t>(rows)),
                        [&] { return detail::visible_gradient(field, lo, hi, threads, rows); });
}

double SurveyCache::visible_normal_turn(const AnyField& field, double lo, double hi, int threads,
                                       VisibleNormalTurnRowFloat rows) {
  return stored_or_made(normal_turns_, normal_turn_passes_,
                        gradient_key(field, lo, hi, reinterpret_cast<std::uintptr_t>(rows)),
                        [&] { return detail::visible_normal_turn(field, lo, hi, threads, rows); });
}

int SurveyCache::normal_turn_passes() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return normal_turn_passes_;
}

int SurveyCache::gradient_passes() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return gradient_passes_;
}

}  // namespace vismo::detail
