// Stage 2 of a frame, the block survey: per block its value ranges per
// macro cell, the cells the scene can be seen in (active), their skip
// distances and column runs, and the visibility order of the blocks.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "frame/mark_traversal.hpp"
#include "frame/plan.hpp"
#include "mixed_scene.hpp"
#include "vismo/detail/block_table.hpp"
#include "vismo/detail/block_cache.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace vismo::detail {

/// One surveyed block, as the ray queue and the marchers read it.
struct PreparedBlock {
  /// The fields the marcher samples (an isosurface-only scene: its one
  /// field) and what it draws there.
  AnySceneGrids grids;
  SceneParams params;
  BlockFrame frame;
  /// The block table and active marks: the frame's own, or (a frame of a
  /// publish whose scene marks no more than one field's levels) those of
  /// its SurveyCache, shared rather than copied.
  std::shared_ptr<const BlockTable> table_data;
  std::shared_ptr<const CellMarks> marks_data;
  const BlockTable& table() const { return *table_data; }
  const CellMarks& active_cells() const { return *marks_data; }
  /// The traversal `active` points at: this, or (a frame of a publish)
  /// its SurveyCache's.
  MarkTraversal traversal;
  /// Its run search is the plan's backend's.
  ActiveGrid active;
  std::int64_t active_count = 0;
};

struct SurveyedBlocks {
  /// What the blocks share: the fields, tables and parameters of the scene.
  std::optional<ScenePlan> scene_plan;
  /// Per block of the plan (none when nothing marches).
  std::vector<PreparedBlock> blocks;
  /// Block indices front to back.
  std::vector<std::size_t> order;
};

/// The survey of every block of `plan`, on its threads, through its
/// backend's survey folds; with `surveys`, what the publish surveyed
/// already is taken from there (the same tables and marks, bit for bit).
SurveyedBlocks survey_blocks(const FramePlan& plan, SurveyCache* surveys = nullptr);

/// The survey options of a frame of `scene` through `backend`'s folds on
/// `threads` threads, with the publish's `surveys` (may be null).
SurveyOptions frame_survey_options(const Scene& scene, const BackendOps& backend, int threads, SurveyCache* surveys);

/// For a scene that checks_placed_near_misses: the largest second
/// differences over `blocks` (its isosurfaces' field) of those with a
/// GridPlacement, at the corners of the cells holding a level
/// (placed_level_second), whose quadratic_correction_bound is
/// FramePlan::placed_correction_bound. Each block is surveyed as
/// survey_blocks surveys it: with options.surveys, once for both.
std::array<float, 3> placed_blocks_second(const std::vector<AnyField>& blocks, const Scene& scene,
                                          const SurveyOptions& options);

/// quadratic_correction_bound of placed_blocks_second (over every rank's
/// blocks): FramePlan::placed_correction_bound.
inline float placed_correction_bound(const std::array<float, 3>& second) {
  const float s[3] = {second[0], second[1], second[2]};
  return quadratic_correction_bound(s);
}

}  // namespace vismo::detail
