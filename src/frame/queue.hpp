// Stage 3 of a frame, the ray queue: per block, where its active macro
// cells show on screen (binned by screen tile), and per tile the rays that
// can meet an active cell, set up in the block's index space.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "frame/plan.hpp"
#include "frame/survey.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace vismo::detail {

// Screen tiles handed to worker threads. 64x16 pixels keeps a tile's queue
// (a few thousand rays) in cache while giving 2048 tiles for 2048x1024.
inline constexpr int kTileWidth = 64;
inline constexpr int kTileHeight = 16;

// Where the active macro cells of a block can show on screen, binned by
// screen tile: each cell's conservative pixel rectangle with a lower bound
// of the distance along any ray to it. A tile fills its own small map of
// per-pixel bounds from its bin (in cache, on its worker thread), which both
// masks pixels no active cell covers and starts each ray's first-run search
// just before the nearest cell it can meet.
struct CellFootprints {
  struct Cell {
    PixelRect rect;
    float t_near;
  };
  // From the block cache: fresh, their pages were most of a frame's page
  // faults (about 500 on 128 spheres R).
  template <class T>
  using Cached = std::vector<T, UninitializedCachedAllocator<T>>;
  Cached<Cell> cells;
  Cached<std::uint32_t> tile_begin;  // bin of tile t: tile_cells[tile_begin[t], tile_begin[t + 1])
  Cached<std::uint32_t> tile_cells;
};

/// Bins the active cells of `b` by the tiles [tx0, tx0 + tiles_x) x
/// [ty0, ty0 + tiles_y) of the image grid, on `threads` threads.
void bin_active_footprints(const PreparedBlock& b, const Camera& camera, int width, int height, int tx0,
                           int ty0, int tiles_x, int tiles_y, int threads, CellFootprints& out);

/// Fills `queue` with the rays of `rect` (tile `tile` of `footprints`) that
/// can meet an active cell of `block`, are not opaque yet in `opacity`
/// (rgba, or null when nothing was drawn) and start before `clip_depth`
/// (per pixel, or null), through the plan's backend's ray set-up and run
/// search; `opacity` and `clip_depth` hold the image's pixels from
/// `first_pixel` on (a band's). `tile_bounds` is the caller's scratch.
/// False when no active cell shows in the tile (the queue is then left empty).
bool queue_tile(const FramePlan& plan, const PreparedBlock& block, const CellFootprints& footprints,
                std::size_t tile, PixelRect rect, const float* opacity, const float* clip_depth,
                std::size_t first_pixel, std::vector<float>& tile_bounds, RayQueue& queue);

}  // namespace vismo::detail
