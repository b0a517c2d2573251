// An image's 8-bit pixels, as write_image() stores them in 8-bit formats
// (PNG, JPEG, TIFF, ...): what the in-situ output queue holds instead of the
// float image (3 or 4 bytes a pixel against 20).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vismo/detail/block_cache.hpp"
#include "vismo/detail/frame_band.hpp"
#include "vismo/image.hpp"
#include "vismo/image_io.hpp"

namespace vismo::detail {

/// Row-major 8-bit pixels, row 0 at the top: R, G, B (and A when channels is 4).
struct ImageBytes {
  int width = 0, height = 0;
  int channels = 0;
  /// From the block cache: a steady stream of images reuses the buffers
  /// instead of faulting in fresh pages for each.
  std::vector<std::uint8_t, UninitializedCachedAllocator<std::uint8_t>> bytes;
};

/// The 8-bit pixels write_image() stores for `image` in an 8-bit format:
/// the first `channels` (3 or 4) of its RGBA, clamped to [0, 1], times 255
/// and rounded (NaN as 0); converted on every core.
ImageBytes image_bytes(const Image& image, int channels);

/// The 8-bit pixels of band `band` of an image (`pixels`, its rows), as
/// image_bytes() converts them, written into their rows of `out`, which the
/// first band makes for the whole image.
void band_bytes(const FrameBand& band, const Image& pixels, int channels, ImageBytes& out);

/// As write_image() for pixels already in 8 bits, to an 8-bit format: the
/// same file write_image() writes for the image they were made from, with
/// channels 4 when options.alpha. Throws InvalidArgument for empty pixels
/// or a float format (EXR), IoError naming the path when it cannot be written.
void write_image_bytes(const ImageBytes& pixels, const std::string& path, const ImageWriteOptions& options);

}  // namespace vismo::detail
