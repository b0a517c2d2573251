// Writing images to files (PNG, EXR, TIFF, JPEG, BMP: anything OpenImageIO
// writes, chosen by the file extension).
#pragma once

#include <string>

#include "vismo/image.hpp"

namespace vismo {

struct ImageWriteOptions {
  /// zlib level for PNG, 0 (none) to 9 (smallest).
  int png_compression = 1;
  /// PNG row filters libpng may choose from (its PNG_FILTER_* bits: 8 none,
  /// 16 sub, 32 up, 64 average, 128 Paeth); 0 leaves libpng's default
  /// (adaptive over all five). Rendered images are mostly flat background,
  /// where "none" writes about as small a file in a fraction of the time
  /// (docs/performance.md, "Image output").
  int png_filter = 8;
  /// Write the alpha channel too (8-bit formats); float formats such as EXR
  /// always get R, G, B, A and Z (depth).
  bool alpha = false;
};

/// Writes `image` (premultiplied colour, expected already flattened onto
/// its background) to `path`. 8-bit formats get linear values times 255,
/// rounded. Throws IoError naming the path when it cannot be written.
///
/// Atomic: the image goes to a hidden temporary file in the same folder
/// (".<name>.<pid>-<n><extension>"), every write and the close checked (a
/// full disk or a file-size limit is an IoError), then is renamed to `path`.
/// A reader, or a process killed mid-write, finds at `path` the previous
/// complete file or the new one, never a part; a killed process may leave
/// its temporary file behind. The data reaches the operating system, not
/// necessarily the disk (no fsync): a machine crash may lose the newest
/// image. A `path` that exists and is no regular file (/dev/null, a FIFO)
/// is written in place; a symbolic link's target is replaced, not the link.
/// Safe to call from several threads at once, even for the same path (the
/// last rename wins).
void write_image(const Image& image, const std::string& path, const ImageWriteOptions& options = {});

/// Loads the image writer (OpenImageIO) now rather than on the first
/// write_image(), which would otherwise pay for it (about a second here):
/// for a simulation's set-up, or a benchmark that times its writes. Throws
/// IoError when it cannot be loaded.
void load_image_writer();

/// Starts loading the image writer on a background thread and returns at
/// once, so that the load overlaps whatever the process does next (data set-up,
/// rendering) instead of delaying the first write_image(), which waits only
/// for what is left of it. A failure to load is reported by the first
/// write_image() (or load_image_writer()). A simulation calls it at its
/// set-up; the renderers do not start it themselves (a process that ends
/// while the load runs would exit inside the loader's libraries). Calling it
/// again does nothing; a load still running at exit is waited for.
void load_image_writer_in_background();

}  // namespace vismo
