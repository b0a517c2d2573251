// The block survey's row fold (survey_row_float) over Highway vectors, one
// target per CPU family, dispatched at run time. Comparisons select the
// same operand as the reference's ternaries and |a - b| rounds alike, so
// the two agree bit for bit; the last nx % lanes nodes go through the
// reference itself.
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

void survey_row_simd(const float* row, const float* row_y, const float* row_z, std::size_t nx,
                     const SurveyColumns& col, bool differences) {
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  // Vectors cover [0, body); the reference folds the rest (and, for the x
  // differences, the node whose right neighbour lies past the body).
  const std::size_t body = nx / lanes * lanes;
  for (std::size_t i = 0; i < body; i += lanes) {
    const auto v = hn::LoadU(d, row + i);
    const auto lo = hn::LoadU(d, col.lo + i), hi = hn::LoadU(d, col.hi + i);
    hn::StoreU(hn::IfThenElse(hn::Lt(v, lo), v, lo), d, col.lo + i);
    hn::StoreU(hn::IfThenElse(hn::Gt(v, hi), v, hi), d, col.hi + i);
    hn::StoreU(hn::Add(hn::LoadU(d, col.poison + i), hn::Sub(v, v)), d, col.poison + i);
    if (differences) {
      const auto ey = hn::Abs(hn::Sub(v, hn::LoadU(d, row_y + i)));
      const auto ez = hn::Abs(hn::Sub(v, hn::LoadU(d, row_z + i)));
      const auto dy = hn::LoadU(d, col.dy + i), dz = hn::LoadU(d, col.dz + i);
      hn::StoreU(hn::IfThenElse(hn::Gt(ey, dy), ey, dy), d, col.dy + i);
      hn::StoreU(hn::IfThenElse(hn::Gt(ez, dz), ez, dz), d, col.dz + i);
    }
  }
  std::size_t x_body = 0;
  if (differences) {
    for (; x_body + lanes < nx; x_body += lanes) {
      const auto ex = hn::Abs(hn::Sub(hn::LoadU(d, row + x_body + 1), hn::LoadU(d, row + x_body)));
      const auto dx = hn::LoadU(d, col.dx + x_body);
      hn::StoreU(hn::IfThenElse(hn::Gt(ex, dx), ex, dx), d, col.dx + x_body);
    }
  }
  if (body < nx) {
    const SurveyColumns tail{col.lo + body, col.hi + body, col.poison + body, col.dx + body, col.dy + body,
                             col.dz + body};
    survey_row_float(row + body, row_y + body, row_z + body, nx - body, tail, differences);
  }
  // x differences the vectors did not reach (taking one twice is harmless:
  // the fold is a maximum).
  if (differences)
    for (std::size_t i = x_body; i + 1 < nx; ++i) {
      const float ex = std::fabs(row[i + 1] - row[i]);
      col.dx[i] = ex > col.dx[i] ? ex : col.dx[i];
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace vismo
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vismo {

HWY_EXPORT(survey_row_simd);

namespace detail {
namespace {

void dispatch_survey_row(const float* row, const float* row_y, const float* row_z, std::size_t nx,
                         const SurveyColumns& col, bool differences) {
  HWY_DYNAMIC_DISPATCH(survey_row_simd)(row, row_y, row_z, nx, col, differences);
}

}  // namespace

SurveyRowFloat row_survey() { return &dispatch_survey_row; }

}  // namespace detail
}  // namespace vismo
#endif  // HWY_ONCE
