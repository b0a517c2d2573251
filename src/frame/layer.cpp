// The stages of one process's layer, in order, and the statistics they leave.
#include "frame/layer.hpp"

#include <algorithm>

namespace vismo::detail {
namespace {

// The plan and survey, timed into `stats` (construction order of LayerFrame).
FramePlan timed_plan(const std::vector<FieldSet>& blocks, const Scene& scene, const AgreedFrame* agreed,
                     SurveyCache* surveys, RenderStats& stats) {
  FramePlan plan = plan_frame(blocks, scene, agreed, surveys);
  stats.stages.slices = plan.slice_range_seconds;
  stats.stages.volume_gradient = plan.volume_gradient_seconds;
  return plan;
}

SurveyedBlocks timed_survey(const FramePlan& plan, SurveyCache* surveys, RenderStats& stats) {
  const FrameClock::time_point start = FrameClock::now();
  SurveyedBlocks survey = survey_blocks(plan, surveys);
  stats.stages.block_survey = seconds_since(start);
  return survey;
}

// RenderStats::volume_step: the plan's step, times the whole steps the
// blocks' lanes may take where the volume absorbs (none where a block's
// survey left adaptive stepping off or marches the global lattice).
float longest_volume_step(const FramePlan& plan, const SurveyedBlocks& survey) {
  if (!plan.scene.volume) return 0.0f;
  float leap = 0.0f;
  for (const PreparedBlock& b : survey.blocks)
    if (b.params.adaptive) leap = std::max(leap, b.params.volume_leap_steps);
  return plan.step * (1.0f + leap);
}

}  // namespace

std::unique_ptr<SurveyCache> frame_surveys(const std::vector<FieldSet>& blocks, const Scene& scene,
                                           SurveyCache* surveys) {
  if (surveys != nullptr || !checks_placed_near_misses(scene) || !isosurface_field_placed(blocks, scene))
    return nullptr;
  return std::make_unique<SurveyCache>();
}

LayerFrame::LayerFrame(const std::vector<FieldSet>& blocks, const Scene& scene, const AgreedFrame* agreed,
                       SurveyCache* surveys)
    : blocks_(blocks),
      own_surveys_(agreed ? nullptr : frame_surveys(blocks, scene, surveys)),
      surveys_(own_surveys_ ? own_surveys_.get() : surveys),
      plan_(timed_plan(blocks, scene, agreed, surveys_, stats_)),
      survey_(timed_survey(plan_, surveys_, stats_)),
      march_(plan_, survey_) {}

std::vector<FrameBand> LayerFrame::bands() const {
  return frame_bands(plan_.scene.width, plan_.scene.height, plan_.scene.options.band_rows);
}

Image LayerFrame::render_band(const FrameBand& band) {
  Image layer(band.width, band.rows(), plan_.threads);
  if (plan_.scene.options.store_normals) layer.enable_normals();

  // Opaque slices first: no marching, and rays march only up to them.
  // Translucent ones are met while marching (the mixed-scene kernel).
  const FrameClock::time_point t_slices = FrameClock::now();
  const OpaqueSlices slices(plan_.scene, plan_.camera, blocks_, plan_.slice_domain, *plan_.backend, plan_.threads,
                            plan_.marches, band, layer);
  const float* clip_depth = slices.clip_depth().empty() ? nullptr : slices.clip_depth().data();
  stats_.stages.slices += seconds_since(t_slices);

  march_.march_band(band, clip_depth, layer, stats_);

  const FrameClock::time_point t_blend = FrameClock::now();
  slices.blend_under(layer, plan_.threads);
  stats_.stages.slices += seconds_since(t_blend);
  stats_.slice_pixels += slices.owned_pixels();
  return layer;
}

RenderStats LayerFrame::stats() const {
  RenderStats stats = stats_;
  stats.pixels = static_cast<std::uint64_t>(plan_.scene.width) * static_cast<std::uint64_t>(plan_.scene.height);
  stats.batch_size = plan_.batch_size;
  stats.step = static_cast<float>(plan_.step);
  stats.volume_step = longest_volume_step(plan_, survey_);
  for (const PreparedBlock& b : survey_.blocks) stats.block_size = std::max(stats.block_size, b.table().block_size);
  stats.threads = plan_.threads;
  stats.threads_per_rank = {plan_.threads};
  stats.ranks = 1;
  stats.blocks = static_cast<int>(plan_.blocks.size());
  stats.backend = plan_.backend->name;
  stats.simd_target = plan_.backend->simd_target();
  stats.total = seconds_since(plan_.start);
  return stats;
}

RenderResult render_layer(const std::vector<FieldSet>& blocks, const Scene& scene, const AgreedFrame* agreed,
                          SurveyCache* surveys) {
  LayerFrame frame(blocks, scene, agreed, surveys);
  BandAssembly image;
  for (const FrameBand& band : frame.bands()) image(band, frame.render_band(band));
  return {image.take(), frame.stats()};
}

}  // namespace vismo::detail
