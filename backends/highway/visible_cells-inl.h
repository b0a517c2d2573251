// What the automatic step's SIMD row folds (visible_gradient_row.cc,
// visible_normal_turn_row.cc) share, re-included per target: which cells of
// a vector count, decided in float, their nodes promoted to double, and the
// walk over a row's vectors.
#if defined(VISMO_BACKENDS_HIGHWAY_VISIBLE_CELLS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef VISMO_BACKENDS_HIGHWAY_VISIBLE_CELLS_INL_H_
#undef VISMO_BACKENDS_HIGHWAY_VISIBLE_CELLS_INL_H_
#else
#define VISMO_BACKENDS_HIGHWAY_VISIBLE_CELLS_INL_H_
#endif

#include <cstddef>

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// The cells of the lanes from `p` that count: their K nodes (`offset`
// away) finite and one of them in [lo, hi] (float bounds, which take the
// same cells as the references' double ones: float_bounds). The nodes go
// to `node`, a non-finite one as 0: tested on its bits first, so that no
// compare sees a NaN (a signalling one would raise FE_INVALID).
template <class D, std::size_t K>
HWY_INLINE hn::Mask<D> counted_cells(D d, const float* p, const std::ptrdiff_t (&offset)[K], float lo, float hi,
                                     hn::Vec<D> (&node)[K]) {
  const hn::RebindToSigned<D> di;
  const auto exponent = hn::Set(di, 0x7f800000);
  const auto low = hn::Set(d, lo), high = hn::Set(d, hi);
  hn::Mask<D> finite = hn::FirstN(d, hn::Lanes(d)), inside = hn::FirstN(d, 0);
  for (std::size_t c = 0; c < K; ++c) {
    const auto raw = hn::LoadU(d, p + offset[c]);
    const auto finite_node = hn::RebindMask(d, hn::Ne(hn::And(hn::BitCast(di, raw), exponent), exponent));
    node[c] = hn::IfThenElseZero(finite_node, raw);
    finite = hn::And(finite, finite_node);
    inside = hn::Or(inside, hn::And(hn::Ge(node[c], low), hn::Le(node[c], high)));
  }
  return hn::And(finite, inside);
}

#if HWY_TARGET != HWY_SCALAR
// The K nodes of the counted cells (the others as 0, which neither fold
// takes) promoted to double, half a vector each: `lower` and `upper` (one
// lane has no halves: the scalar target folds with the reference).
template <class D, class DD, std::size_t K>
HWY_INLINE void promote_counted(D /*d: the nodes' tag*/, DD dd, hn::Mask<D> cells, const hn::Vec<D> (&node)[K],
                                hn::Vec<DD> (&lower)[K], hn::Vec<DD> (&upper)[K]) {
  const hn::Half<D> dh;
  for (std::size_t c = 0; c < K; ++c) {
    const auto counted = hn::IfThenElseZero(cells, node[c]);
    lower[c] = hn::PromoteTo(dd, hn::LowerHalf(dh, counted));
    upper[c] = hn::PromoteTo(dd, hn::UpperHalf(dh, counted));
  }
}
#endif

// fold(i) for the vectors of `lanes` cells from cell i that cover a row of
// `count` >= `lanes` cells. The last vector may overlap the one before it
// instead of reading past the row: the folds take a maximum or a minimum,
// which does not mind seeing a cell twice.
template <class Fold>
HWY_INLINE void for_each_row_vector(std::size_t count, std::size_t lanes, Fold fold) {
  std::size_t i = 0;
  for (; i + lanes < count; i += lanes) fold(i);
  fold(count - lanes);
}

}  // namespace HWY_NAMESPACE
}  // namespace vismo::detail
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
