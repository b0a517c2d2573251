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

namespace {

// What this rank passes, and the first thing wrong with it (empty: nothing).
LayerInfo layer_info(const Communicator& comm, const LayerContribution& mine, int width, int height,
                     CompositeOperator op, const CompositeOptions& options, std::string& error) {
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
  return info;
}

// Every rank's LayerInfo, after agreeing on errors; throws on every rank
// alike when a rank passed other sizes or options than rank 0.
std::vector<LayerInfo> agree_layer_infos(Communicator& comm, const LayerInfo& info, const std::string& error) {
  detail::ByteWriter w;
  w.put(info);
  const std::vector<ByteBuffer> all = agree_and_gather(comm, error, w.take());
  std::vector<LayerInfo> infos;
  for (int r = 0; r < comm.size(); ++r) {
    detail::ByteReader in(all[static_cast<std::size_t>(r)], "composite_layers");
    infos.push_back(in.get<LayerInfo>());
  }
  for (int r = 1; r < comm.size(); ++r) {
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
  return infos;
}

// The ranks front to back by their boxes for "over" (ranks without a box
// last), in rank order for depth.
std::vector<int> compositing_order(const std::vector<LayerInfo>& infos, CompositeOperator op, const Camera& camera) {
  const int p = static_cast<int>(infos.size());
  std::vector<int> rank_at;
  if (op != CompositeOperator::over) {
    for (int r = 0; r < p; ++r) rank_at.push_back(r);
    return rank_at;
  }
  std::vector<Box3> boxes;
  std::vector<int> ranks_with_box;
  for (int r = 0; r < p; ++r) {
    const LayerInfo& i = infos[static_cast<std::size_t>(r)];
    if (!i.has_box) continue;
    for (std::size_t k = 0; k < boxes.size(); ++k)
      if (boxes_overlap(boxes[k], i.box))
        throw InvalidArgument("ordered compositing: the boxes of rank " + std::to_string(ranks_with_box[k]) + " " +
                              box_string(boxes[k]) + " and rank " + std::to_string(r) + " " + box_string(i.box) +
                              " overlap; 'over' needs each rank's blocks to form a box disjoint from the "
                              "others' (depth compositing does not, for opaque scenes)");
    boxes.push_back(i.box);
    ranks_with_box.push_back(r);
  }
  for (std::size_t k : detail::visibility_order(boxes, camera)) rank_at.push_back(ranks_with_box[k]);
  for (int r = 0; r < p; ++r)
    if (!infos[static_cast<std::size_t>(r)].has_box) rank_at.push_back(r);
  return rank_at;
}

// The group the strategies exchange in: order, positions, bounds in the region.
detail::CompositeGroup composite_group(Communicator& comm, CompositeOperator op, const std::vector<LayerInfo>& infos,
                                       PixelRect region, const Camera& camera, CompositeStats& stats) {
  detail::CompositeGroup group;
  group.comm = &comm;
  group.op = op;
  group.stats = &stats;
  group.pixels = region.area();
  group.region_width = std::max(1, region.x1 - region.x0);
  group.rank_at = compositing_order(infos, op, camera);
  for (int pos = 0; pos < comm.size(); ++pos) {
    const int r = group.rank_at[static_cast<std::size_t>(pos)];
    if (r == comm.rank()) group.position = pos;
    PixelRect b = infos[static_cast<std::size_t>(r)].bounds;
    if (!b.empty()) b = {b.x0 - region.x0, b.y0 - region.y0, b.x1 - region.x0, b.y1 - region.y0};
    group.bounds_at.push_back(b);
  }
  return group;
}

// The final gather of the shares (which partition the region) into the
// image, on the ranks that receive it (reusing this rank's `layer`).
Image gather_shares(Communicator& comm, const detail::SparseImage& share, PixelRect region, Image layer, int width,
                    int height, const CompositeOptions& options, CompositeStats& stats) {
  ByteBuffer message = detail::serialize_sparse_image(share);
  if (comm.rank() != options.image_rank || options.image_on_every_rank) {
    stats.bytes_sent += message.size();
    stats.gather_bytes_sent += message.size();
    stats.messages_sent += 1;
    stats.active_pixels_sent += share.active_count();
  }
  const std::vector<ByteBuffer> shares =
      options.image_on_every_rank ? comm.allgather(message) : comm.gather(message, options.image_rank);
  if (comm.rank() != options.image_rank && !options.image_on_every_rank) return Image();
  // Where the composite is inactive every layer was, this one too
  // (compositing keeps any active pixel active), so only the active pixels
  // need writing; outside the region it is empty.
  Image out = layer.width() != 0 ? std::move(layer) : Image(width, height);
  for (std::size_t r = 0; r < shares.size(); ++r) {
    try {
      decode_into(detail::deserialize_sparse_image(shares[r]), region, out, false);
    } catch (const Error& e) {
      throw Error("compositing: final share of rank " + std::to_string(r) + ": " + e.what());
    }
  }
  return out;
}

}  // namespace

Image composite_layers(Communicator& comm, LayerContribution mine, const Camera& camera, int width, int height,
                       CompositeOperator op, const CompositeOptions& options, CompositeStats* stats_out) {
  const Clock::time_point t_start = Clock::now();
  CompositeStats stats;
  stats.op = op;
  // Agree on sizes and options, and learn every rank's rectangle and box.
  std::string error;
  const LayerInfo info = layer_info(comm, mine, width, height, op, options, error);
  const std::vector<LayerInfo> infos = agree_layer_infos(comm, info, error);
  PixelRect region;
  for (const LayerInfo& i : infos) region = detail::union_rect(region, i.bounds);
  stats.region = region;
  const int p = comm.size();
  stats.strategy = options.strategy == CompositeStrategy::automatic ? default_composite_strategy(p) : options.strategy;
  if (p == 1) {
    // Nothing to exchange: the layer is the image (empty outside its bounds).
    Image out = mine.layer.width() != 0 ? std::move(mine.layer) : Image(width, height);
    stats.seconds = seconds_since(t_start);
    if (stats_out) *stats_out = stats;
    return out;
  }
  const detail::CompositeGroup group = composite_group(comm, op, infos, region, camera, stats);

  const Clock::time_point t_exchange = Clock::now();
  detail::SparseImage local(0, region.area());
  if (mine.layer.width() != 0) local = detail::encode_layer(mine.layer, region, info.bounds);
  else local.fill_rest_inactive();
  // A rank that does not receive the image needs its layer no longer: its
  // pages go back to the block cache before the exchange's buffers are taken.
  if (comm.rank() != options.image_rank && !options.image_on_every_rank) mine.layer = Image();
  detail::SparseImage share;
  switch (stats.strategy) {
    case CompositeStrategy::binary_swap: share = detail::binary_swap(group, std::move(local)); break;
    case CompositeStrategy::direct_send: share = detail::direct_send(group, std::move(local)); break;
    case CompositeStrategy::radix_k:
    case CompositeStrategy::automatic: share = detail::radix_k(group, std::move(local), options.radix_k); break;
  }
  stats.exchange_seconds = seconds_since(t_exchange);

  const Clock::time_point t_gather = Clock::now();
  Image out = gather_shares(comm, share, region, std::move(mine.layer), width, height, options, stats);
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
