// Pixel-by-pixel comparison of rendered images, shared by the tests that check that two ways of
// rendering the same thing agree (bitwise, or within a stated tolerance).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>

#include "vismo/image.hpp"

namespace vismo_test {

/// How two images of equal size differ.
struct ImageDiff {
  std::size_t rgba_pixels = 0;      ///< pixels whose RGBA bits differ
  std::size_t depth_pixels = 0;     ///< pixels whose depth bits differ
  std::size_t normal_pixels = 0;    ///< pixels whose normal bits differ
  std::size_t coverage_pixels = 0;  ///< pixels hit in one image and not the other
  double max_rgba = 0;              ///< largest |difference| of a colour channel
  double max_depth = 0;             ///< largest |difference| of depth where both hit
  std::size_t first_pixel = 0;      ///< first pixel that differs in any way
  bool any() const { return rgba_pixels + depth_pixels + normal_pixels + coverage_pixels > 0; }
};

inline bool bits_differ(const float* a, const float* b, std::size_t n) {
  return std::memcmp(a, b, n * sizeof(float)) != 0;
}

inline ImageDiff diff_images(const vismo::Image& a, const vismo::Image& b) {
  ImageDiff d;
  EXPECT_EQ(a.width(), b.width());
  EXPECT_EQ(a.height(), b.height());
  EXPECT_EQ(a.has_normals(), b.has_normals());
  if (a.pixel_count() != b.pixel_count()) {
    d.coverage_pixels = std::max(a.pixel_count(), b.pixel_count());
    return d;
  }
  bool first_found = false;
  for (std::size_t p = 0; p < a.pixel_count(); ++p) {
    bool differs = false;
    if (bits_differ(a.rgba() + 4 * p, b.rgba() + 4 * p, 4)) {
      ++d.rgba_pixels;
      differs = true;
      for (int c = 0; c < 4; ++c)
        d.max_rgba = std::max(d.max_rgba, std::fabs(double{a.rgba()[4 * p + c]} - b.rgba()[4 * p + c]));
    }
    const bool hit_a = std::isfinite(a.depth()[p]), hit_b = std::isfinite(b.depth()[p]);
    if (hit_a != hit_b) {
      ++d.coverage_pixels;
      differs = true;
    } else if (bits_differ(a.depth() + p, b.depth() + p, 1)) {
      ++d.depth_pixels;
      differs = true;
      if (hit_a) d.max_depth = std::max(d.max_depth, std::fabs(double{a.depth()[p]} - b.depth()[p]));
    }
    if (a.has_normals() && b.has_normals() && bits_differ(a.normals() + 3 * p, b.normals() + 3 * p, 3)) {
      ++d.normal_pixels;
      differs = true;
    }
    if (differs && !first_found) {
      d.first_pixel = p;
      first_found = true;
    }
  }
  return d;
}

inline std::string describe(const ImageDiff& d, int width) {
  const std::size_t w = static_cast<std::size_t>(width);
  return std::to_string(d.rgba_pixels) + " rgba, " + std::to_string(d.depth_pixels) + " depth, " +
         std::to_string(d.normal_pixels) + " normal and " + std::to_string(d.coverage_pixels) +
         " coverage differences (max |rgba| " + std::to_string(d.max_rgba) + ", max |depth| " +
         std::to_string(d.max_depth) + "), first at pixel (" + std::to_string(d.first_pixel % w) + ", " +
         std::to_string(d.first_pixel / w) + ")";
}

/// Counts pixels with a finite depth (a surface was hit).
inline std::size_t hit_pixels(const vismo::Image& image) {
  std::size_t n = 0;
  for (std::size_t p = 0; p < image.pixel_count(); ++p) n += std::isfinite(image.depth()[p]) ? 1 : 0;
  return n;
}

}  // namespace vismo_test

/// Every bit of colour, depth and normals equal.
#define EXPECT_IMAGES_BITWISE_EQUAL(a, b)                                                \
  do {                                                                                   \
    const ::vismo_test::ImageDiff image_diff_ = ::vismo_test::diff_images((a), (b));     \
    EXPECT_FALSE(image_diff_.any()) << ::vismo_test::describe(image_diff_, (a).width()); \
  } while (false)
