// The block survey's row fold (survey_row_float) over Highway vectors, one
// target per CPU family, dispatched at run time. Comparisons select the
// same operand as the reference's ternaries, so the two agree bit for bit;
// the last nx % lanes nodes go through the reference itself.
#include <cstddef>

#include "backends.hpp"
#include "vismo/block_table.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "backends/highway/survey_row.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace vismo {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

void survey_row_simd(const float* row, std::size_t nx, const SurveyColumns& col) {
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  // Vectors cover [0, body); the reference folds the rest.
  const std::size_t body = nx / lanes * lanes;
  for (std::size_t i = 0; i < body; i += lanes) {
    const auto v = hn::LoadU(d, row + i);
    const auto lo = hn::LoadU(d, col.lo + i), hi = hn::LoadU(d, col.hi + i);
    hn::StoreU(hn::IfThenElse(hn::Lt(v, lo), v, lo), d, col.lo + i);
    hn::StoreU(hn::IfThenElse(hn::Gt(v, hi), v, hi), d, col.hi + i);
    hn::StoreU(hn::Add(hn::LoadU(d, col.poison + i), hn::Sub(v, v)), d, col.poison + i);
  }
  if (body < nx) survey_row_float(row + body, nx - body, {col.lo + body, col.hi + body, col.poison + body});
}

}  // namespace HWY_NAMESPACE
}  // namespace vismo
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vismo {

HWY_EXPORT(survey_row_simd);

namespace detail {
namespace {

void dispatch_survey_row(const float* row, std::size_t nx, const SurveyColumns& col) {
  HWY_DYNAMIC_DISPATCH(survey_row_simd)(row, nx, col);
}

}  // namespace

SurveyRowFloat row_survey() { return &dispatch_survey_row; }

}  // namespace detail
}  // namespace vismo
#endif  // HWY_ONCE
