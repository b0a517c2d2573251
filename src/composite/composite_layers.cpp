// Compositing every rank's layer: agree on the region and order, encode the
// layer sparse, run the chosen strategy, gather the shares on the root.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>

#include "box_overlap.hpp"
#include "strategies.hpp"
#include "vismo/detail/visibility.hpp"
#include "wire.hpp"

namespace vismo {
namespace {

using detail::box_string;
using detail::boxes_overlap;
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

PixelRect union_rect(PixelRect a, PixelRect b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

// What every rank must agree on, and what each rank contributes.
struct LayerInfo {
  std::int32_t width = 0, height = 0;
  std::int32_t op = 0, strategy = 0, radix_k = 0, on_every_rank = 0, image_rank = 0;
  PixelRect bounds;
  std::uint8_t has_box = 0;
  Box3 box{};
};

}  // namespace

CompositeStrategy default_composite_strategy(int ranks) {
  // Measured (docs/performance.md, "Compositing against rank count"): radix-k
  // with k = 4 was fastest at 4 and 8 ranks and within noise of the others
  // at 2, where all three exchange the same halves in one round.
  (void)ranks;
  return CompositeStrategy::radix_k;
}

Image composite_layers(Communicator& comm, LayerContribution mine, const Camera& camera, int width, int height,
                       CompositeOperator op, const CompositeOptions& options, CompositeStats* stats_out) {
  const Clock::time_point t_start = Clock::now();
  CompositeStats stats;
  stats.op = op;

  // Agree on sizes and options, and learn every rank's rectangle and box.
  std::string error;
  LayerInfo info;
  info.width = width;
  info.height = height;
  info.op = static_cast<std::int32_t>(op);
  info.strategy = static_cast<std::int32_t>(options.strategy);
  info.radix_k = options.radix_k;
  info.on_every_rank = options.image_on_every_rank ? 1 : 0;
  info.image_rank = options.image_rank;
  const PixelRect full{0, 0, width, height};
  info.bounds = intersect(mine.bounds, full);
  if (info.bounds.empty()) info.bounds = PixelRect{};
  info.has_box = mine.box ? 1 : 0;
  if (mine.box) info.box = *mine.box;
  if (width <= 0 || height <= 0)
    error = "composite_layers: image size must be positive, got " + std::to_string(width) + "x" +
            std::to_string(height);
  else if (mine.layer.width() != 0 && (mine.layer.width() != width || mine.layer.height() != height))
    error = "composite_layers: the layer is " + std::to_string(mine.layer.width()) + "x" +
            std::to_string(mine.layer.height()) + ", the image " + std::to_string(width) + "x" +
            std::to_string(height);
  else if (options.radix_k < 2 || options.radix_k > 64)
    error = "composite options.radix_k must lie in [2, 64], got " + std::to_string(options.radix_k);
  else if (options.image_rank < 0 || options.image_rank >= comm.size())
    error = "composite options.image_rank must lie in [0, " + std::to_string(comm.size()) + "), got " +
            std::to_string(options.image_rank);
  detail::ByteWriter w;
  w.put(info);
  const std::vector<ByteBuffer> all = agree_and_gather(comm, error, w.take());
  const int p = comm.size();
  std::vector<LayerInfo> infos;
  for (int r = 0; r < p; ++r) {
    detail::ByteReader in(all[static_cast<std::size_t>(r)], "composite_layers");
    infos.push_back(in.get<LayerInfo>());
  }
  for (int r = 1; r < p; ++r) {
    const LayerInfo& a = infos[0];
    const LayerInfo& b = infos[static_cast<std::size_t>(r)];
    if (a.width != b.width || a.height != b.height || a.op != b.op || a.strategy != b.strategy ||
        a.radix_k != b.radix_k || a.on_every_rank != b.on_every_rank || a.image_rank != b.image_rank)
      throw InvalidArgument("composite_layers: rank " + std::to_string(r) + " passed " + std::to_string(b.width) +
                            "x" + std::to_string(b.height) + ", operator " + std::to_string(b.op) + ", strategy " +
                            std::to_string(b.strategy) + ", radix_k " + std::to_string(b.radix_k) +
                            " where rank 0 passed " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                            ", operator " + std::to_string(a.op) + ", strategy " + std::to_string(a.strategy) +
                            ", radix_k " + std::to_string(a.radix_k) + "; every rank must pass the same");
  }

  PixelRect region;
  for (const LayerInfo& i : infos) region = union_rect(region, i.bounds);
  stats.region = region;
  stats.strategy = options.strategy == CompositeStrategy::automatic ? default_composite_strategy(p) : options.strategy;

  const bool receives_image = comm.rank() == options.image_rank || options.image_on_every_rank;
  if (p == 1) {
    // Nothing to exchange: the layer is the image (empty outside its bounds).
    Image out = mine.layer.width() != 0 ? std::move(mine.layer) : Image(width, height);
    stats.seconds = seconds_since(t_start);
    if (stats_out) *stats_out = stats;
    return out;
  }

  // Order: front to back by the rank boxes for "over"; rank order for depth.
  detail::CompositeGroup group;
  group.comm = &comm;
  group.op = op;
  group.stats = &stats;
  group.pixels = region.area();
  group.region_width = std::max(1, region.x1 - region.x0);
  if (op == CompositeOperator::over) {
    std::vector<Box3> boxes;
    std::vector<int> ranks_with_box;
    for (int r = 0; r < p; ++r) {
      const LayerInfo& i = infos[static_cast<std::size_t>(r)];
      if (!i.has_box) continue;
      for (std::size_t k = 0; k < boxes.size(); ++k)
        if (boxes_overlap(boxes[k], i.box))
          throw InvalidArgument("ordered compositing: the boxes of rank " + std::to_string(ranks_with_box[k]) +
                                " " + box_string(boxes[k]) + " and rank " + std::to_string(r) + " " +
                                box_string(i.box) +
                                " overlap; 'over' needs each rank's blocks to form a box disjoint from the "
                                "others' (depth compositing does not, for opaque scenes)");
      boxes.push_back(i.box);
      ranks_with_box.push_back(r);
    }
    for (std::size_t k : detail::visibility_order(boxes, camera)) group.rank_at.push_back(ranks_with_box[k]);
    for (int r = 0; r < p; ++r)
      if (!infos[static_cast<std::size_t>(r)].has_box) group.rank_at.push_back(r);
  } else {
    for (int r = 0; r < p; ++r) group.rank_at.push_back(r);
  }
  for (int pos = 0; pos < p; ++pos) {
    const int r = group.rank_at[static_cast<std::size_t>(pos)];
    if (r == comm.rank()) group.position = pos;
    PixelRect b = infos[static_cast<std::size_t>(r)].bounds;
    if (!b.empty()) b = {b.x0 - region.x0, b.y0 - region.y0, b.x1 - region.x0, b.y1 - region.y0};
    group.bounds_at.push_back(b);
  }

  const Clock::time_point t_exchange = Clock::now();
  detail::SparseImage local(0, region.area());
  if (mine.layer.width() != 0) local = encode_layer(mine.layer, region, info.bounds);
  else local.fill_rest_inactive();
  detail::SparseImage share;
  switch (stats.strategy) {
    case CompositeStrategy::binary_swap: share = detail::binary_swap(group, std::move(local)); break;
    case CompositeStrategy::direct_send: share = detail::direct_send(group, std::move(local)); break;
    case CompositeStrategy::radix_k:
    case CompositeStrategy::automatic: share = detail::radix_k(group, std::move(local), options.radix_k); break;
  }
  stats.exchange_seconds = seconds_since(t_exchange);

  // Final gather of the shares (which partition the region).
  const Clock::time_point t_gather = Clock::now();
  ByteBuffer message = detail::serialize_sparse_image(share);
  if (comm.rank() != options.image_rank || options.image_on_every_rank) {
    stats.bytes_sent += message.size();
    stats.gather_bytes_sent += message.size();
    stats.messages_sent += 1;
    stats.active_pixels_sent += share.active_count();
  }
  const std::vector<ByteBuffer> shares =
      options.image_on_every_rank ? comm.allgather(message) : comm.gather(message, options.image_rank);
  Image out;
  if (receives_image) {
    // Reuse this rank's layer. Where the composite is inactive every layer
    // was, this one too (compositing keeps any active pixel active), so
    // only the active pixels need writing; outside the region it is empty.
    out = mine.layer.width() != 0 ? std::move(mine.layer) : Image(width, height);
    for (std::size_t r = 0; r < shares.size(); ++r) {
      try {
        decode_into(deserialize_sparse_image(shares[r]), region, out, false);
      } catch (const Error& e) {
        throw Error("compositing: final share of rank " + std::to_string(r) + ": " + e.what());
      }
    }
  }
  stats.gather_seconds = seconds_since(t_gather);
  stats.seconds = seconds_since(t_start);
  if (stats_out) *stats_out = stats;
  return out;
}

void release_composite_buffers() { detail::BlockCache::release(); }

const char* composite_strategy_name(CompositeStrategy strategy) {
  switch (strategy) {
    case CompositeStrategy::automatic: return "auto";
    case CompositeStrategy::binary_swap: return "binary-swap";
    case CompositeStrategy::radix_k: return "radix-k";
    case CompositeStrategy::direct_send: return "direct-send";
  }
  return "unknown";
}

CompositeStrategy parse_composite_strategy(const std::string& name) {
  for (CompositeStrategy s : {CompositeStrategy::automatic, CompositeStrategy::binary_swap, CompositeStrategy::radix_k,
                              CompositeStrategy::direct_send})
    if (name == composite_strategy_name(s)) return s;
  throw InvalidArgument("composite strategy: unknown '" + name +
                        "' (expected auto, binary-swap, radix-k or direct-send)");
}

const char* composite_operator_name(CompositeOperator op) {
  return op == CompositeOperator::depth ? "depth" : "over";
}

}  // namespace vismo
