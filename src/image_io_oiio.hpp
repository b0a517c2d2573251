// The OpenImageIO writer behind write_image(): in the module that a shared
// libvismo loads on first use, or compiled in (static builds).
#pragma once

#include <string>

#include "vismo/detail/image_bytes.hpp"
#include "vismo/image_io.hpp"

namespace vismo::detail {

/// write_image() for a non-empty image.
void write_image_oiio(const Image& image, const std::string& path, const ImageWriteOptions& options);
/// write_image_bytes() for non-empty pixels.
void write_image_bytes_oiio(const ImageBytes& pixels, const std::string& path, const ImageWriteOptions& options);

}  // namespace vismo::detail

/// The type of the module's entry point vismo_image_io_write, looked up by
/// name (image_io_loader.cpp).
using VismoImageIoWrite = void (*)(const vismo::Image&, const std::string&, const vismo::ImageWriteOptions&);
/// The type of its entry point vismo_image_io_write_bytes.
using VismoImageIoWriteBytes = void (*)(const vismo::detail::ImageBytes&, const std::string&,
                                        const vismo::ImageWriteOptions&);
