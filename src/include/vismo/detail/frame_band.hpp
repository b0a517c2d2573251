// A band of a frame: a rectangle of whole image rows. A frame is rendered,
// composited and handed over band after band, so that only one band's float
// layer (20 bytes a pixel) is alive at a time; the plan and the survey are
// the frame's, shared by its bands.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "vismo/image.hpp"
#include "vismo/pixel_rect.hpp"

namespace vismo::detail {

/// Rows [y0, y1) of a width x height image. Its layer is an Image of
/// width x rows(); pixel p of the image is pixel p - first_pixel() there.
struct FrameBand {
  int width = 0, height = 0;  ///< the image's
  int y0 = 0, y1 = 0;

  int rows() const { return y1 - y0; }
  PixelRect rect() const { return {0, y0, width, y1}; }
  std::size_t first_pixel() const { return static_cast<std::size_t>(y0) * static_cast<std::size_t>(width); }
  bool whole() const { return y0 == 0 && y1 == height; }
  /// `r` (image coordinates) moved into the band's layer, rows from y0.
  PixelRect to_band(PixelRect r) const { return r.empty() ? r : PixelRect{r.x0, r.y0 - y0, r.x1, r.y1 - y0}; }
};

/// The bands of a width x height image, top to bottom, `band_rows` rows
/// each (the last may be shorter); 0 (or at least the height) is one band.
std::vector<FrameBand> frame_bands(int width, int height, int band_rows);

/// Copies the pixels of `layer` (band `band`'s layer: colour, depth and
/// normals when both have them) into their rows of `image`.
void place_band(const FrameBand& band, const Image& layer, Image& image);

/// What a frame does with each finished band of its image, top to bottom:
/// the band and its pixels (a width x rows() Image).
using BandConsumer = std::function<void(const FrameBand& band, Image pixels)>;

/// A BandConsumer that puts the bands together into one image (a single
/// band that is the whole image becomes it, uncopied).
class BandAssembly {
 public:
  void operator()(const FrameBand& band, Image pixels);
  /// The image so far (empty when no band came).
  Image take() { return std::move(image_); }

 private:
  Image image_;
};

}  // namespace vismo::detail
