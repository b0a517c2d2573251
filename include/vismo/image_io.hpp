// Writing images to files (PNG, EXR, TIFF, JPEG, BMP: anything OpenImageIO
// writes, chosen by the file extension).
#pragma once

#include <string>

#include "vismo/image.hpp"

namespace vismo {

struct ImageWriteOptions {
  /// zlib level for PNG, 0 (none, fastest) to 9 (smallest). Level 1 is about
  /// as small as the default level 6 on rendered images and faster to write.
  int png_compression = 1;
  /// Write the alpha channel too (8-bit formats); float formats such as EXR
  /// always get R, G, B, A and Z (depth).
  bool alpha = false;
};

/// Writes `image` (premultiplied colour, expected already flattened onto
/// its background) to `path`. 8-bit formats get linear values times 255,
/// rounded. Throws IoError naming the path when it cannot be written.
void write_image(const Image& image, const std::string& path, const ImageWriteOptions& options = {});

}  // namespace vismo
