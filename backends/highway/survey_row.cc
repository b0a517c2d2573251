// The block survey's rows fold (survey_rows_float) and the neighbour
// differences of the active cells (box_differences_float) over Highway
// vectors, one target per CPU family, dispatched at run time. Comparisons
// select the same operand as the reference's ternaries, so the folds agree
// bit for bit; the last nx % lanes nodes go through the reference itself.
// Maxima of the same differences do not depend on the order they are taken
// in, so the vector differences agree with the reference too.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "backends/highway/backend_highway.hpp"
#include "vismo/detail/block_table.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "backends/highway/survey_row.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/cache_control.h"
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

void survey_rows_simd(const float* first, std::ptrdiff_t row_stride, std::size_t rows, std::size_t nx,
                      const SurveyColumns& col) {
  if (rows == 0) return;
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  // Vectors cover [0, body); the reference folds the rest.
  const std::size_t body = nx / lanes * lanes;
  const auto none_lower = hn::Set(d, std::numeric_limits<float>::infinity());
  const hn::RebindToSigned<decltype(d)> di;
  const auto exponent = hn::Set(di, 0x7f800000);
  const auto one = hn::Set(d, 1.0f);
  // The caller folds the macro rows of a plane in turn, each starting at the
  // last row of the one before: the reads wait on memory unless the rows
  // two macro rows on are asked for while these are folded. Prefetches
  // cannot fault, so running past the field's end is harmless; addresses
  // are integers so that no pointer leaves the array. Strides may be
  // negative (a flipped axis): the prefetches then walk down.
  constexpr std::ptrdiff_t kLine = 64;
  const std::ptrdiff_t group_bytes =
      static_cast<std::ptrdiff_t>(rows - 1) * row_stride * static_cast<std::ptrdiff_t>(sizeof(float));
  const std::ptrdiff_t line_step = group_bytes < 0 ? -kLine : kLine;
  const std::size_t group_lines = static_cast<std::size_t>(group_bytes < 0 ? -group_bytes : group_bytes) / kLine;
  const std::size_t vectors = body / lanes;
  const std::size_t lines_per_vector = vectors > 0 ? (group_lines + vectors) / vectors : 0;
  std::uintptr_t next_line = reinterpret_cast<std::uintptr_t>(first) + static_cast<std::uintptr_t>(2 * group_bytes);
  for (std::size_t i = 0; i < body; i += lanes) {
    for (std::size_t q = 0; q < lines_per_vector; ++q, next_line += static_cast<std::uintptr_t>(line_step))
      hwy::Prefetch(reinterpret_cast<const float*>(next_line));
    // The rows' range of these columns in registers, from the empty range
    // (which no value fails to replace, and which an all-infinite column
    // leaves with the very bits it would have taken), then into the columns.
    // A NaN or an infinity is folded as 0 and counted in the poison, tested
    // on its bits as survey_row does: no compare or difference sees it.
    auto lo = none_lower, hi = hn::Neg(none_lower), poison = hn::Zero(d);
    const float* at = first + i;
    for (std::size_t r = 0; r < rows; ++r, at += row_stride) {
      const auto node = hn::LoadU(d, at);
      const auto finite = hn::RebindMask(d, hn::Ne(hn::And(hn::BitCast(di, node), exponent), exponent));
      const auto v = hn::IfThenElseZero(finite, node);
      lo = hn::IfThenElse(hn::Lt(v, lo), v, lo);
      hi = hn::IfThenElse(hn::Gt(v, hi), v, hi);
      poison = hn::Add(poison, hn::IfThenZeroElse(finite, one));
    }
    const auto col_lo = hn::LoadU(d, col.lo + i), col_hi = hn::LoadU(d, col.hi + i);
    hn::StoreU(hn::IfThenElse(hn::Lt(lo, col_lo), lo, col_lo), d, col.lo + i);
    hn::StoreU(hn::IfThenElse(hn::Gt(hi, col_hi), hi, col_hi), d, col.hi + i);
    hn::StoreU(hn::Add(hn::LoadU(d, col.poison + i), poison), d, col.poison + i);
  }
  if (body < nx)
    survey_rows_float(first + body, row_stride, rows, nx - body, {col.lo + body, col.hi + body, col.poison + body});
}

// Raises `acc` (or, for spans shorter than a vector, `tail`) to the
// largest term(offset) over the offsets [0, count). The last vector may
// overlap the one before it instead of reading past the span: a maximum
// does not mind seeing a lane twice. Short spans go through one-lane
// vectors, so every term is computed by the same operations.
template <class D, class Term>
HWY_INLINE void fold_max(D d, std::size_t count, const Term& term, hn::Vec<D>& acc, float& tail) {
  const std::size_t lanes = hn::Lanes(d);
  if (count >= lanes) {
    std::size_t i = 0;
    for (; i + lanes < count; i += lanes) acc = hn::Max(acc, term(d, i));
    acc = hn::Max(acc, term(d, count - lanes));
    return;
  }
  const hn::CappedTag<float, 1> one;
  for (std::size_t i = 0; i < count; ++i) tail = std::max(tail, hn::GetLane(term(one, i)));
}

// The nodes at `at` as accepted_or_zero reads them, by lanes.
template <class D>
HWY_INLINE hn::Vec<D> accepted_or_zero_v(D d, const float* at) {
  const hn::RebindToSigned<D> di;
  const auto v = hn::LoadU(d, at);
  const auto magnitude = hn::And(hn::BitCast(di, v), hn::Set(di, 0x7fffffff));
  const float largest = static_cast<float>(kLargestNodeMagnitude);
  std::int32_t largest_bits;
  std::memcpy(&largest_bits, &largest, sizeof largest_bits);
  return hn::IfThenZeroElse(hn::RebindMask(d, hn::Gt(magnitude, hn::Set(di, largest_bits))), v);
}

void box_differences_simd(const float* origin, std::ptrdiff_t sy, std::ptrdiff_t sz, const DifferenceBox& box,
                          bool seconds, float* maxima) {
  // Eight lanes: a run of one macro cell spans nine nodes, so wider
  // vectors would mostly overlap.
  const hn::CappedTag<float, 8> d;
  using V = hn::Vec<decltype(d)>;
  const std::int64_t i0 = box.lo[0], i1 = box.hi[0];
  const std::int64_t inner0 = std::max<std::int64_t>(i0, 1), inner1 = std::min(i1, box.last[0] - 1);
  const std::size_t nodes = static_cast<std::size_t>(i1 - i0 + 1);
  const std::size_t inner = inner1 >= inner0 ? static_cast<std::size_t>(inner1 - inner0 + 1) : 0;
  V acc[6];
  float tail[6];
  for (int q = 0; q < 6; ++q) {
    acc[q] = hn::Zero(d);
    tail[q] = 0.0f;
  }
  for (std::int64_t k = box.lo[2]; k <= box.hi[2]; ++k)
    for (std::int64_t j = box.lo[1]; j <= box.hi[1]; ++j) {
      const float* row = origin + j * sy + k * sz + i0;
      const auto step = [&](std::ptrdiff_t stride) {
        return [row, stride](auto tag, std::size_t i) {
          return hn::Abs(hn::Sub(hn::LoadU(tag, row + i + stride), hn::LoadU(tag, row + i)));
        };
      };
      const auto bend = [](const float* at, std::ptrdiff_t stride) {
        return [at, stride](auto tag, std::size_t i) {
          const auto v = hn::LoadU(tag, at + i);
          return hn::Abs(hn::Add(hn::Sub(hn::LoadU(tag, at + i + stride), hn::Add(v, v)),
                                 hn::LoadU(tag, at + i - stride)));
        };
      };
      // The planes just outside the box along z belong to the neighbouring
      // slabs of macro cells, which may not have been checked yet: their
      // nodes are read as accepted_or_zero reads them.
      const auto edge_bend = [](const float* at, std::ptrdiff_t stride) {
        return [at, stride](auto tag, std::size_t i) {
          const auto v = hn::LoadU(tag, at + i);
          return hn::Abs(hn::Add(hn::Sub(accepted_or_zero_v(tag, at + i + stride), hn::Add(v, v)),
                                 accepted_or_zero_v(tag, at + i - stride)));
        };
      };
      fold_max(d, nodes - 1, step(1), acc[0], tail[0]);
      if (j < box.hi[1]) fold_max(d, nodes, step(sy), acc[1], tail[1]);
      if (k < box.hi[2]) fold_max(d, nodes, step(sz), acc[2], tail[2]);
      if (!seconds) continue;
      fold_max(d, inner, bend(row + (inner0 - i0), 1), acc[3], tail[3]);
      if (j > 0 && j < box.last[1]) fold_max(d, nodes, bend(row, sy), acc[4], tail[4]);
      if (k > 0 && k < box.last[2]) {
        if (k == box.lo[2] || k == box.hi[2])
          fold_max(d, nodes, edge_bend(row, sz), acc[5], tail[5]);
        else
          fold_max(d, nodes, bend(row, sz), acc[5], tail[5]);
      }
    }
  for (int q = 0; q < 6; ++q)
    maxima[q] = std::max(maxima[q], std::max(tail[q], hn::GetLane(hn::MaxOfLanes(d, acc[q]))));
}

}  // namespace HWY_NAMESPACE
}  // namespace vismo::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vismo::detail {

HWY_EXPORT(survey_rows_simd);
HWY_EXPORT(box_differences_simd);

namespace {

void dispatch_survey_rows(const float* first, std::ptrdiff_t row_stride, std::size_t rows, std::size_t nx,
                          const SurveyColumns& col) {
  HWY_DYNAMIC_DISPATCH(survey_rows_simd)(first, row_stride, rows, nx, col);
}

void dispatch_box_differences(const float* origin, std::ptrdiff_t sy, std::ptrdiff_t sz, const DifferenceBox& box,
                              bool seconds, float* maxima) {
  HWY_DYNAMIC_DISPATCH(box_differences_simd)(origin, sy, sz, box, seconds, maxima);
}

}  // namespace

SurveyRowsFloat highway_survey_rows() { return &dispatch_survey_rows; }
BoxDifferencesFloat highway_box_differences() { return &dispatch_box_differences; }

}  // namespace vismo::detail
#endif  // HWY_ONCE
