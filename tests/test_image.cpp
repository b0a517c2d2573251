// Image's buffers start uninitialised (recycled from earlier frames by the
// block cache) and its constructor clears them on several threads: every
// pixel must come out cleared, whatever the size and thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>

#include "vismo/image.hpp"

namespace {

// Leaves garbage in the buffers the next image of this size may reuse.
void scribble(int width, int height) {
  vismo::Image used(width, height);
  for (std::size_t p = 0; p < used.pixel_count(); ++p) {
    for (int c = 0; c < 4; ++c)
      used.rgba()[4 * p + static_cast<std::size_t>(c)] = 0.5f + static_cast<float>(c);
    used.depth()[p] = 3.0f;
  }
}

std::size_t uncleared_pixels(const vismo::Image& image) {
  std::size_t bad = 0;
  for (std::size_t p = 0; p < image.pixel_count(); ++p) {
    const float* px = image.rgba() + 4 * p;
    const bool clear = px[0] == 0.0f && px[1] == 0.0f && px[2] == 0.0f && px[3] == 0.0f &&
                       image.depth()[p] == std::numeric_limits<float>::infinity();
    bad += clear ? 0 : 1;
  }
  return bad;
}

TEST(Image, EveryPixelClearedOnAnyThreadCountOverRecycledBuffers) {
  // Sizes above the block cache's 1 MB (recycled) and below it, bands of
  // rows that do not divide the height, more threads than bands.
  const int sizes[][2] = {{2048, 1024}, {1000, 333}, {517, 129}, {64, 63}, {1, 1}, {3, 700}};
  for (const auto& size : sizes)
    for (int threads : {1, 2, 3, 8, 64}) {
      SCOPED_TRACE(std::to_string(size[0]) + "x" + std::to_string(size[1]) + ", " + std::to_string(threads) +
                   " threads");
      scribble(size[0], size[1]);
      const vismo::Image image(size[0], size[1], threads);
      EXPECT_EQ(image.width(), size[0]);
      EXPECT_EQ(image.height(), size[1]);
      EXPECT_EQ(uncleared_pixels(image), 0u);
    }
}

TEST(Image, NormalsStartZeroWhenEnabled) {
  vismo::Image image(37, 19, 2);
  image.enable_normals();
  for (std::size_t k = 0; k < 3 * image.pixel_count(); ++k) ASSERT_EQ(image.normals()[k], 0.0f) << k;
}

}  // namespace
