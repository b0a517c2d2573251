// The plan of a frame: summary of the data, resolved scene, one validation,
// the backend and the other choices of the stages that follow.
#include "frame/plan.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <variant>

#include "composite/box_overlap.hpp"
#include "frame/agree.hpp"
#include "frame/normal_turn.hpp"
#include "frame/survey.hpp"
#include "frame/survey_cache.hpp"
#include "frame/validation.hpp"
#include "frame/volume_step.hpp"
#include "mixed_scene.hpp"
#include "require.hpp"
#include "thread_count.hpp"
#include "vismo/render.hpp"

namespace vismo::detail {
namespace {

IsoParams make_iso_params(const Scene& scene, const Camera& camera) {
  IsoParams p;
  p.count = static_cast<int>(scene.isosurfaces.size());
  for (int k = 0; k < p.count; ++k) {
    const Isosurface& s = scene.isosurfaces[static_cast<std::size_t>(k)];
    p.level[k] = static_cast<float>(s.level);
    p.red[k] = s.color.r;
    p.green[k] = s.color.g;
    p.blue[k] = s.color.b;
    p.opacity[k] = s.opacity;
  }
  p.ambient = scene.lighting.ambient;
  p.diffuse = scene.lighting.diffuse;
  p.light = vec_cast<float>(camera.forward());
  p.refine_iterations = scene.options.refine_iterations;
  p.refinement = static_cast<int>(scene.options.refinement);
  p.normals = static_cast<int>(scene.options.normals);
  p.quadratic_hits = scene.options.hit_correction == HitCorrection::quadratic;
  p.opaque_threshold = scene.options.opaque_threshold;
  return p;
}

std::string isosurface_key(std::size_t k) { return "scene.isosurfaces[" + std::to_string(k) + "]"; }

// Whether the frame chooses the scene's volume step (kAutomaticVolumeStep):
// the step of a volume alone, or of a mixed scene's stretches where only
// the volume can change the image.
bool chooses_volume_step(const Scene& scene) {
  return scene.volume && scene.options.volume_step == kAutomaticVolumeStep;
}

// The automatic volume step's part of the summary: the gradient, voxel
// length and reach over the volume field's blocks. The gradient and, with
// shading, the normals' turn run through the backend's row folds (the
// scalar ones when the backend named is not compiled in: the plan refuses
// it later) and, with `surveys`, are made once per array for the views of
// a publish.
void summarize_volume(const std::vector<FieldSet>& blocks, const Scene& scene, int threads, SurveyCache* surveys,
                      FrameSummary& summary) {
  const FrameClock::time_point start = FrameClock::now();
  double lo = 0.0, hi = 0.0;
  extinction_support(scene.volume->transfer, lo, hi);
  const BackendOps* backend = find_backend(scene.options.backend);
  const BackendOps& ops = backend ? *backend : scalar_backend_ops();
  const VisibleGradientRowFloat rows = ops.visible_gradient_row;
  const VisibleNormalTurnRowFloat turn_rows = ops.visible_normal_turn_row;
  for (const AnyField& b : select_fields(blocks, scene.volume->field, "scene.volume")) {
    const double gradient =
        surveys ? surveys->visible_gradient(b, lo, hi, threads, rows) : visible_gradient(b, lo, hi, threads, rows);
    summary.volume_gradient = std::max(summary.volume_gradient, gradient);
    if (scene.volume->shading)
      summary.normal_turn =
          std::max(summary.normal_turn, surveys ? surveys->visible_normal_turn(b, lo, hi, threads, turn_rows)
                                                : visible_normal_turn(b, lo, hi, threads, turn_rows));
    std::visit(
        [&](const auto& v) {
          const Vec3d h = v.spacing();
          summary.voxel_length = std::max({summary.voxel_length, h.x, h.y, h.z});
          const auto& place = v.placement();
          if (place && place->ownership == Ownership::disjoint)
            for (int a = 0; a < 3; ++a)
              if (place->offset[a] > 0 || place->periodic[a]) summary.step_reach = 1.0;
        },
        b);
  }
  summary.volume_gradient_seconds = seconds_since(start);
}

}  // namespace

bool checks_placed_near_misses(const Scene& scene) {
  return scene.options.hit_correction == HitCorrection::quadratic && !scene.isosurfaces.empty() &&
         !needs_scene_marcher(scene);
}

bool isosurface_field_placed(const std::vector<FieldSet>& blocks, const Scene& scene) {
  for (const AnyField& b : select_fields(blocks, scene.isosurfaces.front().field, isosurface_key(0)))
    if (std::visit([](const auto& v) { return v.placement().has_value(); }, b)) return true;
  return false;
}

FrameSummary summarize_blocks(const std::vector<FieldSet>& blocks, const Scene& scene, int threads,
                              SurveyCache* surveys) {
  FrameSummary summary;
  const std::string iso_field = scene.isosurfaces.empty() ? std::string() : scene.isosurfaces.front().field;
  for (const AnyField& b : select_fields(blocks, iso_field, isosurface_key(0))) summary.block_boxes.push_back(field_bounds(b));
  summary.level_moments.resize(scene.isosurfaces.size());
  for (std::size_t k = 0; k < scene.isosurfaces.size(); ++k) {
    const Isosurface& s = scene.isosurfaces[k];
    if (!s.statistic) continue;
    for (const AnyField& b : select_fields(blocks, s.field, isosurface_key(k)))
      summary.level_moments[k].push_back(field_moments(b));
  }
  const FrameClock::time_point t_ranges = FrameClock::now();
  summary.slice_extrema = slice_field_extrema(scene, blocks, threads);
  summary.slice_range_seconds = seconds_since(t_ranges);
  if (chooses_volume_step(scene)) summarize_volume(blocks, scene, threads, surveys, summary);
  summary.placed = checks_placed_near_misses(scene) && isosurface_field_placed(blocks, scene);
  return summary;
}

Scene resolve_scene(const Scene& scene, const FrameSummary& summary) {
  Scene out = scene;
  for (std::size_t k = 0; k < scene.isosurfaces.size(); ++k) {
    if (!scene.isosurfaces[k].statistic) continue;
    Moments total;
    for (const Moments& m : summary.level_moments.at(k)) total = merge_moments(total, m);
    Scene one = scene;
    one.isosurfaces = {scene.isosurfaces[k]};
    out.isosurfaces[k] = resolve_level_statistics(one, total).isosurfaces.front();
  }
  out = with_slice_ranges(out, summary.slice_extrema);
  if (chooses_volume_step(scene))
    out.options.volume_step =
        std::min(automatic_volume_step(
                     scene.volume->transfer,
                     {summary.volume_gradient, summary.voxel_length, preintegrates(scene),
                      scene.volume->shading ? std::fabs(scene.lighting.diffuse) * summary.normal_turn : 0.0}),
                 static_cast<float>(summary.step_reach));
  if (!out.camera && !summary.block_boxes.empty()) {
    Box3 box = summary.block_boxes.front();
    for (const Box3& b : summary.block_boxes) box = union_box(box, b);
    out.camera = default_camera(box, scene.width, scene.height);
  }
  return out;
}

FramePlan plan_frame(const std::vector<FieldSet>& blocks, const Scene& scene, const AgreedFrame* agreed,
                     SurveyCache* surveys) {
  FramePlan plan;
  plan.start = FrameClock::now();
  plan.field_sets = &blocks;
  require(!blocks.empty(), "render: no blocks to render");
  plan.threads = resolve_thread_count(scene.options.threads);
  const FrameSummary summary = summarize_blocks(blocks, scene, plan.threads, surveys);
  plan.slice_range_seconds = summary.slice_range_seconds;
  plan.volume_gradient_seconds = summary.volume_gradient_seconds;
  plan.scene = resolve_scene(scene, summary);
  validate_frame(plan.scene, blocks);
  const Scene& s = plan.scene;
  plan.camera = *s.camera;
  const std::string iso_field = s.isosurfaces.empty() ? std::string() : s.isosurfaces.front().field;
  plan.blocks = select_fields(blocks, iso_field, isosurface_key(0));
  plan.slice_domain = agreed ? agreed->slice_domain : local_slice_domain(blocks);
  plan.backend = find_backend(s.options.backend);
  require(plan.backend != nullptr, std::string("options.backend: '") + backend_name(s.options.backend) +
                                       "' is not compiled into this build");
  plan.batch_size = s.options.batch_size == 0 ? kDefaultBatchSize : s.options.batch_size;
  plan.mixed = needs_scene_marcher(s);
  plan.iso = make_iso_params(s, plan.camera);
  plan.marches = plan.iso.count > 0 || plan.mixed;
  plan.step = steps_by_volume_step(s) ? s.options.volume_step : s.options.step;
  if (agreed)
    plan.placed_correction_bound = agreed->placed_correction_bound;
  else if (checks_placed_near_misses(s) && summary.placed)
    plan.placed_correction_bound = placed_correction_bound(
        placed_blocks_second(plan.blocks, s, frame_survey_options(s, *plan.backend, plan.threads, surveys)));
  return plan;
}

}  // namespace vismo::detail
