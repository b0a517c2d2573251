// Compositing of a frame: the operator across ranks, and the background.
#include "frame/composite.hpp"

#include <cstddef>

#include "frame/plan.hpp"
#include "thread_count.hpp"
#include "vismo/render.hpp"

namespace vismo {

void flatten_onto_background(Image& image, Color background, int threads) {
  float* rgba = image.rgba();
  const float bg[3] = {background.r, background.g, background.b};
  const std::size_t n = image.pixel_count();
  // Bands of pixels on the render's threads: one thread alone is slow on 40 MB.
  detail::run_in_bands(detail::resolve_thread_count(threads), n, std::size_t{1} << 16,
                       [&](std::size_t begin, std::size_t end) {
                         for (std::size_t p = begin; p < end; ++p) {
                           float* px = rgba + 4 * p;
                           const float keep = 1.0f - px[3];
                           px[0] += keep * bg[0];
                           px[1] += keep * bg[1];
                           px[2] += keep * bg[2];
                           px[3] = 1.0f;
                         }
                       });
}

namespace detail {

CompositeOperator composite_operator(const Scene& scene, CompositeMode mode) {
  if (mode == CompositeMode::ordered_over) return CompositeOperator::over;
  if (mode != CompositeMode::automatic) return CompositeOperator::depth;
  bool translucent = scene.volume.has_value();
  for (const Isosurface& s : scene.isosurfaces) translucent = translucent || s.opacity < 1.0f;
  for (const Slice& s : scene.slices) translucent = translucent || s.opacity < 1.0f;
  return translucent ? CompositeOperator::over : CompositeOperator::depth;
}

double composite_background(Image& image, const Scene& scene) {
  const FrameClock::time_point start = FrameClock::now();
  flatten_onto_background(image, scene.background, scene.options.threads);
  return seconds_since(start);
}

}  // namespace detail
}  // namespace vismo
