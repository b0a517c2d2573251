// The ray queue of a frame: active cells binned by screen tile, and the
// queue of one tile built from its bin.
#include "frame/queue.hpp"

#include <algorithm>
#include <limits>

#include "thread_count.hpp"

namespace vismo::detail {

void bin_active_footprints(const PreparedBlock& b, const Camera& camera, int width, int height, int tx0,
                           int ty0, int tiles_x, int tiles_y, int threads, CellFootprints& out) {
  const double B = b.table.block_size;
  const Vec3d lo = b.frame.box.lo, hi = b.frame.box.hi, h = b.frame.spacing;
  // A margin of a hundredth of a voxel absorbs the rounding of the distance
  // and of its conversion to the ray's float parameter.
  const double margin = 0.01 * std::min({h.x, h.y, h.z});
  // Projecting the cells is most of the work (tens of thousands at small
  // macro cells): macro layers go to the render's threads, and their cells
  // are written in layer order into one list (each layer from its own
  // offset, counted first; cells off screen keep an empty rectangle).
  const int layers = b.table.cells[2];
  const std::size_t layer_cells = static_cast<std::size_t>(b.table.cells[0]) * b.table.cells[1];
  std::vector<std::size_t> layer_start(static_cast<std::size_t>(layers) + 1, 0);
  for (std::size_t layer = 0; layer < static_cast<std::size_t>(layers); ++layer) {
    const std::uint8_t* marks = b.active_cells.data() + layer * layer_cells;
    layer_start[layer + 1] =
        layer_start[layer] + static_cast<std::size_t>(std::count_if(marks, marks + layer_cells,
                                                                    [](std::uint8_t m) { return m != 0; }));
  }
  out.cells.resize(layer_start.back());
  run_in_bands(threads, static_cast<std::size_t>(layers), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t layer = begin; layer < end; ++layer) {
      const int c = static_cast<int>(layer);
      CellFootprints::Cell* next = out.cells.data() + layer_start[layer];
      for (int bb = 0; bb < b.table.cells[1]; ++bb)
        for (int a = 0; a < b.table.cells[0]; ++a) {
          if (b.active_cells[b.table.index(a, bb, c)] == 0) continue;
          Box3 cell;
          const int idx[3] = {a, bb, c};
          for (int axis = 0; axis < 3; ++axis) {
            cell.lo[axis] = std::max(lo[axis], b.frame.origin[axis] + idx[axis] * B * h[axis]);
            cell.hi[axis] = std::min(hi[axis], b.frame.origin[axis] + (idx[axis] + 1) * B * h[axis]);
          }
          const PixelRect r = screen_footprint(camera, width, height, cell);
          const double bound = r.empty() ? 0.0 : distance_lower_bound(camera, cell);
          *next++ = {r, static_cast<float>(std::max(0.0, bound * (1.0 - 1e-6) - margin))};
        }
    }
  });
  // Counting sort of the cells into the tiles their rectangles touch.
  const std::size_t tile_count = static_cast<std::size_t>(tiles_x) * static_cast<std::size_t>(tiles_y);
  out.tile_begin.assign(tile_count + 1, 0);
  const auto for_each_tile = [&](const PixelRect& r, auto&& visit) {
    if (r.empty()) return;
    const int x0 = std::max(r.x0 / kTileWidth - tx0, 0), x1 = std::min((r.x1 - 1) / kTileWidth - tx0, tiles_x - 1);
    const int y0 = std::max(r.y0 / kTileHeight - ty0, 0), y1 = std::min((r.y1 - 1) / kTileHeight - ty0, tiles_y - 1);
    for (int ty = y0; ty <= y1; ++ty)
      for (int tx = x0; tx <= x1; ++tx) visit(static_cast<std::size_t>(ty) * tiles_x + tx);
  };
  for (const CellFootprints::Cell& cell : out.cells)
    for_each_tile(cell.rect, [&](std::size_t t) { ++out.tile_begin[t + 1]; });
  for (std::size_t t = 0; t < tile_count; ++t) out.tile_begin[t + 1] += out.tile_begin[t];
  out.tile_cells.resize(out.tile_begin[tile_count]);
  CellFootprints::Cached<std::uint32_t> fill(out.tile_begin.begin(), out.tile_begin.end() - 1);
  for (std::size_t i = 0; i < out.cells.size(); ++i)
    for_each_tile(out.cells[i].rect, [&](std::size_t t) { out.tile_cells[fill[t]++] = static_cast<std::uint32_t>(i); });
}

namespace {

// The per-pixel bounds of one tile from its bin; false when the bin is empty.
bool fill_tile_bounds(const CellFootprints& f, std::size_t tile, PixelRect rect, std::vector<float>& bounds,
                      NearBounds& near) {
  const std::uint32_t begin = f.tile_begin[tile], end = f.tile_begin[tile + 1];
  if (begin == end) return false;
  const int w = rect.x1 - rect.x0;
  bounds.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(rect.y1 - rect.y0),
                std::numeric_limits<float>::infinity());
  for (std::uint32_t k = begin; k < end; ++k) {
    const CellFootprints::Cell& cell = f.cells[f.tile_cells[k]];
    const PixelRect r = intersect(cell.rect, rect);
    for (int y = r.y0; y < r.y1; ++y) {
      float* row = bounds.data() + static_cast<std::size_t>(y - rect.y0) * w - rect.x0;
      for (int x = r.x0; x < r.x1; ++x) row[x] = std::min(row[x], cell.t_near);
    }
  }
  near = NearBounds{bounds.data(), rect, w};
  return true;
}

}  // namespace

bool queue_tile(const FramePlan& plan, const PreparedBlock& block, const CellFootprints& footprints,
                std::size_t tile, PixelRect rect, const float* opacity, const float* clip_depth,
                std::vector<float>& tile_bounds, RayQueue& queue) {
  queue.clear();
  NearBounds near;
  if (!fill_tile_bounds(footprints, tile, rect, tile_bounds, near)) return false;
  const Scene& scene = plan.scene;
  build_ray_queue(plan.camera, scene.width, scene.height, rect, block.frame, block.active, scene.options.step, &near,
                  opacity, scene.options.opaque_threshold, queue, plan.backend->row_ray_setup, clip_depth);
  return true;
}

}  // namespace vismo::detail
