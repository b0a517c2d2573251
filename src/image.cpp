// Image's constructor: several threads clear the buffers, bands of rows at
// a time, which also spreads the first touch of fresh pages.
#include "vismo/image.hpp"

#include <algorithm>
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
  // Bands of 64 rows.
  detail::run_in_bands(
      threads, n, 64 * static_cast<std::size_t>(width), [&](std::size_t begin, std::size_t end) {
        std::fill(rgba_.begin() + static_cast<std::ptrdiff_t>(4 * begin),
                  rgba_.begin() + static_cast<std::ptrdiff_t>(4 * end), 0.0f);
        std::fill(depth_.begin() + static_cast<std::ptrdiff_t>(begin),
                  depth_.begin() + static_cast<std::ptrdiff_t>(end), std::numeric_limits<float>::infinity());
      });
}

}  // namespace vismo
