// Image output through OpenImageIO: 8-bit for PNG/JPEG/BMP/..., float RGBAZ
// for formats that hold floats (EXR, and TIFF when asked by extension .tif32).
// Built as the module libvismo_image_io, which a shared libvismo loads on the
// first write (image_io_loader.cpp); compiled into a static libvismo.
#include "image_io_oiio.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <string>
#include <vector>

#include "atomic_file.hpp"
#include "vismo/detail/image_bytes.hpp"
#include "vismo/error.hpp"

namespace vismo {
namespace detail {
namespace {

// Writes the 8-bit `pixels` through `out`, opened on `name`. Throws IoError naming `target`.
void encode_bytes(OIIO::ImageOutput& out, const std::string& name, const ImageBytes& pixels,
                  const ImageWriteOptions& options, const std::string& target) {
  const auto check = [&](bool ok, const char* what) {
    if (!ok) throw IoError("write_image: " + std::string(what) + " '" + target + "' failed: " + out.geterror());
  };
  if (out.format_name() == std::string("openexr"))
    throw InvalidArgument("write_image: '" + target + "' is a float format; 8-bit pixels cannot go into it");
  OIIO::ImageSpec spec(pixels.width, pixels.height, pixels.channels, OIIO::TypeDesc::UINT8);
  spec.attribute("png:compressionLevel", std::clamp(options.png_compression, 0, 9));
  if (options.png_filter != 0) spec.attribute("png:filter", options.png_filter);
  check(out.open(name, spec), "opening");
  check(out.write_image(OIIO::TypeDesc::UINT8, pixels.bytes.data()), "writing");
  check(out.close(), "closing");
}

// Opens `out` on `name` and writes the image in the writer's format: float
// R, G, B, A, Z for EXR, else bytes. Throws IoError naming `target`.
void encode(OIIO::ImageOutput& out, const std::string& name, const Image& image, const ImageWriteOptions& options,
            const std::string& target) {
  if (out.format_name() != std::string("openexr")) {
    encode_bytes(out, name, image_bytes(image, options.alpha ? 4 : 3), options, target);
    return;
  }
  const auto check = [&](bool ok, const char* what) {
    if (!ok) throw IoError("write_image: " + std::string(what) + " '" + target + "' failed: " + out.geterror());
  };
  const std::size_t n = image.pixel_count();
  OIIO::ImageSpec spec(image.width(), image.height(), 5, OIIO::TypeDesc::FLOAT);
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
  check(out.close(), "closing");
}

// Formats OpenImageIO can write to memory (PNG, EXR, TIFF, ...) are encoded
// there and written with every result checked: OpenImageIO's PNG writer
// reports success on a full disk. The others write the temporary file
// themselves, which still keeps a torn file from the target's name.
// Kept per thread: its capacity serves the next frame without page faults.
std::vector<unsigned char>& encoded_buffer() {
  thread_local std::vector<unsigned char> encoded;
  return encoded;
}

// encode_to(out, name) writes the image through `out`.
template <class EncodeTo>
void write_replacing(const std::string& path, EncodeTo&& encode_to) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw IoError("write_image: no writer for '" + path + "': " + OIIO::geterror());
  ReplacementFile file(path);
  std::vector<unsigned char>& encoded = encoded_buffer();
  encoded.clear();
  OIIO::Filesystem::IOVecOutput memory(encoded);
  const bool in_memory = out->set_ioproxy(&memory);
  if (!in_memory) file.close_for_writer();
  encode_to(*out, file.path());
  if (in_memory) file.write(encoded.data(), encoded.size());
  file.commit();
}

}  // namespace

void write_image_oiio(const Image& image, const std::string& path, const ImageWriteOptions& options) {
  write_replacing(path, [&](OIIO::ImageOutput& out, const std::string& name) { encode(out, name, image, options, path); });
}

void write_image_bytes_oiio(const ImageBytes& pixels, const std::string& path, const ImageWriteOptions& options) {
  write_replacing(path,
                  [&](OIIO::ImageOutput& out, const std::string& name) { encode_bytes(out, name, pixels, options, path); });
}

}  // namespace detail
}  // namespace vismo

#ifndef VISMO_IMAGE_IO_BUILTIN
extern "C" __attribute__((visibility("default"))) void vismo_image_io_write(const vismo::Image& image,
                                                                            const std::string& path,
                                                                            const vismo::ImageWriteOptions& options) {
  vismo::detail::write_image_oiio(image, path, options);
}

extern "C" __attribute__((visibility("default"))) void vismo_image_io_write_bytes(
    const vismo::detail::ImageBytes& pixels, const std::string& path, const vismo::ImageWriteOptions& options) {
  vismo::detail::write_image_bytes_oiio(pixels, path, options);
}
#endif
