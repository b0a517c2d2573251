// Plain data that the marching kernels share with their callers: the
// isosurfaces in kernel form, where finished rays go, and the counters.
#pragma once

#include <cstddef>
#include <cstdint>

#include "vismo/vec3.hpp"
#include "vismo/walk_counters.hpp"

namespace vismo::detail {

/// IsoParams::refinement value of HitRefinement::exact.
inline constexpr int kExactRefinement = 3;

/// Isosurfaces a scene may hold at once.
inline constexpr int kMaxIsosurfaces = 8;

/// A scene's isosurfaces and shading as the kernels read them.
struct IsoParams {
  int count = 0;
  float level[kMaxIsosurfaces] = {};
  float red[kMaxIsosurfaces] = {};
  float green[kMaxIsosurfaces] = {};
  float blue[kMaxIsosurfaces] = {};
  float opacity[kMaxIsosurfaces] = {};
  float ambient = 0.2f;
  float diffuse = 0.8f;
  Vec3f light{0, 0, -1};  ///< world direction of the headlight (the view axis)
  int refine_iterations = 3;
  int refinement = 1;  ///< 0 linear, 1 illinois, 2 bisection, 3 exact (HitRefinement)
  int normals = 0;     ///< 0 central, 1 forward, 2 none (NormalMode)
  bool quadratic_hits = false;  ///< HitCorrection::quadratic
  float opaque_threshold = 0.998f;
};

/// Where a finished ray's colour goes: blended "under" what the pixel
/// already holds (blocks are marched front to back). The buffers hold a
/// band of the image's rows: a ray of image pixel p writes their pixel
/// p - first_pixel (rays keep their image pixel, which the jitter hashes).
struct PixelSink {
  float* rgba = nullptr;     ///< premultiplied RGBA, 4 floats per pixel
  float* depth = nullptr;    ///< first-hit world distance, +inf where none
  float* normals = nullptr;  ///< optional first-hit world normals, 3 floats per pixel
  ::std::size_t first_pixel = 0;  ///< the image pixel the buffers start at
};

/// Per-thread counters of one render; summed into RenderStats.
struct MarchCounters {
  std::uint64_t batch_steps = 0;
  std::uint64_t lane_steps = 0;
  std::uint64_t samples = 0;
  std::uint64_t hits = 0;
  std::uint64_t compactions = 0;
  std::uint64_t compaction_ticks = 0;  ///< cycle-counter ticks spent compacting
  WalkCounters walk;                   ///< the searches for next runs (and, summed in, the queue's)

  void add(const MarchCounters& o) {
    batch_steps += o.batch_steps;
    lane_steps += o.lane_steps;
    samples += o.samples;
    hits += o.hits;
    compactions += o.compactions;
    compaction_ticks += o.compaction_ticks;
    walk.add(o.walk);
  }
};

}  // namespace vismo::detail
