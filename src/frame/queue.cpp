// The ray queue of a frame: active cells binned by screen tile, and the
// queue of one tile built from its bin.
#include "frame/queue.hpp"

#include <algorithm>
#include <limits>

#include "thread_count.hpp"

namespace vismo::detail {
namespace {

// Which active cells a perspective ray from `eye` can meet first. A ray
// meets its first active cell coming from an empty one or from outside the
// block (through the block's face, ghost cells beyond it being out of its
// rays' reach), through a face, edge or corner on the eye's side of the cell (a
// ray from the eye enters a cell only through sides facing the eye): cells
// whose neighbours on those sides are all active are met later, if at all,
// along every ray, so binning them changes no pixel's set of candidates nor
// lowers its bound. Deep inside a thick active region (a volume's shell is
// tens of macro cells deep) this leaves only its surface facing the eye.
// An eye inside the block starts its rays in the cell that holds it, which
// is met first by every ray that starts there (and the rule holds for the
// others: a ray enters each further cell from a neighbour on the eye's
// side); a volume seen from inside then bins its eye's cell, whose bound 0
// covers the screen, and the surfaces facing the eye, not every active cell.
class FirstMetCells {
 public:
  FirstMetCells(const PreparedBlock& b, const Camera& camera, double margin)
      : b_(b), eye_(camera.eye()), margin_(margin) {
    // An orthographic camera's rays start on a plane: every active cell.
    all_ = camera.projection() != Projection::perspective;
  }

  /// Whether active cell (a, bb, c), whose world box is `cell`, can be met first.
  bool operator()(int a, int bb, int c, const Box3& cell) const {
    if (all_) return true;
    int from[3], to[3];  // neighbour offsets on the eye's side, per axis
    const Box3& box = b_.frame.box;
    bool holds_eye = true;
    for (int axis = 0; axis < 3; ++axis) {
      holds_eye = holds_eye && eye_[axis] >= cell.lo[axis] - margin_ && eye_[axis] <= cell.hi[axis] + margin_;
      from[axis] = eye_[axis] <= cell.lo[axis] + margin_ ? -1 : 0;
      to[axis] = eye_[axis] >= cell.hi[axis] - margin_ ? 1 : 0;
      // On the block's face the ray enters from outside the block, whatever
      // the table holds beyond it (ghost layers' cells).
      if ((from[axis] < 0 && cell.lo[axis] <= box.lo[axis] + margin_) ||
          (to[axis] > 0 && cell.hi[axis] >= box.hi[axis] - margin_))
        return true;
    }
    if (holds_eye) return true;
    const int* n = b_.table().cells;
    for (int dc = from[2]; dc <= to[2]; ++dc)
      for (int db = from[1]; db <= to[1]; ++db)
        for (int da = from[0]; da <= to[0]; ++da) {
          if (da == 0 && db == 0 && dc == 0) continue;
          const int x = a + da, y = bb + db, z = c + dc;
          if (x < 0 || y < 0 || z < 0 || x >= n[0] || y >= n[1] || z >= n[2]) return true;
          if (b_.active_cells()[b_.table().index(x, y, z)] == 0) return true;
        }
    return false;
  }

 private:
  const PreparedBlock& b_;
  bool all_ = true;
  Vec3d eye_;
  double margin_;
};

}  // namespace

void bin_active_footprints(const PreparedBlock& b, const Camera& camera, int width, int height, int tx0,
                           int ty0, int tiles_x, int tiles_y, int threads, CellFootprints& out) {
  const double B = b.table().block_size;
  const Vec3d lo = b.frame.box.lo, hi = b.frame.box.hi, h = b.frame.spacing;
  // A margin of a hundredth of a voxel absorbs the rounding of the distance
  // and of its conversion to the ray's float parameter.
  const double margin = 0.01 * std::min({h.x, h.y, h.z});
  // Projecting the cells is most of the work (tens of thousands at small
  // macro cells): macro layers go to the render's threads, and their cells
  // are written in layer order into one list (each layer from its own
  // offset, counted first; cells off screen keep an empty rectangle).
  const int layers = b.table().cells[2];
  const FirstMetCells first_met(b, camera, margin);
  const auto cell_box = [&](int a, int bb, int c) {
    Box3 cell;
    const int idx[3] = {a, bb, c};
    for (int axis = 0; axis < 3; ++axis) {
      // (The first cells reach into the low ghost layers the frame's box
      // takes in: BlockFrame::reach_below.)
      const double reach = idx[axis] == 0 ? b.frame.reach_below[axis] : 0.0;
      cell.lo[axis] = std::max(lo[axis], b.frame.origin[axis] + idx[axis] * B * h[axis] - reach);
      cell.hi[axis] = std::min(hi[axis], b.frame.origin[axis] + (idx[axis] + 1) * B * h[axis]);
    }
    return cell;
  };
  // The cells a ray can meet first, marked per layer on the render's threads.
  std::vector<std::uint8_t> binned(b.active_cells().size(), 0);
  std::vector<std::size_t> layer_start(static_cast<std::size_t>(layers) + 1, 0);
  run_in_bands(threads, static_cast<std::size_t>(layers), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t layer = begin; layer < end; ++layer) {
      const int c = static_cast<int>(layer);
      std::size_t count = 0;
      for (int bb = 0; bb < b.table().cells[1]; ++bb)
        for (int a = 0; a < b.table().cells[0]; ++a) {
          const std::size_t m = b.table().index(a, bb, c);
          if (b.active_cells()[m] == 0 || !first_met(a, bb, c, cell_box(a, bb, c))) continue;
          binned[m] = 1;
          ++count;
        }
      layer_start[layer + 1] = count;
    }
  });
  for (std::size_t layer = 0; layer < static_cast<std::size_t>(layers); ++layer)
    layer_start[layer + 1] += layer_start[layer];
  out.cells.resize(layer_start.back());
  run_in_bands(threads, static_cast<std::size_t>(layers), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t layer = begin; layer < end; ++layer) {
      const int c = static_cast<int>(layer);
      CellFootprints::Cell* next = out.cells.data() + layer_start[layer];
      for (int bb = 0; bb < b.table().cells[1]; ++bb)
        for (int a = 0; a < b.table().cells[0]; ++a) {
          if (binned[b.table().index(a, bb, c)] == 0) continue;
          const Box3 cell = cell_box(a, bb, c);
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
//
// A cell whose rectangle covers the whole tile bounds every pixel of it, so
// the least bound of those starts every pixel and the cells whose bound is
// not below it are passed over: the same minima. (With the eye among the
// active cells, a volume seen from inside, every active cell is binned and
// most project onto whole tiles: a bin holds thousands, and taking each
// pixel's minimum over all of them was most of the frame.)
bool fill_tile_bounds(const CellFootprints& f, std::size_t tile, PixelRect rect, std::vector<float>& bounds,
                      NearBounds& near) {
  const std::uint32_t begin = f.tile_begin[tile], end = f.tile_begin[tile + 1];
  if (begin == end) return false;
  float whole_tile = std::numeric_limits<float>::infinity();
  for (std::uint32_t k = begin; k < end; ++k) {
    const CellFootprints::Cell& cell = f.cells[f.tile_cells[k]];
    const PixelRect r = intersect(cell.rect, rect);
    if (r.x0 == rect.x0 && r.y0 == rect.y0 && r.x1 == rect.x1 && r.y1 == rect.y1)
      whole_tile = std::min(whole_tile, cell.t_near);
  }
  const int w = rect.x1 - rect.x0;
  bounds.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(rect.y1 - rect.y0), whole_tile);
  for (std::uint32_t k = begin; k < end; ++k) {
    const CellFootprints::Cell& cell = f.cells[f.tile_cells[k]];
    if (!(cell.t_near < whole_tile)) continue;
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
                std::size_t first_pixel, std::vector<float>& tile_bounds, RayQueue& queue) {
  queue.clear();
  NearBounds near;
  if (!fill_tile_bounds(footprints, tile, rect, tile_bounds, near)) return false;
  const Scene& scene = plan.scene;
  build_ray_queue(plan.camera, scene.width, scene.height, rect, block.frame, block.active, plan.step, &near,
                  opacity, scene.options.opaque_threshold, queue, plan.backend->row_ray_setup,
                  plan.backend->lattice_row_setup, clip_depth, first_pixel);
  return true;
}

}  // namespace vismo::detail
