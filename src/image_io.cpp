// Image output through OpenImageIO: 8-bit for PNG/JPEG/BMP/..., float RGBAZ
// for formats that hold floats (EXR, and TIFF when asked by extension .tif32).
// Built as the module libvismo_image_io, which a shared libvismo loads on the
// first write (image_io_loader.cpp); compiled into a static libvismo.
#include "image_io_oiio.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <system_error>
#include <thread>
#include <vector>

#include "atomic_file.hpp"
#include "thread_count.hpp"
#include "vismo/detail/block_cache.hpp"
#include "vismo/error.hpp"

namespace vismo {
namespace detail {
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
      std::min<std::size_t>(static_cast<std::size_t>(detail::resolve_thread_count(0)), n / kPixelsPerThread + 1);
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

// Opens `out` on `name` and writes the image in the writer's format: float
// R, G, B, A, Z for EXR, else bytes. Throws IoError naming `target`.
void encode(OIIO::ImageOutput& out, const std::string& name, const Image& image, const ImageWriteOptions& options,
            const std::string& target) {
  const int w = image.width(), h = image.height();
  const std::size_t n = image.pixel_count();
  const auto check = [&](bool ok, const char* what) {
    if (!ok) throw IoError("write_image: " + std::string(what) + " '" + target + "' failed: " + out.geterror());
  };
  if (out.format_name() == std::string("openexr")) {
    OIIO::ImageSpec spec(w, h, 5, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A", "Z"};
    spec.alpha_channel = 3;
    spec.z_channel = 4;
    std::vector<float> px(5 * n);
    for (std::size_t p = 0; p < n; ++p) {
      std::copy_n(image.rgba() + 4 * p, 4, px.data() + 5 * p);
      px[5 * p + 4] = image.depth()[p];
    }
    check(out.open(name, spec), "opening");
    check(out.write_image(OIIO::TypeDesc::FLOAT, px.data()), "writing");
  } else {
    const int channels = options.alpha ? 4 : 3;
    OIIO::ImageSpec spec(w, h, channels, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", std::clamp(options.png_compression, 0, 9));
    if (options.png_filter != 0) spec.attribute("png:filter", options.png_filter);
    // Cached: a fresh 6 MB buffer per image cost more in page faults than
    // its conversion. Left uninitialised: to_bytes writes every byte.
    std::vector<std::uint8_t, detail::UninitializedCachedAllocator<std::uint8_t>> px(
        static_cast<std::size_t>(channels) * n);
    to_bytes(image.rgba(), channels, n, px.data());
    check(out.open(name, spec), "opening");
    check(out.write_image(OIIO::TypeDesc::UINT8, px.data()), "writing");
  }
  check(out.close(), "closing");
}

}  // namespace

// Formats OpenImageIO can write to memory (PNG, EXR, TIFF, ...) are encoded
// there and written with every result checked: OpenImageIO's PNG writer
// reports success on a full disk. The others write the temporary file
// themselves, which still keeps a torn file from the target's name.
void write_image_oiio(const Image& image, const std::string& path, const ImageWriteOptions& options) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw IoError("write_image: no writer for '" + path + "': " + OIIO::geterror());
  ReplacementFile file(path);
  // Kept per thread: its capacity serves the next frame without page faults.
  thread_local std::vector<unsigned char> encoded;
  encoded.clear();
  OIIO::Filesystem::IOVecOutput memory(encoded);
  const bool in_memory = out->set_ioproxy(&memory);
  if (!in_memory) file.close_for_writer();
  encode(*out, file.path(), image, options, path);
  if (in_memory) file.write(encoded.data(), encoded.size());
  file.commit();
}

}  // namespace detail
}  // namespace vismo

#ifndef VISMO_IMAGE_IO_BUILTIN
extern "C" __attribute__((visibility("default"))) void vismo_image_io_write(const vismo::Image& image,
                                                                            const std::string& path,
                                                                            const vismo::ImageWriteOptions& options) {
  vismo::detail::write_image_oiio(image, path, options);
}
#endif
