// Run-length encoded layers: what compositing sends between ranks, so that
// empty pixels, empty regions and empty ranks cost almost nothing (IceT's
// sparse images).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "vismo/communicator.hpp"
#include "vismo/image.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace vismo::detail {

/// One pixel of a layer as compositing moves it: premultiplied linear RGBA
/// and depth (world distance, +inf where nothing was hit).
struct LayerPixel {
  float r = 0, g = 0, b = 0, a = 0;
  float depth = std::numeric_limits<float>::infinity();
};
static_assert(sizeof(LayerPixel) == 5 * sizeof(float), "LayerPixel is sent as 5 packed floats");

/// A pixel is active when it shows anything: alpha > 0 or a finite depth.
/// Inactive pixels are (0, 0, 0, 0, +inf) and are stored only as run lengths.
inline bool is_active(float alpha, float depth) {
  return alpha != 0.0f || depth != std::numeric_limits<float>::infinity();
}

/// A range [begin, begin + size) of the pixels of a compositing region,
/// numbered row-major inside the region. Runs alternate inactive and active
/// lengths, starting with an inactive one (possibly 0); the active pixels'
/// values are stored in order.
class SparseImage {
 public:
  /// Empty range.
  SparseImage() = default;
  /// `size` inactive pixels starting at `begin`. Throws InvalidArgument for a
  /// negative begin or size, or a size of 2^32 pixels or more.
  SparseImage(std::int64_t begin, std::int64_t size);

  std::int64_t begin() const { return begin_; }
  std::int64_t end() const { return begin_ + size_; }
  std::int64_t size() const { return size_; }
  /// Pixels appended so far (equals size() once the image is complete).
  std::int64_t filled() const { return filled_; }
  std::size_t active_count() const { return pixels_.size(); }
  const std::vector<std::uint32_t>& runs() const { return runs_; }
  using PixelVector = std::vector<LayerPixel, detail::CachedAllocator<LayerPixel>>;
  const PixelVector& pixels() const { return pixels_; }

  /// Builders: append pixels at the end of what is filled so far.
  void append_inactive(std::int64_t count);
  void append_active(const LayerPixel& pixel);
  void append_active(const LayerPixel* pixels, std::int64_t count);
  /// Appends `count` active pixels and returns their storage for the caller
  /// to fill (valid until the next append).
  LayerPixel* append_active_slots(std::int64_t count);
  /// Room for this many active pixels, so that appending never reallocates.
  void reserve_active(std::size_t count) { pixels_.reserve(count); }
  /// Marks every pixel not yet appended inactive.
  void fill_rest_inactive() { append_inactive(size_ - filled_); }

  /// Bytes this image takes as a message.
  std::size_t message_bytes() const;

 private:
  friend SparseImage deserialize_sparse_image(const ByteBuffer& message);
  std::int64_t begin_ = 0, size_ = 0, filled_ = 0;
  std::vector<std::uint32_t> runs_{0};
  PixelVector pixels_;
};

/// Encodes the pixels of `region` (image pixel rectangle) of `layer` as one
/// SparseImage over [0, region.area()). Only pixels inside `active_bounds`
/// are read; every other pixel of the region is taken as inactive, so a
/// rank's screen bounding rectangle makes encoding cost follow its footprint.
SparseImage encode_layer(const Image& layer, PixelRect region, PixelRect active_bounds);

/// Writes the pixels of `piece` into `image`, where piece pixel i is pixel
/// i of `region` in row-major order. Inactive pixels are cleared to
/// (0, 0, 0, 0, +inf) when `clear_inactive`, else left as they are.
void decode_into(const SparseImage& piece, PixelRect region, Image& image, bool clear_inactive);

/// Cuts `image` at the given absolute pixel positions (ascending, inside
/// [begin, end]) into cuts.size() + 1 consecutive pieces.
std::vector<SparseImage> split_sparse_image(const SparseImage& image, const std::vector<std::int64_t>& cuts);

/// A self-describing message, and back. deserialize throws Error for a
/// message that is truncated or inconsistent.
ByteBuffer serialize_sparse_image(const SparseImage& image);
SparseImage deserialize_sparse_image(const ByteBuffer& message);

}  // namespace vismo::detail
