// The block survey of a frame: per block, in one pass over its nodes, the
// macro cells' ranges, active marks and slope bounds, then the traversal
// marks; blocks side by side on the threads when there are enough of them.
#include "frame/survey.hpp"

#include <algorithm>

#include "thread_count.hpp"
#include "vismo/detail/visibility.hpp"

namespace vismo::detail {
namespace {

// The skip distances, column runs, traversal marks and count of a block's
// active cells. The column runs go along the axis the view looks along most
// (in the block's index space), the way it looks: most rays move that way.
void finish_active_marks(PreparedBlock& b, const Camera& camera, ActiveRunSearch search_runs) {
  b.skip = skip_distances(b.active_cells, b.table.cells, 16);
  b.active.active = b.active_cells.data();
  b.active.skip = b.skip.data();
  const ColumnDirection columns = column_direction(camera.forward(), b.frame.spacing);
  b.active.run_axis = columns.axis;
  b.active.run_sign = columns.sign;
  b.column_run = column_runs(b.active_cells, b.table.cells, columns.axis, columns.sign);
  b.active.column_run = b.column_run.data();
  b.wide_run = wide_column_runs(b.active_cells, b.table.cells, columns.axis, columns.sign);
  b.active.wide_run = b.wide_run.data();
  b.skip_words.resize(b.skip.size());
  pack_skip_words(b.skip.data(), b.column_run.data(), b.wide_run.data(), b.skip.size(), b.skip_words.data());
  b.active.skip_words = b.skip_words.data();
  b.active.search_runs = search_runs;
  for (int a = 0; a < 3; ++a) b.active.cells[a] = b.table.cells[a];
  b.active.block_size = static_cast<float>(b.table.block_size);
  for (std::uint8_t m : b.active_cells) b.active_count += m;
}

PreparedBlock prepare_mixed(const ScenePlan& plan, const FieldSet& set, int block_size, int threads,
                            const Camera& camera, const BackendOps& backend) {
  MixedBlock m = prepare_mixed_block(plan, set, block_size, threads, backend.survey_rows);
  PreparedBlock b;
  b.frame = m.frame;
  b.table = std::move(m.table);
  b.active_cells = std::move(m.active_cells);
  b.scene_grids = m.grids;
  b.scene_params = m.params;
  finish_active_marks(b, camera, backend.active_run_search);
  return b;
}

// The block survey: value ranges per macro cell, the cells the scene's
// levels can cross, and for adaptive stepping and the near-miss checks
// their slope and curvature bounds, in one pass. block_size 0 makes one
// cell of the whole block.
PreparedBlock prepare_block(const AnyField& field, const IsoParams& iso, int block_size, bool adaptive_step,
                            bool near_misses, int threads, const Camera& camera,
                            const BackendOps& backend) {
  PreparedBlock b;
  // Adaptive stepping's slope bound and the near-miss margin need the
  // active cells' differences (first, and second for the margin).
  float differences[3], second[3];
  std::visit(
      [&](const auto& view) {
        const Dims3 n = view.dims();
        const int edge = block_size > 0 ? block_size : static_cast<int>(std::max({n.x, n.y, n.z}));
        b.grid = AnyGrid{make_grid_access(view)};
        b.frame = BlockFrame{view.bounds(), view.origin(), view.spacing()};
        b.table = survey_active_cells(view, edge, iso.level, iso.count, b.active_cells,
                                      adaptive_step || near_misses ? differences : nullptr,
                                      near_misses ? second : nullptr, threads,
                                      backend.survey_rows, backend.box_differences);
      },
      field);
  finish_active_marks(b, camera, backend.active_run_search);
  if (adaptive_step) std::copy(differences, differences + 3, b.active.max_difference);
  if (near_misses) b.active.correction_bound = quadratic_correction_bound(second);
  return b;
}


}  // namespace

SurveyedBlocks survey_blocks(const FramePlan& plan) {
  SurveyedBlocks out;
  if (plan.marches) {
    const Scene& scene = plan.scene;
    const std::vector<FieldSet>& field_sets = *plan.field_sets;
    if (plan.mixed) out.scene_plan = plan_scene(scene, field_sets, plan.iso);
    out.blocks.resize(plan.blocks.size());
    // With a block for every thread, each block is surveyed whole on one
    // thread: its serial steps (skip distances, marks) then overlap the
    // other blocks' instead of leaving cores idle. Fewer blocks share the
    // threads among a block's macro layers.
    const bool block_per_thread = plan.blocks.size() >= static_cast<std::size_t>(plan.threads);
    const int survey_threads = block_per_thread ? 1 : plan.threads;
    const bool adaptive_step =
        scene.options.stepping == Stepping::adaptive && scene.options.refinement != HitRefinement::exact;
    const bool near_misses = scene.options.hit_correction == HitCorrection::quadratic;
    const auto prepare = [&](std::size_t k) {
      out.blocks[k] = plan.mixed ? prepare_mixed(*out.scene_plan, field_sets[k], scene.options.block_size,
                                                 survey_threads, plan.camera, *plan.backend)
                                 : prepare_block(plan.blocks[k], plan.iso, scene.options.block_size, adaptive_step,
                                                 near_misses, survey_threads, plan.camera, *plan.backend);
    };
    run_in_bands(block_per_thread ? plan.threads : 1, plan.blocks.size(), 1,
                 [&](std::size_t begin, std::size_t end) {
                   for (std::size_t k = begin; k < end; ++k) prepare(k);
                 });
  }
  std::vector<Box3> boxes;
  for (const PreparedBlock& b : out.blocks) boxes.push_back(b.frame.box);
  out.order = visibility_order(boxes, plan.camera);
  return out;
}

}  // namespace vismo::detail
