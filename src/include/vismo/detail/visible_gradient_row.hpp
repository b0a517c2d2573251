// The automatic volume step's pass over a field's nodes, one row of cells
// at a time: the reference fold, and the unit-stride float fold that
// backends supply their own way (detail::BackendOps::visible_gradient_row).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "vismo/detail/float_bits.hpp"

namespace vismo::detail {

/// The largest squared forward-difference gradient, in double (a float
/// field's squares could overflow float), over the `count` cells of a row
/// from `row` (node stride `sx`, neighbours `step` away) that have a value
/// in [lo, hi]. Branch-free over kWays independent maxima, so that the
/// compiler vectorises it without reordering one running maximum; a cell
/// with a non-finite value, tested on its bits, counts as 0 before any
/// comparison (a NaN compared would trap).
template <class T>
double row_largest_gradient(const T* row, std::int64_t count, std::ptrdiff_t sx, const std::ptrdiff_t (&step)[3],
                            double lo, double hi) {
  constexpr int kWays = 16;
  double largest[kWays] = {};
  const auto fold = [&](int w, const T* p) {
    const T raw[4] = {p[0], p[step[0]], p[step[1]], p[step[2]]};
    const bool finite = finite_bits(raw[0]) & finite_bits(raw[1]) & finite_bits(raw[2]) & finite_bits(raw[3]);
    double v[4];
    // How far the nearest of the cell's values lies outside [lo, hi] (at
    // most 0 where one lies inside), in min and max, which vectorise.
    double outside = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 4; ++c) {
      v[c] = finite ? static_cast<double>(raw[c]) : 0.0;
      outside = std::min(outside, std::max(lo - v[c], v[c] - hi));
    }
    const double gx = v[1] - v[0], gy = v[2] - v[0], gz = v[3] - v[0];
    const double g2 = finite ? gx * gx + gy * gy + gz * gz : 0.0;
    largest[w] = std::max(largest[w], outside <= 0.0 ? g2 : 0.0);
  };
  std::int64_t i = 0;
  for (; sx == 1 && i + kWays <= count; i += kWays)
    for (int w = 0; w < kWays; ++w) fold(w, row + i + w);
  for (; i < count; ++i) fold(0, row + i * sx);
  return *std::max_element(largest, largest + kWays);
}

/// The floats of [lo, hi] (finite, lo <= hi) as [lo_f, hi_f]: the least
/// float at or above lo and the greatest at or below hi; false when no
/// finite float lies in [lo, hi]. Converting a float to double is exact
/// and keeps its order, so a float v has lo <= v <= hi in double exactly
/// when lo_f <= v <= hi_f: row_largest_gradient over float nodes takes the
/// same cells with either bounds.
inline bool float_bounds(double lo, double hi, float& lo_f, float& hi_f) {
  constexpr float largest = std::numeric_limits<float>::max();
  if (lo > static_cast<double>(largest) || hi < -static_cast<double>(largest)) return false;
  lo_f = float_clamped(lo);
  if (static_cast<double>(lo_f) < lo) lo_f = std::nextafter(lo_f, largest);
  hi_f = float_clamped(hi);
  if (static_cast<double>(hi_f) > hi) hi_f = std::nextafter(hi_f, -largest);
  return lo_f <= hi_f;
}

/// row_largest_gradient over `count` cells of unit-stride float nodes from
/// `row`, their neighbours 1, `sy` and `sz` away, for the values in
/// [lo, hi] (float bounds, lo <= hi). SIMD implementations must return the
/// reference's bits; they can, since each cell's square is one sequence of
/// double operations and a maximum does not depend on the order it is
/// taken in.
using VisibleGradientRowFloat = double (*)(const float* row, std::size_t count, std::ptrdiff_t sy, std::ptrdiff_t sz,
                                           float lo, float hi);

/// The portable VisibleGradientRowFloat.
inline double visible_gradient_row_float(const float* row, std::size_t count, std::ptrdiff_t sy, std::ptrdiff_t sz,
                                         float lo, float hi) {
  const std::ptrdiff_t step[3] = {1, sy, sz};
  return row_largest_gradient(row, static_cast<std::int64_t>(count), 1, step, static_cast<double>(lo),
                              static_cast<double>(hi));
}

}  // namespace vismo::detail
