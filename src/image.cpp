// Image's constructor: several threads clear the buffers, bands of rows at
// a time, which also spreads the first touch of fresh pages.
#include "vismo/image.hpp"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <limits>
#include <string>

#include "thread_count.hpp"

namespace vismo {

Image::Image(int width, int height, int threads) : width_(width), height_(height) {
  if (width <= 0 || height <= 0)
    throw InvalidArgument("image: size must be positive, got " + std::to_string(width) + "x" +
                          std::to_string(height));
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (n > (std::size_t{1} << 31))
    throw InvalidArgument("image: " + std::to_string(width) + "x" + std::to_string(height) +
                          " exceeds 2^31 pixels");
  rgba_.resize(4 * n);
  depth_.resize(n);
  // Bands of rows taken in turn (run_workers may start fewer threads).
  const std::size_t band = 64 * static_cast<std::size_t>(width);
  const std::size_t bands = (n + band - 1) / band;
  std::atomic<std::size_t> next{0};
  detail::run_workers(
      std::max(1, std::min(threads, static_cast<int>(std::min<std::size_t>(bands, 64)))), [&](int) {
        for (std::size_t b = next++; b < bands; b = next++) {
          const std::ptrdiff_t begin = static_cast<std::ptrdiff_t>(b * band);
          const std::ptrdiff_t end = static_cast<std::ptrdiff_t>(std::min(n, (b + 1) * band));
          std::fill(rgba_.begin() + 4 * begin, rgba_.begin() + 4 * end, 0.0f);
          std::fill(depth_.begin() + begin, depth_.begin() + end, std::numeric_limits<float>::infinity());
        }
      });
}

}  // namespace vismo
