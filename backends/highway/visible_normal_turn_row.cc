// The automatic volume step's shading pass over a row of float cells
// (visible_normal_turn_row_float) over Highway vectors, one target per CPU
// family, dispatched at run time. Which cells count is decided in float, a
// full vector at a time, as the gradient's row does
// (visible_gradient_row.cc); the vectors that hold one are promoted to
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

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// The cells of the lanes from `p` that count: their eight nodes finite and
// one of them in [lo, hi]. The nodes of the cells that count go to `node`,
// the others' as 0 (whose cosine is 1, which no minimum takes): tested on
// their bits first, so that no compare sees a NaN.
template <class D>
HWY_INLINE bool counted_cells(D d, const float* p, const CellCorners& corners, float lo, float hi,
                              hn::Vec<D> (&node)[8]) {
  const hn::RebindToSigned<D> di;
  const auto exponent = hn::Set(di, 0x7f800000);
  const auto low = hn::Set(d, lo), high = hn::Set(d, hi);
  hn::Mask<D> finite = hn::FirstN(d, hn::Lanes(d)), inside = hn::FirstN(d, 0);
  for (int c = 0; c < 8; ++c) {
    const auto raw = hn::LoadU(d, p + corners.offset[c]);
    const auto finite_node = hn::RebindMask(d, hn::Ne(hn::And(hn::BitCast(di, raw), exponent), exponent));
    node[c] = hn::IfThenElseZero(finite_node, raw);
    finite = hn::And(finite, finite_node);
    inside = hn::Or(inside, hn::And(hn::Ge(node[c], low), hn::Le(node[c], high)));
  }
  const auto cells = hn::And(finite, inside);
  if (hn::AllFalse(d, cells)) return false;
  for (auto& v : node) v = hn::IfThenElseZero(cells, v);
  return true;
}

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
  const auto fold = [&](std::size_t i) {
    hn::Vec<decltype(d)> node[8];
    if (!counted_cells(d, row + i, corners, lo, hi, node)) return;
    hn::Vec<decltype(dd)> lower[8], upper[8];
    for (int c = 0; c < 8; ++c) {
      lower[c] = hn::PromoteTo(dd, hn::LowerHalf(dh, node[c]));
      upper[c] = hn::PromoteTo(dd, hn::UpperHalf(dh, node[c]));
    }
    least = hn::Min(least, hn::Min(turn_cosines(dd, lower), turn_cosines(dd, upper)));
  };
  // The last vector may overlap the one before it instead of reading past
  // the row: a minimum does not mind seeing a cell twice.
  std::size_t i = 0;
  for (; i + lanes < count; i += lanes) fold(i);
  fold(count - lanes);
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
