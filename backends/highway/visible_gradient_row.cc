// The automatic volume step's gradient over a row of float cells
// (visible_gradient_row_float) over Highway vectors, one target per CPU
// family, dispatched at run time. Which cells count is decided in float,
// a full vector at a time (visible_cells-inl.h): the float bounds take the same cells as the
// reference's double ones (float_bounds), and most vectors of a field hold
// none, so their squares are never formed. Those that hold one are
// promoted to double and squared by the reference's operations in its
// order (no contraction: see CMakeLists.txt), so every square, and hence
// their maximum, has the reference's bits.
#include <cstddef>
#include <cstdint>

#include "backends/highway/backend_highway.hpp"
#include "vismo/detail/visible_gradient_row.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "backends/highway/visible_gradient_row.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "backends/highway/visible_cells-inl.h"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// The squared gradient, in double, of the cells whose nodes are `v`.
template <class V>
HWY_INLINE V squares(const V (&v)[4]) {
  const auto gx = hn::Sub(v[1], v[0]), gy = hn::Sub(v[2], v[0]), gz = hn::Sub(v[3], v[0]);
  return hn::Add(hn::Add(hn::Mul(gx, gx), hn::Mul(gy, gy)), hn::Mul(gz, gz));
}

double visible_gradient_row_simd(const float* row, std::size_t count, std::ptrdiff_t sy, std::ptrdiff_t sz, float lo,
                                 float hi) {
#if HWY_TARGET == HWY_SCALAR
  // One lane has no halves to promote: the reference is as fast.
  return visible_gradient_row_float(row, count, sy, sz, lo, hi);
#else
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  if (count < lanes) return visible_gradient_row_float(row, count, sy, sz, lo, hi);
  const hn::Half<decltype(d)> dh;
  const hn::Rebind<double, decltype(dh)> dd;
  auto largest = hn::Zero(dd);
  // The node, its +x, +y and +z neighbours.
  const std::ptrdiff_t offset[4] = {0, 1, sy, sz};
  for_each_row_vector(count, lanes, [&](std::size_t i) {
    hn::Vec<decltype(d)> node[4];
    const auto cells = counted_cells(d, row + i, offset, lo, hi, node);
    if (hn::AllFalse(d, cells)) return;
    // The cells that do not count as 0 (their squares 0), then each half
    // in double.
    hn::Vec<decltype(dd)> lower[4], upper[4];
    promote_counted(d, dd, cells, node, lower, upper);
    largest = hn::Max(largest, hn::Max(squares(lower), squares(upper)));
  });
  return hn::GetLane(hn::MaxOfLanes(dd, largest));
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace vismo::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vismo::detail {

HWY_EXPORT(visible_gradient_row_simd);

namespace {

double dispatch_visible_gradient_row(const float* row, std::size_t count, std::ptrdiff_t sy, std::ptrdiff_t sz,
                                     float lo, float hi) {
  return HWY_DYNAMIC_DISPATCH(visible_gradient_row_simd)(row, count, sy, sz, lo, hi);
}

}  // namespace

VisibleGradientRowFloat highway_visible_gradient_row() { return &dispatch_visible_gradient_row; }

}  // namespace vismo::detail
#endif  // HWY_ONCE
