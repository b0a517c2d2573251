// Image's constructor: several threads clear the buffers, bands of rows at
// a time, which also spreads the first touch of fresh pages.
#include "vismo/image.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <new>
#include <string>

#include <unistd.h>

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
  // Refused rather than left to the allocator: beyond physical memory an
  // allocation either throws std::bad_alloc or, overcommitted, has the
  // process killed when the pages are touched.
  const std::size_t bytes = n * 5 * sizeof(float);
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  const auto physical = pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page)
                                              : std::numeric_limits<std::size_t>::max();
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (bytes > physical / 2)
    throw InvalidArgument("image: " + size + " needs " + std::to_string(bytes >> 20) + " MiB of colour and depth, " +
                          "more than half of this machine's " + std::to_string(physical >> 20) + " MiB");
  try {
    rgba_.resize(4 * n);
    depth_.resize(n);
  } catch (const std::bad_alloc&) {
    throw Error("image: no memory for " + size + " (" + std::to_string(bytes >> 20) + " MiB)");
  }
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
