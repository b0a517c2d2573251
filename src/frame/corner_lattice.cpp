// Corner projections of a block's macro cells, and the cells' footprints
// gathered from them.
#include "frame/corner_lattice.hpp"

#include <algorithm>
#include <cmath>

#include "thread_count.hpp"

namespace vismo::detail {

CornerLattice::CornerLattice(const BlockTable& table, const BlockFrame& frame) {
  const double B = table.block_size;
  for (int axis = 0; axis < 3; ++axis) {
    const int n = table.cells[axis];
    cells_[axis] = n;
    corners_[axis] = n + 1;
    lo_[axis].resize(static_cast<std::size_t>(n));
    hi_[axis].resize(static_cast<std::size_t>(n));
    regular_[axis].resize(static_cast<std::size_t>(n));
    for (int a = 0; a < n; ++a) {
      const std::size_t m = static_cast<std::size_t>(a);
      lo_[axis][m] = std::max(frame.box.lo[axis], frame.origin[axis] + a * B * frame.spacing[axis]);
      hi_[axis][m] = std::min(frame.box.hi[axis], frame.origin[axis] + (a + 1) * B * frame.spacing[axis]);
    }
    for (int a = 0; a < n; ++a) {
      const std::size_t m = static_cast<std::size_t>(a);
      regular_[axis][m] = a + 1 == n || hi_[axis][m] == lo_[axis][m + 1];
    }
  }
}

Box3 CornerLattice::cell_box(int a, int b, int c) const {
  const std::size_t i = static_cast<std::size_t>(a), j = static_cast<std::size_t>(b), k = static_cast<std::size_t>(c);
  return {{lo_[0][i], lo_[1][j], lo_[2][k]}, {hi_[0][i], hi_[1][j], hi_[2][k]}};
}

void CornerLattice::project(const Camera& camera, int width, int height, const std::uint8_t* marks, int threads) {
  edges_.resize(static_cast<std::size_t>(corners_[0]) * corners_[1] * corners_[2]);
  // Corner coordinate i of an axis: cell i's low end, the last cell's high end.
  const auto coordinate = [&](int axis, int i) {
    return i < cells_[axis] ? lo_[axis][static_cast<std::size_t>(i)] : hi_[axis][static_cast<std::size_t>(i - 1)];
  };
  const auto marked = [&](int a, int b, int c) {
    if (a < 0 || b < 0 || c < 0 || a >= cells_[0] || b >= cells_[1] || c >= cells_[2]) return false;
    return marks[(static_cast<std::size_t>(c) * cells_[1] + static_cast<std::size_t>(b)) * cells_[0] +
                 static_cast<std::size_t>(a)] != 0;
  };
  // Each plane of corners is written by one thread only; a corner is
  // projected when one of the up to 8 cells around it is marked.
  run_in_bands(threads, static_cast<std::size_t>(corners_[2]), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t plane = begin; plane < end; ++plane) {
      const int k = static_cast<int>(plane);
      for (int j = 0; j < corners_[1]; ++j)
        for (int i = 0; i < corners_[0]; ++i) {
          bool needed = false;
          for (int around = 0; around < 8 && !needed; ++around)
            needed = marked(i - (around & 1), j - ((around >> 1) & 1), k - ((around >> 2) & 1));
          if (!needed) continue;
          double px = 0.0, py = 0.0;
          Edges& e = edges_[corner_index(i, j, k)];
          if (!project_to_pixels(camera, width, height, {coordinate(0, i), coordinate(1, j), coordinate(2, k)}, px,
                                 py)) {
            e = {kBehind, 0, 0, 0};
          } else if (!std::isfinite(px) || !std::isfinite(py)) {
            e = {kUnprojected, 0, 0, 0};
          } else {
            e = {footprint_low_edge(px, width), footprint_low_edge(py, height), footprint_high_edge(px, width),
                 footprint_high_edge(py, height)};
          }
        }
    }
  });
}

PixelRect CornerLattice::footprint(const Camera& camera, int width, int height, int a, int b, int c) const {
  const PixelRect full{0, 0, width, height};
  const bool regular = regular_[0][static_cast<std::size_t>(a)] && regular_[1][static_cast<std::size_t>(b)] &&
                       regular_[2][static_cast<std::size_t>(c)];
  if (!regular) return screen_footprint(camera, width, height, cell_box(a, b, c));
  PixelRect r{width + 2, height + 2, -2, -2};
  for (int corner = 0; corner < 8; ++corner) {
    const Edges& e = edges_[corner_index(a + (corner & 1), b + ((corner >> 1) & 1), c + ((corner >> 2) & 1))];
    if (e.x0 == kBehind) return full;
    if (e.x0 == kUnprojected) return screen_footprint(camera, width, height, cell_box(a, b, c));
    r = {std::min(r.x0, e.x0), std::min(r.y0, e.y0), std::max(r.x1, e.x1), std::max(r.y1, e.y1)};
  }
  return intersect(r, full);
}

}  // namespace vismo::detail
