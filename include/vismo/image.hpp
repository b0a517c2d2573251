// An RGBA float image with a depth channel (and optional first-hit normals).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "vismo/detail/block_cache.hpp"
#include "vismo/error.hpp"
#include "vismo/vec3.hpp"

namespace vismo {

/// Pixels row-major, row 0 at the top. Colour is linear and premultiplied by
/// alpha; depth is the world distance from the eye (perspective) or the image
/// plane (orthographic) to the first surface a pixel shows, +inf where none.
class Image {
 public:
  Image() = default;
  /// Throws InvalidArgument for a zero or negative size or one too large to index.
  Image(int width, int height) : Image(width, height, 1) {}
  /// As Image(width, height), clearing the pixels on `threads` threads (a
  /// 2048x1024 image is 40 MB to clear).
  Image(int width, int height, int threads);

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t pixel_count() const { return depth_.size(); }
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
  }

  float* rgba() { return rgba_.data(); }
  const float* rgba() const { return rgba_.data(); }
  float* depth() { return depth_.data(); }
  const float* depth() const { return depth_.data(); }

  /// World-space unit normals of the first surface each pixel shows (zero
  /// where none); present only when the render options ask for them.
  bool has_normals() const { return !normals_.empty(); }
  void enable_normals() { normals_.assign(3 * pixel_count(), 0.0f); }
  float* normals() { return normals_.data(); }
  const float* normals() const { return normals_.data(); }

  float alpha(std::size_t pixel) const { return rgba_[4 * pixel + 3]; }

 private:
  int width_ = 0, height_ = 0;
  // From the block cache: a steady stream of frames reuses the buffers
  // instead of faulting in 40 MB of fresh pages per 2048x1024 image.
  // Its buffers start uninitialised: the constructor clears them, in parallel.
  using Buffer = std::vector<float, detail::UninitializedCachedAllocator<float>>;
  Buffer rgba_;
  Buffer depth_;
  Buffer normals_;
};

}  // namespace vismo
