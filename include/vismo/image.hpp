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
  Image(int width, int height) : width_(width), height_(height) {
    if (width <= 0 || height <= 0)
      throw InvalidArgument("image: size must be positive, got " + std::to_string(width) + "x" +
                            std::to_string(height));
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    if (n > (std::size_t{1} << 31))
      throw InvalidArgument("image: " + std::to_string(width) + "x" + std::to_string(height) +
                            " exceeds 2^31 pixels");
    rgba_.assign(4 * n, 0.0f);
    depth_.assign(n, std::numeric_limits<float>::infinity());
  }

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
  using Buffer = std::vector<float, detail::CachedAllocator<float>>;
  Buffer rgba_;
  Buffer depth_;
  Buffer normals_;
};

}  // namespace vismo
