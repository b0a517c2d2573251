// The automatic volume step's shading pass over a row of float cells
// (visible_normal_turn_row_float) over Highway vectors, one target per CPU
// family, dispatched at run time. Which cells count is decided in float, a
// full vector at a time (visible_cells-inl.h, shared with the gradient's
// row); the vectors that hold one are promoted to
// double and take the reference's operations in its order (no
// contraction: see CMakeLists.txt), so every cosine, and hence their
// minimum, has the reference's bits.
#include <cstddef>
#include <cstdint>

#include "backends/highway/backend_highway.hpp"
#include "vismo/detail/normal_turn_row.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "backends/highway/visible_normal_turn_row.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "backends/highway/visible_cells-inl.h"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// cell_turn_cosine of the cells whose nodes are `v`, in double.
template <class DD>
HWY_INLINE hn::Vec<DD> turn_cosines(DD dd, const hn::Vec<DD> (&v)[8]) {
  const auto ax = hn::Sub(v[1], v[0]), ay = hn::Sub(v[2], v[0]), az = hn::Sub(v[4], v[0]);
  const auto bx = hn::Sub(v[7], v[6]), by = hn::Sub(v[7], v[5]), bz = hn::Sub(v[7], v[3]);
  const auto dot = hn::Add(hn::Add(hn::Mul(ax, bx), hn::Mul(ay, by)), hn::Mul(az, bz));
  const auto aa = hn::Add(hn::Add(hn::Mul(ax, ax), hn::Mul(ay, ay)), hn::Mul(az, az));
  const auto bb = hn::Add(hn::Add(hn::Mul(bx, bx), hn::Mul(by, by)), hn::Mul(bz, bz));
  const auto both = hn::Mul(aa, bb);
  const auto zero = hn::Zero(dd), one = hn::Set(dd, 1.0);
  const auto turning = hn::Gt(both, zero);
  // The quotient is taken where both > 0 only (no division by zero).
  const auto cosine = hn::Add(hn::Div(hn::Mul(dot, hn::Abs(dot)), hn::IfThenElse(turning, both, one)), zero);
  return hn::IfThenElse(turning, cosine, hn::IfThenElseZero(hn::Le(hn::Add(aa, bb), zero), one));
}

double visible_normal_turn_row_simd(const float* row, std::size_t count, std::ptrdiff_t sy, std::ptrdiff_t sz,
                                    float lo, float hi) {
#if HWY_TARGET == HWY_SCALAR
  // One lane has no halves to promote: the reference is as fast.
  return visible_normal_turn_row_float(row, count, sy, sz, lo, hi);
#else
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  if (count < lanes) return visible_normal_turn_row_float(row, count, sy, sz, lo, hi);
  const hn::Half<decltype(d)> dh;
  const hn::Rebind<double, decltype(dh)> dd;
  const CellCorners corners(sy, sz);
  auto least = hn::Set(dd, 1.0);
  for_each_row_vector(count, lanes, [&](std::size_t i) {
    hn::Vec<decltype(d)> node[8];
    const auto cells = counted_cells(d, row + i, corners.offset, lo, hi, node);
    if (hn::AllFalse(d, cells)) return;
    // The cells that do not count as 0 (their cosine 1, which no minimum
    // takes), then each half in double.
    hn::Vec<decltype(dd)> lower[8], upper[8];
    promote_counted(d, dd, cells, node, lower, upper);
    least = hn::Min(least, hn::Min(turn_cosines(dd, lower), turn_cosines(dd, upper)));
  });
  return hn::GetLane(hn::MinOfLanes(dd, least));
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace vismo::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vismo::detail {

HWY_EXPORT(visible_normal_turn_row_simd);

namespace {

double dispatch_visible_normal_turn_row(const float* row, std::size_t count, std::ptrdiff_t sy, std::ptrdiff_t sz,
                                        float lo, float hi) {
  return HWY_DYNAMIC_DISPATCH(visible_normal_turn_row_simd)(row, count, sy, sz, lo, hi);
}

}  // namespace

VisibleNormalTurnRowFloat highway_visible_normal_turn_row() { return &dispatch_visible_normal_turn_row; }

}  // namespace vismo::detail
#endif  // HWY_ONCE
