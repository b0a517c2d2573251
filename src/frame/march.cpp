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

// The screen tiles of `rect` (a block's footprint within a band), taken
// dynamically by however many workers start; each queues a tile and
// marches it, and drains its batch when the tiles are gone. Tiles keep
// their place in the image's grid of tiles, so a band's rays are the
// frame's; `bins` are the block's cells binned over the tiles from
// (tx0, ty0), tiles_x wide.
struct TileGrid {
  const CellFootprints* bins;
  int tx0, ty0, tiles_x;
};

void march_block(const FramePlan& plan, const std::vector<std::unique_ptr<Marcher>>& marchers, const PreparedBlock& block,
                 const TileGrid& grid, PixelRect rect, const float* opacity, const float* clip_depth,
                 const PixelSink& sink, std::vector<WorkerTimes>& worker_times) {
  const int tx0 = rect.x0 / kTileWidth, tx1 = (rect.x1 - 1) / kTileWidth + 1;
  const int ty0 = rect.y0 / kTileHeight, ty1 = (rect.y1 - 1) / kTileHeight + 1;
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
      const PixelRect tile_rect = intersect(
          rect, PixelRect{tx * kTileWidth, ty * kTileHeight, (tx + 1) * kTileWidth, (ty + 1) * kTileHeight});
      const std::size_t bin = static_cast<std::size_t>(ty - grid.ty0) * static_cast<std::size_t>(grid.tiles_x) +
                              static_cast<std::size_t>(tx - grid.tx0);
      const FrameClock::time_point q0 = FrameClock::now();
      const bool queued = queue_tile(plan, block, *grid.bins, bin, tile_rect, opacity, clip_depth, sink.first_pixel,
                                     tile_bounds, queue);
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

FrameMarch::FrameMarch(const FramePlan& plan, const SurveyedBlocks& survey)
    : plan_(plan), survey_(survey), marchers_(make_marchers(plan)), binned_(survey.blocks.size()) {
  for (std::size_t k = 0; k < binned_.size(); ++k)
    binned_[k].footprint = screen_footprint(plan.camera, plan.scene.width, plan.scene.height,
                                            survey.blocks[k].frame.box);
}

const FrameMarch::BinnedBlock& FrameMarch::binned(std::size_t block_index, RenderStats& stats) {
  BinnedBlock& b = binned_[block_index];
  if (b.binned) return b;
  const FrameClock::time_point start = FrameClock::now();
  const PreparedBlock& block = survey_.blocks[block_index];
  const Scene& scene = plan_.scene;
  b.binned = true;
  b.tx0 = b.footprint.x0 / kTileWidth;
  b.ty0 = b.footprint.y0 / kTileHeight;
  b.tiles_x = (b.footprint.x1 - 1) / kTileWidth + 1 - b.tx0;
  b.tiles_y = (b.footprint.y1 - 1) / kTileHeight + 1 - b.ty0;
  bin_active_footprints(block, plan_.camera, scene.width, scene.height, b.tx0, b.ty0, b.tiles_x, b.tiles_y,
                        plan_.threads, b.cells);
  stats.stages.ray_queue += seconds_since(start);
  return b;
}

void FrameMarch::march_band(const FrameBand& band, const float* clip_depth, Image& layer, RenderStats& stats) {
  std::vector<WorkerTimes> worker_times(static_cast<std::size_t>(plan_.threads));
  const PixelSink sink{layer.rgba(), layer.depth(), layer.has_normals() ? layer.normals() : nullptr,
                       band.first_pixel()};
  // Until a block is drawn the band is empty (slices are blended under
  // afterwards): no pixel is opaque yet, and the queue need not read alpha
  // (a cache miss per pixel).
  bool nearer_blocks_drawn = false;
  // HitArithmetic::float64: each block's first hits, solved again in double
  // before later blocks (and the slices) are drawn.
  FirstHitPolish polish(plan_.blocks, plan_.scene, plan_.camera, clip_depth, layer, band, plan_.threads);
  for (std::size_t block_index : survey_.order) {
    const PreparedBlock& block = survey_.blocks[block_index];
    if (block.active_count == 0) continue;
    // Blocks outside the band are not binned until a band shows them.
    const PixelRect in_band = intersect(binned_[block_index].footprint, band.rect());
    if (in_band.empty()) continue;
    const BinnedBlock& b = binned(block_index, stats);
    march_block(plan_, marchers_, block, TileGrid{&b.cells, b.tx0, b.ty0, b.tiles_x}, in_band,
                nearer_blocks_drawn ? layer.rgba() : nullptr, clip_depth, sink, worker_times);
    nearer_blocks_drawn = true;
    polish.after_block(block_index, in_band);
  }
  stats.stages.ray_casting += polish.seconds();
  add_worker_times(worker_times, plan_.threads, stats);
}

}  // namespace vismo::detail
