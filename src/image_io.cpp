// Image output through OpenImageIO: 8-bit for PNG/JPEG/BMP/..., float RGBAZ
// for formats that hold floats (EXR, and TIFF when asked by extension .tif32).
// Built as the module libvismo_image_io, which a shared libvismo loads on the
// first write (image_io_loader.cpp); compiled into a static libvismo.
#include "image_io_oiio.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "vismo/error.hpp"

namespace vismo {
namespace detail {
namespace {

std::uint8_t to_byte(float v) {
  const float c = std::clamp(v, 0.0f, 1.0f);
  return static_cast<std::uint8_t>(std::lround(c * 255.0f));
}

}  // namespace

void write_image_oiio(const Image& image, const std::string& path, const ImageWriteOptions& options) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw IoError("write_image: no writer for '" + path + "': " + OIIO::geterror());
  const bool float_format = out->format_name() == std::string("openexr");
  const int w = image.width(), h = image.height();
  const std::size_t n = image.pixel_count();

  if (float_format) {
    OIIO::ImageSpec spec(w, h, 5, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A", "Z"};
    spec.alpha_channel = 3;
    spec.z_channel = 4;
    std::vector<float> px(5 * n);
    for (std::size_t p = 0; p < n; ++p) {
      std::copy_n(image.rgba() + 4 * p, 4, px.data() + 5 * p);
      px[5 * p + 4] = image.depth()[p];
    }
    if (!out->open(path, spec)) throw IoError("write_image: cannot open '" + path + "': " + out->geterror());
    if (!out->write_image(OIIO::TypeDesc::FLOAT, px.data()))
      throw IoError("write_image: writing '" + path + "' failed: " + out->geterror());
  } else {
    const int channels = options.alpha ? 4 : 3;
    OIIO::ImageSpec spec(w, h, channels, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", std::clamp(options.png_compression, 0, 9));
    if (options.png_filter != 0) spec.attribute("png:filter", options.png_filter);
    std::vector<std::uint8_t> px(static_cast<std::size_t>(channels) * n);
    const float* rgba = image.rgba();
    for (std::size_t p = 0; p < n; ++p)
      for (int c = 0; c < channels; ++c) px[channels * p + c] = to_byte(rgba[4 * p + c]);
    if (!out->open(path, spec)) throw IoError("write_image: cannot open '" + path + "': " + out->geterror());
    if (!out->write_image(OIIO::TypeDesc::UINT8, px.data()))
      throw IoError("write_image: writing '" + path + "' failed: " + out->geterror());
  }
  if (!out->close()) throw IoError("write_image: closing '" + path + "' failed: " + out->geterror());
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
