// The stages of one process's layer, in order, and the statistics they leave.
#include "frame/layer.hpp"

#include "frame/march.hpp"
#include "frame/plan.hpp"
#include "frame/survey.hpp"

namespace vismo::detail {
namespace {

void set_frame_stats(const FramePlan& plan, const Image& image, RenderStats& stats) {
  stats.pixels = image.pixel_count();
  stats.batch_size = plan.batch_size;
  stats.threads = plan.threads;
  stats.threads_per_rank = {plan.threads};
  stats.ranks = 1;
  stats.blocks = static_cast<int>(plan.blocks.size());
  stats.backend = plan.backend->name;
  stats.simd_target = plan.backend->simd_target();
  stats.total = seconds_since(plan.start);
}

}  // namespace

RenderResult render_layer(const std::vector<FieldSet>& blocks, const Scene& scene, const SliceDomain* domain,
                          SurveyCache* surveys) {
  const FramePlan plan = plan_frame(blocks, scene, domain);
  RenderResult result{Image(plan.scene.width, plan.scene.height, plan.threads), RenderStats{}};
  Image& image = result.image;
  if (plan.scene.options.store_normals) image.enable_normals();
  RenderStats& stats = result.stats;

  // Opaque slices first: no marching, and rays march only up to them.
  // Translucent ones are met while marching (the mixed-scene kernel).
  const FrameClock::time_point t_slices = FrameClock::now();
  const OpaqueSlices slices(plan.scene, plan.camera, blocks, plan.slice_domain, *plan.backend, plan.threads,
                            plan.marches, image);
  const float* clip_depth = slices.clip_depth().empty() ? nullptr : slices.clip_depth().data();
  stats.stages.slices = plan.slice_range_seconds + seconds_since(t_slices);

  const FrameClock::time_point t_survey = FrameClock::now();
  const SurveyedBlocks survey = survey_blocks(plan, surveys);
  stats.stages.block_survey = seconds_since(t_survey);

  march_blocks(plan, survey, clip_depth, image, stats);

  const FrameClock::time_point t_blend = FrameClock::now();
  slices.blend_under(image, plan.threads);
  stats.stages.slices += seconds_since(t_blend);
  stats.slice_pixels = slices.owned_pixels();
  set_frame_stats(plan, image, stats);
  return result;
}

}  // namespace vismo::detail
