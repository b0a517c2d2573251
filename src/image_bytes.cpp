// The 8-bit pixels of an image, as 8-bit formats store them.
#include "vismo/detail/image_bytes.hpp"

#include <algorithm>
#include <system_error>
#include <thread>

#include "thread_count.hpp"

namespace vismo::detail {
namespace {

// lround(c * 255) of the clamped value (NaN counts as 0): for c * 255 in
// [0, 255], floor(x + 0.5) in double is exact and the same rounding, and
// unlike the libm call the loop vectorises.
std::uint8_t to_byte(float v) {
  const float c = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
  return static_cast<std::uint8_t>(static_cast<int>(static_cast<double>(c * 255.0f) + 0.5));
}

// Bytes of pixels [begin, end): the first `channels` of each RGBA pixel.
template <int channels>
void convert_pixels(const float* rgba, std::uint8_t* out, std::size_t begin, std::size_t end) {
  for (std::size_t p = begin; p < end; ++p)
    for (int c = 0; c < channels; ++c) out[channels * p + c] = to_byte(rgba[4 * p + c]);
}

// On every core: converting a 2048x1024 image took about as long as
// zlib's fastest level compressing it.
void to_bytes(const float* rgba, int channels, std::size_t n, std::uint8_t* out) {
  const auto convert = [&](std::size_t begin, std::size_t end) {
    if (channels == 4) convert_pixels<4>(rgba, out, begin, end);
    else convert_pixels<3>(rgba, out, begin, end);
  };
  constexpr std::size_t kPixelsPerThread = std::size_t{1} << 18;
  const std::size_t threads =
      std::min<std::size_t>(static_cast<std::size_t>(resolve_thread_count(0)), n / kPixelsPerThread + 1);
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) {
    try {
      pool.emplace_back(convert, n * t / threads, n * (t + 1) / threads);
    } catch (const std::system_error&) {
      convert(n * t / threads, n * (t + 1) / threads);  // no thread to be had: do its share here
    }
  }
  convert(0, n / threads);
  for (auto& t : pool) t.join();
}

void require_channels(int channels) {
  if (channels != 3 && channels != 4)
    throw InvalidArgument("image_bytes: channels must be 3 or 4, got " + std::to_string(channels));
}

}  // namespace

ImageBytes image_bytes(const Image& image, int channels) {
  require_channels(channels);
  ImageBytes out;
  out.width = image.width();
  out.height = image.height();
  out.channels = channels;
  // Left uninitialised: to_bytes writes every byte.
  out.bytes.resize(static_cast<std::size_t>(channels) * image.pixel_count());
  to_bytes(image.rgba(), channels, image.pixel_count(), out.bytes.data());
  return out;
}

void band_bytes(const FrameBand& band, const Image& pixels, int channels, ImageBytes& out) {
  require_channels(channels);
  if (out.bytes.empty()) {
    out.width = band.width;
    out.height = band.height;
    out.channels = channels;
    // Left uninitialised: the bands write every byte.
    out.bytes.resize(static_cast<std::size_t>(channels) * static_cast<std::size_t>(band.width) *
                     static_cast<std::size_t>(band.height));
  }
  to_bytes(pixels.rgba(), channels, pixels.pixel_count(),
           out.bytes.data() + static_cast<std::size_t>(channels) * band.first_pixel());
}

}  // namespace vismo::detail
