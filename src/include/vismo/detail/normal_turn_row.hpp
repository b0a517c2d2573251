// The automatic volume step's shading pass over a field's cells, one row of
// cells at a time: the reference fold, and the unit-stride float fold that
// backends supply their own way (detail::BackendOps::visible_normal_turn_row).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "vismo/detail/float_bits.hpp"

namespace vismo::detail {

/// The signed squared cosine (cos |cos|, which orders as the cosine does,
/// without a square root) between the forward-difference gradients at the
/// first and last corner of a cell whose nodes are `v` (index x + 2 y + 4 z),
/// each from the cell's own edges there: 0 where one of the two gradients
/// vanishes, 1 where both do. One sequence of double operations (no
/// contraction, see CMakeLists.txt), never -0, so that SIMD folds can
/// return its bits; aa bb <= 2e156 for float values.
inline double cell_turn_cosine(const double (&v)[8]) {
  const double ax = v[1] - v[0], ay = v[2] - v[0], az = v[4] - v[0];
  const double bx = v[7] - v[6], by = v[7] - v[5], bz = v[7] - v[3];
  const double dot = ax * bx + ay * by + az * bz;
  const double aa = ax * ax + ay * ay + az * az, bb = bx * bx + by * by + bz * bz;
  const double both = aa * bb;
  if (both > 0.0) return dot * std::fabs(dot) / both + 0.0;
  return aa + bb > 0.0 ? 0.0 : 1.0;
}

/// The least cell_turn_cosine over the `count` cells of a row from `row`
/// (node stride `sx`, the cell's nodes `corner` away, index x + 2 y + 4 z)
/// that have a value in [lo, hi], and `least` if less. A cell with a value
/// beyond float (which the survey reports), tested on its bits, is skipped
/// before any arithmetic.
template <class T>
double row_least_cosine(const T* row, std::int64_t count, std::ptrdiff_t sx, const std::ptrdiff_t (&corner)[8],
                        double lo, double hi, double least) {
  for (std::int64_t i = 0; i < count; ++i) {
    const T* p = row + i * sx;
    T raw[8];
    bool held = true;
    for (int c = 0; c < 8; ++c) {
      raw[c] = p[corner[c]];
      held &= holds_in_float(raw[c]);
    }
    if (!held) continue;
    double v[8];
    double outside = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 8; ++c) {
      v[c] = static_cast<double>(raw[c]);
      outside = std::min(outside, std::max(lo - v[c], v[c] - hi));
    }
    if (outside <= 0.0) least = std::min(least, cell_turn_cosine(v));
  }
  return least;
}

/// The least cell_turn_cosine over `count` cells of unit-stride float
/// nodes from `row`, their nodes 1, `sy` and `sz` apart, for the values in
/// [lo, hi] (float bounds, lo <= hi: float_bounds); 1 where no cell counts.
/// SIMD implementations must return the reference's bits; they can, since
/// each cell's cosine is one sequence of double operations and a minimum
/// does not depend on the order it is taken in.
using VisibleNormalTurnRowFloat = double (*)(const float* row, std::size_t count, std::ptrdiff_t sy,
                                             std::ptrdiff_t sz, float lo, float hi);

/// The nodes of a cell of unit-stride nodes 1, `sy` and `sz` apart, in
/// cell_turn_cosine's order.
struct CellCorners {
  std::ptrdiff_t offset[8];
  CellCorners(std::ptrdiff_t sy, std::ptrdiff_t sz) : offset{0, 1, sy, 1 + sy, sz, 1 + sz, sy + sz, 1 + sy + sz} {}
};

/// The portable VisibleNormalTurnRowFloat.
inline double visible_normal_turn_row_float(const float* row, std::size_t count, std::ptrdiff_t sy,
                                            std::ptrdiff_t sz, float lo, float hi) {
  const CellCorners corners(sy, sz);
  return row_least_cosine(row, static_cast<std::int64_t>(count), 1, corners.offset, static_cast<double>(lo),
                          static_cast<double>(hi), 1.0);
}

}  // namespace vismo::detail
