// Second differences at the corners of the cells holding a level
// (placed_second.hpp).
#include "frame/placed_second.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "thread_count.hpp"

namespace vismo::detail {
namespace {

// The local nodes [from, to] along `axis` of `v` that have both neighbours,
// in the global grid and in the view.
template <class T>
void nodes_with_both_neighbours(const FieldView<T>& v, int axis, std::int64_t& from, std::int64_t& to) {
  const GridPlacement& p = *v.placement();
  from = 1 - static_cast<std::int64_t>(v.ghost_below(axis));
  to = v.dims()[axis] - 2 + v.ghost_above(axis);
  if (p.periodic[axis]) return;
  from = std::max(from, std::int64_t{1} - p.offset[axis]);
  to = std::min(to, p.global[axis] - 2 - p.offset[axis]);
}

// The runs of active macro cells' work (boxes of append_active_runs): which
// of their nodes are corners of a cell holding a level, then the second
// differences at those, each once. The box's nodes and a node around it are
// first copied as floats, so that the field is read once, row by row.
template <class T>
class CornerFold {
 public:
  CornerFold(const FieldView<T>& v, const float* levels, int count) : v_(v), levels_(levels), count_(count) {
    for (int a = 0; a < 3; ++a) {
      nodes_with_both_neighbours(v, a, from_[a], to_[a]);
      readable_lo_[a] = -static_cast<std::int64_t>(v.ghost_below(a));
      readable_hi_[a] = v.dims()[a] - 1 + v.ghost_above(a);
    }
  }

  // Raises d by the box's corners of cells holding a level.
  void fold(const DifferenceBox& box, std::array<float, 3>& d) {
    for (int a = 0; a < 3; ++a) {
      lo_[a] = box.lo[a];
      n_[a] = box.hi[a] - box.lo[a] + 1;
    }
    copy_nodes();
    if (mark_corners()) fold_corners(d);
  }

 private:
  // Index into values_ of box node (i, j, k), each from -1 to n.
  std::size_t at(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::size_t>(((k + 1) * (n_[1] + 2) + j + 1) * (n_[0] + 2) + i + 1);
  }

  // The box's nodes and a layer around it, as floats (0 where the view
  // holds no node: never counted, nodes_with_both_neighbours).
  void copy_nodes() {
    values_.assign(static_cast<std::size_t>((n_[0] + 2) * (n_[1] + 2) * (n_[2] + 2)), 0.0f);
    const std::int64_t i0 = std::max<std::int64_t>(-1, readable_lo_[0] - lo_[0]);
    const std::int64_t i1 = std::min<std::int64_t>(n_[0], readable_hi_[0] - lo_[0]);
    const std::ptrdiff_t sx = v_.strides().x;
    for (std::int64_t k = -1; k <= n_[2]; ++k)
      for (std::int64_t j = -1; j <= n_[1]; ++j) {
        const std::int64_t gj = lo_[1] + j, gk = lo_[2] + k;
        if (gj < readable_lo_[1] || gj > readable_hi_[1] || gk < readable_lo_[2] || gk > readable_hi_[2]) continue;
        const T* row = v_.first_node() + v_.offset(lo_[0], gj, gk);
        float* out = values_.data() + at(0, j, k);
        for (std::int64_t i = i0; i <= i1; ++i) out[i] = accepted_or_zero(row[i * sx]);
      }
  }

  // Marks the corners of the box's cells holding a level.
  bool mark_corners() {
    const std::int64_t nx = n_[0];
    corner_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]), 0);
    low_.resize(static_cast<std::size_t>(nx));
    high_.resize(static_cast<std::size_t>(nx));
    const auto mark = [&](std::int64_t i, std::int64_t j, std::int64_t k) -> std::uint8_t& {
      return corner_[static_cast<std::size_t>((k * n_[1] + j) * nx + i)];
    };
    bool any = false;
    for (std::int64_t k = 0; k + 1 < n_[2]; ++k)
      for (std::int64_t j = 0; j + 1 < n_[1]; ++j) {
        const float* r[4] = {&values_[at(0, j, k)], &values_[at(0, j + 1, k)], &values_[at(0, j, k + 1)],
                             &values_[at(0, j + 1, k + 1)]};
        for (std::int64_t i = 0; i < nx; ++i) {
          low_[static_cast<std::size_t>(i)] = std::min(std::min(r[0][i], r[1][i]), std::min(r[2][i], r[3][i]));
          high_[static_cast<std::size_t>(i)] = std::max(std::max(r[0][i], r[1][i]), std::max(r[2][i], r[3][i]));
        }
        for (std::int64_t i = 0; i + 1 < nx; ++i) {
          const float lo = std::min(low_[static_cast<std::size_t>(i)], low_[static_cast<std::size_t>(i + 1)]);
          const float hi = std::max(high_[static_cast<std::size_t>(i)], high_[static_cast<std::size_t>(i + 1)]);
          if (!holds_a_level(lo, hi, levels_, count_)) continue;
          any = true;
          for (int q = 0; q < 8; ++q) mark(i + (q & 1), j + ((q >> 1) & 1), k + (q >> 2)) = 1;
        }
      }
    return any;
  }

  // The second differences at the marked corners, along each axis where
  // both neighbours exist.
  void fold_corners(std::array<float, 3>& d) const {
    const std::ptrdiff_t step[3] = {1, n_[0] + 2, (n_[0] + 2) * (n_[1] + 2)};
    std::size_t m = 0;
    for (std::int64_t k = 0; k < n_[2]; ++k)
      for (std::int64_t j = 0; j < n_[1]; ++j)
        for (std::int64_t i = 0; i < n_[0]; ++i, ++m) {
          if (corner_[m] == 0) continue;
          const std::int64_t c[3] = {lo_[0] + i, lo_[1] + j, lo_[2] + k};
          const float* p = &values_[at(i, j, k)];
          for (int a = 0; a < 3; ++a) {
            if (c[a] < from_[a] || c[a] > to_[a]) continue;
            const float second = std::fabs(p[step[a]] - 2.0f * p[0] + p[-step[a]]);
            d[static_cast<std::size_t>(a)] = std::max(d[static_cast<std::size_t>(a)], second);
          }
        }
  }

  const FieldView<T>& v_;
  const float* levels_;
  int count_;
  std::int64_t from_[3], to_[3];                // nodes with both neighbours
  std::int64_t readable_lo_[3], readable_hi_[3];  // nodes the view holds
  std::int64_t lo_[3] = {0, 0, 0}, n_[3] = {0, 0, 0};  // the box
  std::vector<float> values_;         // the box and a layer around it
  std::vector<std::uint8_t> corner_;  // the box's nodes
  std::vector<float> low_, high_;     // per column of a row of cells
};

}  // namespace

template <class T>
std::array<float, 3> level_cell_second_differences(const FieldView<T>& view, const BlockTable& table,
                                                   const CellMarks& active, const float* levels, int count,
                                                   int threads) {
  std::array<float, 3> largest{0.0f, 0.0f, 0.0f};
  if (!view.placement()) return largest;
  std::vector<std::array<float, 3>> partial(static_cast<std::size_t>(std::max(threads, 1)), largest);
  std::atomic<int> next_layer{0};
  run_workers(std::max(threads, 1), [&](int t) {
    CornerFold<T> corners(view, levels, count);
    std::array<float, 3>& d = partial[static_cast<std::size_t>(t)];
    std::vector<DifferenceBox> boxes;
    std::vector<std::size_t> cells_before;
    for (int c = next_layer++; c < table.cells[2]; c = next_layer++) {
      boxes.clear();
      cells_before.clear();
      std::size_t cell_count = 0;
      append_active_runs(view, table, active.data(), c, boxes, cells_before, cell_count);
      for (const DifferenceBox& box : boxes) corners.fold(box, d);
    }
  });
  for (const std::array<float, 3>& d : partial)
    for (std::size_t a = 0; a < 3; ++a) largest[a] = std::max(largest[a], d[a]);
  return largest;
}

template std::array<float, 3> level_cell_second_differences(const FieldView<float>&, const BlockTable&,
                                                            const CellMarks&, const float*, int, int);
template std::array<float, 3> level_cell_second_differences(const FieldView<double>&, const BlockTable&,
                                                            const CellMarks&, const float*, int, int);

}  // namespace vismo::detail
