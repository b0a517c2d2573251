// The normals' turn across a cell over the visible values, for the
// automatic step's shading term (docs/accuracy.md, "The automatic step").
#include "frame/normal_turn.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <variant>
#include <vector>

#include "thread_count.hpp"
#include "vismo/detail/float_bits.hpp"

namespace vismo::detail {
namespace {

// The least cosine, squared and signed (cos |cos|, which orders as the
// cosine does, without a square root), between the forward-difference
// gradients at the first and last corner of the `count` cells of a row
// from `row` (node stride `sx`, the cell's nodes `corner` away, index
// x + 2 y + 4 z) that have a value in [lo, hi], and `least` if less: 0
// where one of the two gradients vanishes, 1 where both do. A cell with a
// value beyond float (which the survey reports), tested on its bits, is
// skipped before any arithmetic.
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
    if (outside > 0.0) continue;
    const double ax = v[1] - v[0], ay = v[2] - v[0], az = v[4] - v[0];
    const double bx = v[7] - v[6], by = v[7] - v[5], bz = v[7] - v[3];
    const double dot = ax * bx + ay * by + az * bz;
    const double aa = ax * ax + ay * ay + az * az, bb = bx * bx + by * by + bz * bz;
    // dot |dot| / (aa bb) < least, compared without the division (which
    // the rare new least alone takes); aa bb <= 2e156 for float values.
    const double both = aa * bb;
    if (both > 0.0 ? dot * std::fabs(dot) < least * both : (aa + bb > 0.0 && least > 0.0))
      least = both > 0.0 ? dot * std::fabs(dot) / both : 0.0;
  }
  return least;
}

template <class T>
double view_normal_turn(const FieldView<T>& v, double lo, double hi, int threads) {
  const Dims3 d = v.dims();
  if (d.x < 2 || d.y < 2 || d.z < 2) return 0.0;
  const Strides3 s = v.strides();
  const std::ptrdiff_t corner[8] = {0, s.x, s.y, s.x + s.y, s.z, s.x + s.z, s.y + s.z, s.x + s.y + s.z};
  std::vector<double> partial(static_cast<std::size_t>(threads), 1.0);
  std::atomic<std::int64_t> next_plane{0};
  run_workers(threads, [&](int t) {
    double least = 1.0;
    for (std::int64_t k = next_plane++; k < d.z - 1; k = next_plane++)
      for (std::int64_t j = 0; j + 1 < d.y; ++j)
        least = row_least_cosine(v.first_node() + v.offset(0, j, k), d.x - 1, s.x, corner, lo, hi, least);
    partial[static_cast<std::size_t>(t)] = least;
  });
  const double c = *std::min_element(partial.begin(), partial.end());
  return std::acos(std::clamp(std::copysign(std::sqrt(std::fabs(c)), c), -1.0, 1.0));
}

}  // namespace

double visible_normal_turn(const AnyField& field, double lo, double hi, int threads) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) return 0.0;
  return std::visit([&](const auto& v) { return view_normal_turn(v, lo, hi, std::max(threads, 1)); }, field);
}

}  // namespace vismo::detail
