// The public entry points of one process's frame: the stages are in
// src/frame (plan, survey, queue, march, composite, output).
#include "vismo/render.hpp"

#include <algorithm>
#include <functional>
#include <cmath>
#include <limits>
#include <utility>

#include "frame/composite.hpp"
#include "frame/ghost_layers.hpp"
#include "frame/layer.hpp"
#include "frame/output.hpp"
#include "frame/plan.hpp"
#include "frame/survey_cache.hpp"
#include "require.hpp"
#include "vismo/detail/shared_surveys.hpp"

namespace vismo {

Camera default_camera(const Box3& box, int width, int height) {
  const Vec3d centre = (box.lo + box.hi) * 0.5;
  const Vec3d half = (box.hi - box.lo) * 0.5;
  const double aspect = static_cast<double>(width) / height;
  const double tan_half = std::tan(15.0 * 3.14159265358979323846 / 180.0);
  const double fit = std::max(half.y, half.x / aspect) / tan_half;
  return Camera::perspective(centre + Vec3d{0, 0, half.z + 1.05 * fit}, centre, {0, 1, 0}, 30.0);
}

Scene default_scene(const AnyField& field) {
  Scene scene;
  const auto [lo, hi] = std::visit(
      [](const auto& v) {
        if (v.first_node() == nullptr)
          throw InvalidArgument("field '" + v.name() + "' has no data (a default-constructed view)");
        double mn = std::numeric_limits<double>::infinity(), mx = -mn;
        const Dims3 d = v.dims();
        for (std::int64_t k = 0; k < d.z; ++k)
          for (std::int64_t j = 0; j < d.y; ++j)
            for (std::int64_t i = 0; i < d.x; ++i) {
              const double x = static_cast<double>(v(i, j, k));
              if (!std::isfinite(x)) throw_non_finite_node(v, i, j, k);
              mn = std::min(mn, x);
              mx = std::max(mx, x);
            }
        return std::pair<double, double>{mn, mx};
      },
      field);
  scene.isosurfaces.push_back(Isosurface{0.5 * (lo + hi)});
  scene.camera = default_camera(field_bounds(field), scene.width, scene.height);
  return scene;
}

RenderResult render_local(const std::vector<AnyField>& blocks, const Scene& scene) {
  return render_local(one_field_per_block(blocks), scene);
}

namespace detail {
namespace {

// render_local's layer; with `surveys` null each frame surveys its blocks itself.
RenderResult render_local_surveyed(const std::vector<FieldSet>& field_sets, const Scene& scene,
                                   SurveyCache* surveys) {
  return with_memory_errors_named("render_local", [&] {
    const CompletedBlocks completed = complete_ghost_layers(field_sets, scene);
    RenderResult result = render_layer(completed.blocks, scene, nullptr, surveys);
    add_ghost_stats(result.stats, completed);
    return result;
  });
}

// The frame band by band, each flattened onto the background and handed to
// `consume`; the result's image is empty.
RenderResult render_blocks_in_bands(const std::vector<FieldSet>& blocks, const Scene& scene, SurveyCache* surveys,
                                    const BandConsumer& consume) {
  return with_memory_errors_named("render_blocks", [&] {
    LayerFrame frame(blocks, scene, nullptr, surveys);
    double background_seconds = 0;
    for (const FrameBand& band : frame.bands()) {
      Image pixels = frame.render_band(band);
      background_seconds += composite_background(pixels, scene);
      consume(band, std::move(pixels));
    }
    RenderResult result{Image(), frame.stats()};
    result.stats.stages.compositing += background_seconds;
    return result;
  });
}

RenderResult render_blocks_surveyed(const std::vector<FieldSet>& blocks, const Scene& scene, SurveyCache* surveys) {
  const FrameClock::time_point start = FrameClock::now();
  const CompletedBlocks completed =
      with_memory_errors_named("render_blocks", [&] { return complete_ghost_layers(blocks, scene); });
  BandAssembly image;
  RenderResult result = render_blocks_in_bands(completed.blocks, scene, surveys, std::ref(image));
  add_ghost_stats(result.stats, completed);
  result.image = image.take();
  RenderStats& stats = result.stats;
  stats.stages.output = write_output(result.image, scene);
  stats.total = seconds_since(start);
  return result;
}

}  // namespace

std::shared_ptr<SurveyCache> make_survey_cache() { return std::make_shared<SurveyCache>(); }

RenderResult render_blocks_sharing(const std::vector<FieldSet>& blocks, const Scene& scene, SurveyCache& surveys,
                                   const BandConsumer& consume) {
  const FrameClock::time_point start = FrameClock::now();
  RenderResult result = render_blocks_in_bands(blocks, scene, &surveys, consume);
  result.stats.total = seconds_since(start);
  return result;
}

}  // namespace detail

RenderResult render_local(const std::vector<FieldSet>& field_sets, const Scene& scene) {
  return detail::render_local_surveyed(field_sets, scene, nullptr);
}

RenderResult render_blocks(const std::vector<AnyField>& blocks, const Scene& scene) {
  return render_blocks(one_field_per_block(blocks), scene);
}

RenderResult render_blocks(const std::vector<FieldSet>& blocks, const Scene& scene) {
  return detail::render_blocks_surveyed(blocks, scene, nullptr);
}

}  // namespace vismo
