// Stage 2 of a frame, the block survey: per block its value ranges per
// macro cell, the cells the scene can be seen in (active), their skip
// distances and column runs, and the visibility order of the blocks.
#pragma once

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

}  // namespace vismo::detail
