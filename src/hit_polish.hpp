// HitArithmetic::float64: the first hits the float march found, solved again
// in double precision on each rank's layer (band by band) before it is
// composited.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vismo/detail/frame_band.hpp"
#include "vismo/camera.hpp"
#include "vismo/field.hpp"
#include "vismo/image.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

/// With options.hit_arithmetic float64 (else nothing: float32 costs no
/// pass and no memory), solves again in double the first hits of this
/// rank's layer `image`, block by block as they are marched, each in the
/// block that found it: its depth, colour and normal (when stored) become
/// those of the crossing solved near it. Runs before opaque slices are
/// blended under the layer, so a finite depth is an isosurface hit.
class FirstHitPolish {
 public:
  /// `blocks`: the isosurfaces' field of each block (world coordinates);
  /// `image`: the layer of `band`; `clip_depth` (per pixel of the band, or
  /// null): where opaque slices stop rays; a hit re-solved behind it keeps
  /// its float value. On `threads` threads.
  FirstHitPolish(const std::vector<AnyField>& blocks, const Scene& scene, const Camera& camera,
                 const float* clip_depth, Image& image, const FrameBand& band, int threads);

  /// After blocks[block] was marched: the pixels within its screen
  /// `footprint` (image coordinates, inside the band) that it gave their
  /// first hit.
  void after_block(std::size_t block, PixelRect footprint);

  /// Wall-clock seconds spent so far.
  double seconds() const { return seconds_; }

 private:
  const std::vector<AnyField>& blocks_;
  const Scene& scene_;
  const Camera& camera_;
  const float* clip_depth_;
  Image& image_;
  FrameBand band_;
  int threads_;
  std::vector<std::uint8_t> handled_;  // per pixel: its first hit came from a block already marched
  double seconds_ = 0;
};
}  // namespace vismo::detail
