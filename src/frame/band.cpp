// The bands of a frame, and a band's layer placed into the whole image.
#include "vismo/detail/frame_band.hpp"

#include <algorithm>
#include <cstring>

namespace vismo::detail {

std::vector<FrameBand> frame_bands(int width, int height, int band_rows) {
  const int rows = band_rows <= 0 ? height : std::min(band_rows, height);
  std::vector<FrameBand> bands;
  for (int y0 = 0; y0 < height; y0 += rows) bands.push_back({width, height, y0, std::min(height, y0 + rows)});
  return bands;
}

void place_band(const FrameBand& band, const Image& layer, Image& image) {
  const std::size_t first = band.first_pixel(), pixels = layer.pixel_count();
  std::memcpy(image.rgba() + 4 * first, layer.rgba(), 4 * pixels * sizeof(float));
  std::memcpy(image.depth() + first, layer.depth(), pixels * sizeof(float));
  if (layer.has_normals() && image.has_normals())
    std::memcpy(image.normals() + 3 * first, layer.normals(), 3 * pixels * sizeof(float));
}

void BandAssembly::operator()(const FrameBand& band, Image pixels) {
  if (band.whole()) {
    image_ = std::move(pixels);
    return;
  }
  if (image_.width() == 0) {
    // Made on the first band; each band then writes its rows.
    image_ = Image(band.width, band.height);
    if (pixels.has_normals()) image_.enable_normals();
  }
  place_band(band, pixels, image_);
}

}  // namespace vismo::detail
