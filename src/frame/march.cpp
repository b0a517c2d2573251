// Ray casting of a frame: tiles on worker threads, each worker's batch
// persisting across the tiles it takes within a block, and the stage times
// and counters the workers gathered.
#include "frame/march.hpp"

#include <atomic>
#include <memory>
#include <variant>
#include <vector>

#include "frame/queue.hpp"
#include "hit_polish.hpp"
#include "thread_count.hpp"
#include "vismo/detail/marcher.hpp"
#include "vismo/detail/ticks.hpp"

namespace vismo::detail {
namespace {

// What one worker thread spent, in seconds of its own time.
struct WorkerTimes {
  double ray_queue = 0;
  double marching = 0;  // includes compaction
  std::uint64_t marching_ticks = 0;
  std::uint64_t rays_queued = 0;
  MarchCounters counters;
};

// One marcher per worker thread, of the kind the plan chose.
std::vector<std::unique_ptr<Marcher>> make_marchers(const FramePlan& plan) {
  std::vector<std::unique_ptr<Marcher>> marchers;
  if (!plan.marches) return marchers;
  const MarchKind kind = plan.mixed ? MarchKind::mixed_scene : MarchKind::isosurfaces;
  for (int t = 0; t < plan.threads; ++t) marchers.push_back(plan.backend->make_marcher(plan.batch_size, kind));
  return marchers;
}

template <class T>
BlockMarch<T> block_march(const PreparedBlock& block, const SceneGrids<T>& grids) {
  return {&grids, &block.active, &block.params};
}

// Marches `queue` from its start into `sink` with `marcher`.
void march_queue(Marcher& marcher, const PreparedBlock& block, const RayQueue& queue, const PixelSink& sink,
                 bool drain, WorkerTimes& times) {
  std::size_t next = 0;
  const FrameClock::time_point m0 = FrameClock::now();
  const std::uint64_t k0 = ticks();
  std::visit(
      [&](const auto& grids) {
        marcher.march(block_march(block, grids), queue, next, sink, drain, times.counters);
      },
      block.grids);
  times.marching_ticks += ticks() - k0;
  times.marching += seconds_since(m0);
}

// The screen tiles of one block's footprint, taken dynamically by however
// many workers start; each queues a tile and marches it, and drains its
// batch when the tiles are gone.
void march_block(const FramePlan& plan, const std::vector<std::unique_ptr<Marcher>>& marchers, const PreparedBlock& block,
                 const CellFootprints& footprints, PixelRect footprint, const float* opacity,
                 const float* clip_depth, const PixelSink& sink, std::vector<WorkerTimes>& worker_times) {
  const int tx0 = footprint.x0 / kTileWidth, tx1 = (footprint.x1 - 1) / kTileWidth + 1;
  const int ty0 = footprint.y0 / kTileHeight, ty1 = (footprint.y1 - 1) / kTileHeight + 1;
  const int tile_count = (tx1 - tx0) * (ty1 - ty0);
  std::atomic<int> next_tile{0};
  run_workers(plan.threads, [&](int thread_index) {
    const std::size_t worker = static_cast<std::size_t>(thread_index);
    WorkerTimes& times = worker_times[worker];
    RayQueue queue;
    queue.reserve(static_cast<std::size_t>(kTileWidth) * kTileHeight);
    std::vector<float> tile_bounds;
    for (int tile = next_tile++; tile < tile_count; tile = next_tile++) {
      const int tx = tx0 + tile % (tx1 - tx0), ty = ty0 + tile / (tx1 - tx0);
      const PixelRect rect = intersect(
          footprint, PixelRect{tx * kTileWidth, ty * kTileHeight, (tx + 1) * kTileWidth, (ty + 1) * kTileHeight});
      const FrameClock::time_point q0 = FrameClock::now();
      const bool queued = queue_tile(plan, block, footprints, static_cast<std::size_t>(tile), rect, opacity,
                                     clip_depth, tile_bounds, queue);
      times.ray_queue += seconds_since(q0);
      if (!queued) continue;
      times.rays_queued += queue.size();
      times.counters.walk.add(queue.walk);
      march_queue(*marchers[worker], block, queue, sink, false, times);
    }
    queue.clear();
    march_queue(*marchers[worker], block, queue, sink, true, times);
  });
}

// The workers' times as stage times (averaged over the threads, so that the
// stages add up to about the total) and their counters summed.
void add_worker_times(const std::vector<WorkerTimes>& worker_times, int threads, RenderStats& stats) {
  for (const WorkerTimes& w : worker_times) {
    stats.stages.ray_queue += w.ray_queue / threads;
    const double compaction =
        w.marching_ticks == 0 ? 0.0
                              : w.marching * static_cast<double>(w.counters.compaction_ticks) /
                                    static_cast<double>(w.marching_ticks);
    stats.stages.compaction += compaction / threads;
    stats.stages.ray_casting += (w.marching - compaction) / threads;
    stats.batch_steps += w.counters.batch_steps;
    stats.lane_steps += w.counters.lane_steps;
    stats.samples += w.counters.samples;
    stats.hits += w.counters.hits;
    stats.walk.add(w.counters.walk);
    stats.rays_queued += w.rays_queued;
  }
}

}  // namespace

void march_blocks(const FramePlan& plan, const SurveyedBlocks& survey, const float* clip_depth, Image& image,
                  RenderStats& stats) {
  const Scene& scene = plan.scene;
  const std::vector<std::unique_ptr<Marcher>> marchers = make_marchers(plan);
  std::vector<WorkerTimes> worker_times(static_cast<std::size_t>(plan.threads));
  const PixelSink sink{image.rgba(), image.depth(), image.has_normals() ? image.normals() : nullptr};
  CellFootprints footprints;
  double binning_seconds = 0;
  // Until a block is drawn the image is empty (slices are blended under
  // afterwards): no pixel is opaque yet, and the queue need not read alpha
  // (a cache miss per pixel).
  bool nearer_blocks_drawn = false;
  // HitArithmetic::float64: each block's first hits, solved again in double
  // before later blocks (and the slices) are drawn.
  FirstHitPolish polish(plan.blocks, scene, plan.camera, clip_depth, image, plan.threads);
  for (std::size_t block_index : survey.order) {
    const PreparedBlock& block = survey.blocks[block_index];
    if (block.active_count == 0) continue;
    const PixelRect footprint = screen_footprint(plan.camera, scene.width, scene.height, block.frame.box);
    if (footprint.empty()) continue;
    const FrameClock::time_point bin_start = FrameClock::now();
    const int tx0 = footprint.x0 / kTileWidth, ty0 = footprint.y0 / kTileHeight;
    bin_active_footprints(block, plan.camera, scene.width, scene.height, tx0, ty0,
                          (footprint.x1 - 1) / kTileWidth + 1 - tx0, (footprint.y1 - 1) / kTileHeight + 1 - ty0,
                          plan.threads, footprints);
    binning_seconds += seconds_since(bin_start);
    march_block(plan, marchers, block, footprints, footprint, nearer_blocks_drawn ? image.rgba() : nullptr,
                clip_depth, sink, worker_times);
    nearer_blocks_drawn = true;
    polish.after_block(block_index, footprint);
  }
  stats.stages.ray_queue = binning_seconds;
  stats.stages.ray_casting = polish.seconds();
  add_worker_times(worker_times, plan.threads, stats);
}

}  // namespace vismo::detail
