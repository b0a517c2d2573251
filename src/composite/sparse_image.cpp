// Encoding layers into run-length sparse images, cutting them into pieces,
// putting them on the wire and writing them back into dense images.
#include "vismo/detail/sparse_image.hpp"

#include <algorithm>
#include <string>

#include "wire.hpp"

namespace vismo::detail {
namespace {

constexpr std::uint32_t kSparseMagic = 0x56534931;  // "VSI1"

// Visits each row segment of `count` pixels starting at region pixel
// `start`: fn(image_index, count_in_row).
template <class Fn>
void for_each_row_segment(PixelRect region, int image_width, std::int64_t start, std::int64_t count, Fn&& fn) {
  const std::int64_t w = region.x1 - region.x0;
  while (count > 0) {
    const std::int64_t row = start / w, col = start % w;
    const std::int64_t n = std::min(count, w - col);
    const std::size_t index = static_cast<std::size_t>(region.y0 + row) * static_cast<std::size_t>(image_width) +
                              static_cast<std::size_t>(region.x0 + col);
    fn(index, n);
    start += n;
    count -= n;
  }
}

}  // namespace

SparseImage::SparseImage(std::int64_t begin, std::int64_t size) : begin_(begin), size_(size) {
  if (begin < 0 || size < 0)
    throw InvalidArgument("sparse image: negative range [" + std::to_string(begin) + ", +" + std::to_string(size) +
                          ")");
  if (size >= (std::int64_t{1} << 32))
    throw InvalidArgument("sparse image: " + std::to_string(size) + " pixels exceed 2^32 - 1");
}

void SparseImage::append_inactive(std::int64_t count) {
  if (count <= 0) return;
  if (filled_ + count > size_) throw InvalidArgument("sparse image: appending past the end of the range");
  filled_ += count;
  // runs_ has odd length when the last run is an inactive one.
  if (runs_.size() % 2 == 1) runs_.back() += static_cast<std::uint32_t>(count);
  else runs_.push_back(static_cast<std::uint32_t>(count));
}

void SparseImage::append_active(const LayerPixel& pixel) { append_active(&pixel, 1); }

void SparseImage::append_active(const LayerPixel* pixels, std::int64_t count) {
  if (count <= 0) return;
  std::copy(pixels, pixels + count, append_active_slots(count));
}

LayerPixel* SparseImage::append_active_slots(std::int64_t count) {
  if (count < 0 || filled_ + count > size_)
    throw InvalidArgument("sparse image: appending past the end of the range");
  if (count == 0) return pixels_.data() + pixels_.size();
  filled_ += count;
  if (runs_.size() % 2 == 0) runs_.back() += static_cast<std::uint32_t>(count);
  else runs_.push_back(static_cast<std::uint32_t>(count));
  const std::size_t at = pixels_.size();
  pixels_.resize(at + static_cast<std::size_t>(count));
  return pixels_.data() + at;
}

std::size_t SparseImage::message_bytes() const {
  return sizeof(std::uint32_t) + 4 * sizeof(std::int64_t) + runs_.size() * sizeof(std::uint32_t) +
         pixels_.size() * sizeof(LayerPixel);
}

SparseImage encode_layer(const Image& layer, PixelRect region, PixelRect active_bounds) {
  if (region.empty()) return SparseImage(0, 0);
  if (region.x0 < 0 || region.y0 < 0 || region.x1 > layer.width() || region.y1 > layer.height())
    throw InvalidArgument("encode_layer: region lies outside the " + std::to_string(layer.width()) + "x" +
                          std::to_string(layer.height()) + " layer");
  SparseImage out(0, region.area());
  const PixelRect b = intersect(active_bounds, region);
  if (b.empty()) {
    out.fill_rest_inactive();
    return out;
  }
  const std::int64_t w = region.x1 - region.x0;
  const float* rgba = layer.rgba();
  const float* depth = layer.depth();
  // Room for every pixel of the bounds: one allocation, no regrowth; the
  // untouched rest costs no page faults, and the block is reused next frame.
  out.reserve_active(static_cast<std::size_t>(b.area()));
  out.append_inactive(std::int64_t{b.y0 - region.y0} * w);
  for (int y = b.y0; y < b.y1; ++y) {
    out.append_inactive(b.x0 - region.x0);
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(layer.width());
    const float* rgba_row = rgba + 4 * row;
    const float* depth_row = depth + row;
    int x = b.x0;
    while (x < b.x1) {
      // An inactive stretch, then an active one copied in one go.
      int start = x;
      while (x < b.x1 && !is_active(rgba_row[4 * x + 3], depth_row[x])) ++x;
      out.append_inactive(x - start);
      start = x;
      while (x < b.x1 && is_active(rgba_row[4 * x + 3], depth_row[x])) ++x;
      LayerPixel* dst = out.append_active_slots(x - start);
      for (int i = start; i < x; ++i, ++dst)
        *dst = LayerPixel{rgba_row[4 * i], rgba_row[4 * i + 1], rgba_row[4 * i + 2], rgba_row[4 * i + 3],
                          depth_row[i]};
    }
    out.append_inactive(region.x1 - b.x1);
  }
  out.fill_rest_inactive();
  return out;
}

void decode_into(const SparseImage& piece, PixelRect region, Image& image, bool clear_inactive) {
  if (piece.size() == 0) return;
  if (piece.end() > region.area() || region.x0 < 0 || region.y0 < 0 || region.x1 > image.width() ||
      region.y1 > image.height())
    throw InvalidArgument("decode_into: the piece does not fit its region of the " + std::to_string(image.width()) +
                          "x" + std::to_string(image.height()) + " image");
  float* rgba = image.rgba();
  float* depth = image.depth();
  const LayerPixel* src = piece.pixels().data();
  std::int64_t at = piece.begin();
  const std::vector<std::uint32_t>& runs = piece.runs();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::int64_t n = runs[k];
    if (k % 2 == 0) {
      if (clear_inactive)
        for_each_row_segment(region, image.width(), at, n, [&](std::size_t index, std::int64_t count) {
          std::fill(rgba + 4 * index, rgba + 4 * (index + static_cast<std::size_t>(count)), 0.0f);
          std::fill(depth + index, depth + index + static_cast<std::size_t>(count),
                    std::numeric_limits<float>::infinity());
        });
    } else {
      for_each_row_segment(region, image.width(), at, n, [&](std::size_t index, std::int64_t count) {
        for (std::int64_t i = 0; i < count; ++i, ++src) {
          const std::size_t p = index + static_cast<std::size_t>(i);
          rgba[4 * p] = src->r;
          rgba[4 * p + 1] = src->g;
          rgba[4 * p + 2] = src->b;
          rgba[4 * p + 3] = src->a;
          depth[p] = src->depth;
        }
      });
    }
    at += n;
  }
}

std::vector<SparseImage> split_sparse_image(const SparseImage& image, const std::vector<std::int64_t>& cuts) {
  std::vector<SparseImage> parts;
  parts.reserve(cuts.size() + 1);
  std::int64_t previous = image.begin();
  for (std::int64_t c : cuts) {
    if (c < previous || c > image.end())
      throw InvalidArgument("split_sparse_image: cut " + std::to_string(c) + " outside [" + std::to_string(previous) +
                            ", " + std::to_string(image.end()) + "]");
    parts.emplace_back(previous, c - previous);
    previous = c;
  }
  parts.emplace_back(previous, image.end() - previous);

  const std::vector<std::uint32_t>& runs = image.runs();
  {
    // Exact room per part first, so that filling never reallocates.
    std::vector<std::size_t> active(parts.size(), 0);
    std::int64_t at = image.begin();
    std::size_t part = 0;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      std::int64_t n = runs[k];
      while (n > 0) {
        while (at >= parts[part].end()) ++part;
        const std::int64_t take = std::min(n, parts[part].end() - at);
        if (k % 2 == 1) active[part] += static_cast<std::size_t>(take);
        at += take;
        n -= take;
      }
    }
    for (std::size_t i = 0; i < parts.size(); ++i) parts[i].reserve_active(active[i]);
  }
  const LayerPixel* src = image.pixels().data();
  std::size_t part = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::int64_t n = runs[k];
    const bool active = k % 2 == 1;
    while (n > 0) {
      while (parts[part].filled() == parts[part].size()) ++part;
      const std::int64_t take = std::min(n, parts[part].size() - parts[part].filled());
      if (active) {
        parts[part].append_active(src, take);
        src += take;
      } else {
        parts[part].append_inactive(take);
      }
      n -= take;
    }
  }
  return parts;
}

ByteBuffer serialize_sparse_image(const SparseImage& image) {
  detail::ByteWriter w;
  w.reserve(image.message_bytes());
  w.put(kSparseMagic);
  w.put<std::int64_t>(image.begin());
  w.put<std::int64_t>(image.size());
  w.put<std::int64_t>(static_cast<std::int64_t>(image.runs().size()));
  w.put<std::int64_t>(static_cast<std::int64_t>(image.active_count()));
  w.put_bytes(image.runs().data(), image.runs().size() * sizeof(std::uint32_t));
  w.put_bytes(image.pixels().data(), image.active_count() * sizeof(LayerPixel));
  return w.take();
}

SparseImage deserialize_sparse_image(const ByteBuffer& message) {
  detail::ByteReader in(message, "sparse image");
  if (in.get<std::uint32_t>() != kSparseMagic) throw Error("sparse image: message is not a vismo sparse image");
  const std::int64_t begin = in.get<std::int64_t>();
  const std::int64_t size = in.get<std::int64_t>();
  const std::int64_t run_count = in.get<std::int64_t>();
  const std::int64_t active = in.get<std::int64_t>();
  if (run_count < 1 || active < 0 ||
      static_cast<std::uint64_t>(run_count) * sizeof(std::uint32_t) + static_cast<std::uint64_t>(active) * sizeof(LayerPixel) !=
          in.remaining())
    throw Error("sparse image: inconsistent header (" + std::to_string(run_count) + " runs, " +
                std::to_string(active) + " active pixels, " + std::to_string(in.remaining()) + " bytes left)");
  SparseImage image(begin, size);
  image.runs_.resize(static_cast<std::size_t>(run_count));
  in.get_bytes(image.runs_.data(), image.runs_.size() * sizeof(std::uint32_t));
  image.pixels_.resize(static_cast<std::size_t>(active));
  in.get_bytes(image.pixels_.data(), image.pixels_.size() * sizeof(LayerPixel));
  std::int64_t total = 0, active_total = 0;
  for (std::size_t k = 0; k < image.runs_.size(); ++k) {
    total += image.runs_[k];
    if (k % 2 == 1) active_total += image.runs_[k];
  }
  if (total != size || active_total != active)
    throw Error("sparse image: runs cover " + std::to_string(total) + " pixels (" + std::to_string(active_total) +
                " active) but the header says " + std::to_string(size) + " (" + std::to_string(active) + ")");
  image.filled_ = size;
  return image;
}

}  // namespace vismo::detail
