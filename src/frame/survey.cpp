// The block survey of a frame: per block, in one pass over its nodes, the
// macro cells' ranges, active marks and slope bounds, then the traversal
// marks; blocks side by side on the threads when there are enough of them.
#include "frame/survey.hpp"

#include <algorithm>

#include "frame/survey_cache.hpp"
#include "thread_count.hpp"
#include "vismo/detail/global_frame.hpp"
#include "vismo/detail/visibility.hpp"

namespace vismo::detail {
namespace {

// The skip and full distances, column runs, traversal marks and count of a block's
// active cells. The column runs go along the axis the view looks along most
// (in the block's index space), the way it looks: most rays move that way.
// With `surveys`, marks and a direction met earlier in the publish use what
// was made for them there (which outlives the frame).
void finish_active_marks(PreparedBlock& b, const Camera& camera, ActiveRunSearch search_runs, SurveyCache* surveys) {
  const ColumnDirection columns = column_direction(camera.forward(), b.frame.spacing);
  // Runs leap through cubes of active cells where they are long: a
  // volume's shell is tens of cells deep, an isosurface's a cell or two
  // (where the distances would cost the survey and gain nothing).
  const bool full_leaps = b.params.has_volume;
  b.active.active = b.active_cells().data();
  b.active.run_axis = columns.axis;
  b.active.run_sign = columns.sign;
  if (surveys == nullptr) b.traversal = mark_traversal(b.active_cells(), b.table().cells, columns, full_leaps);
  point_at(b.active, surveys != nullptr ? surveys->traversal(b.active_cells(), b.table().cells, columns, full_leaps)
                                        : b.traversal);
  b.active.search_runs = search_runs;
  for (int a = 0; a < 3; ++a) b.active.cells[a] = b.table().cells[a];
  b.active.block_size = static_cast<float>(b.table().block_size);
  for (std::uint8_t m : b.active_cells()) b.active_count += m;
}

// The block survey of one block (survey_block: value ranges per macro
// cell, the cells the scene must march, and the bounds adaptive stepping
// and the near-miss checks need), then its traversal marks.
PreparedBlock prepare_block(const ScenePlan& plan, const FieldSet& set, const SurveyOptions& options,
                            const Camera& camera, ActiveRunSearch search_runs) {
  SurveyedBlock m = survey_block(plan, set, options);
  PreparedBlock b;
  b.frame = m.frame;
  b.table_data = std::move(m.table);
  b.marks_data = std::move(m.active_cells);
  b.grids = m.grids;
  b.params = m.params;
  finish_active_marks(b, camera, search_runs, options.surveys);
  if (b.frame.lattice) enter_global_frame(b.frame, b.active);
  // The isosurface kernel reads its bounds from the traversal's grid.
  if (b.params.adaptive)
    std::copy(b.params.max_difference[0], b.params.max_difference[0] + 3, b.active.max_difference);
  b.active.correction_bound = m.correction_bound;
  return b;
}

}  // namespace

SurveyedBlocks survey_blocks(const FramePlan& plan, SurveyCache* surveys) {
  SurveyedBlocks out;
  if (plan.marches) {
    const Scene& scene = plan.scene;
    const std::vector<FieldSet>& field_sets = *plan.field_sets;
    out.scene_plan = plan_scene(scene, field_sets, plan.iso);
    out.blocks.resize(plan.blocks.size());
    // With a block for every thread, each block is surveyed whole on one
    // thread: its serial steps (skip distances, marks) then overlap the
    // other blocks' instead of leaving cores idle. Fewer blocks share the
    // threads among a block's macro layers.
    const bool block_per_thread = plan.blocks.size() >= static_cast<std::size_t>(plan.threads);
    SurveyOptions options = frame_survey_options(scene, *plan.backend, block_per_thread ? 1 : plan.threads, surveys);
    options.placed_correction_bound = plan.placed_correction_bound;
    const auto prepare = [&](std::size_t k) {
      out.blocks[k] =
          prepare_block(*out.scene_plan, field_sets[k], options, plan.camera, plan.backend->active_run_search);
    };
    run_in_bands(block_per_thread ? plan.threads : 1, plan.blocks.size(), 1,
                 [&](std::size_t begin, std::size_t end) {
                   for (std::size_t k = begin; k < end; ++k) prepare(k);
                 });
  }
  std::vector<Box3> boxes;
  for (const PreparedBlock& b : out.blocks) boxes.push_back(b.frame.bounds);
  out.order = visibility_order(boxes, plan.camera);
  return out;
}

SurveyOptions frame_survey_options(const Scene& scene, const BackendOps& backend, int threads, SurveyCache* surveys) {
  SurveyOptions options;
  options.block_size = scene.options.block_size;
  options.adaptive_step =
      scene.options.stepping == Stepping::adaptive && scene.options.refinement != HitRefinement::exact;
  options.near_misses = scene.options.hit_correction == HitCorrection::quadratic;
  options.threads = threads;
  options.survey_rows = backend.survey_rows;
  options.box_differences = backend.box_differences;
  options.surveys = surveys;
  if (scene.options.block_size == kAutomaticBlockSize && steps_by_volume_step(scene) &&
      scene.options.volume_step >= 2.0f) {
    double extinction = 0.0;
    for (const ExtinctionStop& stop : scene.volume->transfer.extinction) extinction = std::max(extinction, stop.extinction);
    options.coarse_volume_extinction = extinction / scene.volume->transfer.unit_distance;
  }
  return options;
}

std::array<float, 3> placed_blocks_second(const std::vector<AnyField>& blocks, const Scene& scene,
                                          const SurveyOptions& options) {
  float levels[kMaxIsosurfaces];
  const int count = static_cast<int>(std::min<std::size_t>(scene.isosurfaces.size(), kMaxIsosurfaces));
  for (int k = 0; k < count; ++k) levels[k] = static_cast<float>(scene.isosurfaces[static_cast<std::size_t>(k)].level);
  std::array<float, 3> second{0.0f, 0.0f, 0.0f};
  for (const AnyField& b : blocks) {
    const std::array<float, 3> mine = placed_level_second(b, levels, count, options);
    for (std::size_t a = 0; a < 3; ++a) second[a] = std::max(second[a], mine[a]);
  }
  return second;
}

}  // namespace vismo::detail
