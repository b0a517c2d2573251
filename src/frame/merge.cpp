// Statistics of a distributed frame, from every rank's layer.
#include "frame/merge.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "composite/wire.hpp"

namespace vismo::detail {
namespace {

// Per-rank render statistics as they travel.
struct WireStats {
  double block_survey, ray_queue, ray_casting, compaction, slices, volume_gradient, ghost_layers;
  std::uint64_t rays_queued, batch_steps, lane_steps, samples, hits, slice_pixels, ghost_nodes_fetched;
  WalkCounters walk;
  std::int32_t blocks, threads, batch_size, block_size;
  float step, volume_step;
};

ByteBuffer stats_message(const RenderStats& ls, std::size_t blocks) {
  const WireStats wire{ls.stages.block_survey,
                       ls.stages.ray_queue,
                       ls.stages.ray_casting,
                       ls.stages.compaction,
                       ls.stages.slices,
                       ls.stages.volume_gradient,
                       ls.stages.ghost_layers,
                       ls.rays_queued,
                       ls.batch_steps,
                       ls.lane_steps,
                       ls.samples,
                       ls.hits,
                       ls.slice_pixels,
                       ls.ghost_nodes_fetched,
                       ls.walk,
                       static_cast<std::int32_t>(blocks),
                       ls.threads,
                       ls.batch_size,
                       ls.block_size,
                       ls.step,
                       ls.volume_step};
  ByteWriter out;
  out.put(wire);
  out.put_string(ls.backend);
  out.put_string(ls.simd_target);
  return out.take();
}

// One rank's statistics added to the frame's.
void add_rank(const WireStats& s, const std::string& backend, const std::string& simd, RenderStats& stats) {
  stats.stages.block_survey = std::max(stats.stages.block_survey, s.block_survey);
  stats.stages.ray_queue = std::max(stats.stages.ray_queue, s.ray_queue);
  stats.stages.ray_casting = std::max(stats.stages.ray_casting, s.ray_casting);
  stats.stages.compaction = std::max(stats.stages.compaction, s.compaction);
  stats.stages.slices = std::max(stats.stages.slices, s.slices);
  stats.stages.volume_gradient = std::max(stats.stages.volume_gradient, s.volume_gradient);
  stats.stages.ghost_layers = std::max(stats.stages.ghost_layers, s.ghost_layers);
  stats.slice_pixels += s.slice_pixels;
  stats.ghost_nodes_fetched += s.ghost_nodes_fetched;
  stats.rays_queued += s.rays_queued;
  stats.batch_steps += s.batch_steps;
  stats.lane_steps += s.lane_steps;
  stats.samples += s.samples;
  stats.hits += s.hits;
  stats.walk.add(s.walk);
  stats.blocks += s.blocks;
  stats.threads = std::max(stats.threads, s.threads);
  stats.step = std::max(stats.step, s.step);
  stats.volume_step = std::max(stats.volume_step, s.volume_step);
  stats.block_size = std::max(stats.block_size, s.block_size);
  stats.threads_per_rank.push_back(s.threads);
  if (s.blocks > 0 && stats.backend.empty()) {
    stats.backend = backend;
    stats.simd_target = simd;
    stats.batch_size = s.batch_size;
  }
}

}  // namespace

RenderStats merge_rank_stats(Communicator& comm, const std::string& error, const RenderStats& local,
                             std::size_t blocks) {
  const std::vector<ByteBuffer> messages = agree_and_gather(comm, error, stats_message(local, blocks));
  RenderStats stats;
  for (int r = 0; r < comm.size(); ++r) {
    ByteReader in(messages[static_cast<std::size_t>(r)], "render_distributed statistics");
    const WireStats s = in.get<WireStats>();
    const std::string backend = in.get_string(), simd = in.get_string();
    add_rank(s, backend, simd, stats);
  }
  stats.ranks = comm.size();
  return stats;
}

}  // namespace vismo::detail
