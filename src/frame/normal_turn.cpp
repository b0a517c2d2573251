// The normals' turn across a cell over the visible values, for the
// automatic step's shading term (docs/accuracy.md, "The automatic step").
#include "frame/normal_turn.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <variant>

#include "frame/row_passes.hpp"

namespace vismo::detail {
namespace {

// The normals' largest turn over the cells of `v` (visible_normal_turn),
// rows through `rows` where it applies (FloatRowFold).
template <class T>
double view_normal_turn(const FieldView<T>& v, double lo, double hi, int threads, VisibleNormalTurnRowFloat rows) {
  const Dims3 d = v.dims();
  if (d.x < 2 || d.y < 2 || d.z < 2) return 0.0;
  const Strides3 s = v.strides();
  const std::ptrdiff_t corner[8] = {0, s.x, s.y, s.x + s.y, s.z, s.x + s.z, s.y + s.z, s.x + s.y + s.z};
  const FloatRowFold<VisibleNormalTurnRowFloat> simd(v, lo, hi, rows);
  const auto row = [&](std::int64_t j, std::int64_t k) {
    const T* first = v.first_node() + v.offset(0, j, k);
    if constexpr (std::is_same_v<T, float>)
      if (simd.rows != nullptr)
        return simd.none ? 1.0 : simd.rows(first, static_cast<std::size_t>(d.x - 1), s.y, s.z, simd.lo, simd.hi);
    return row_least_cosine(first, d.x - 1, s.x, corner, lo, hi, 1.0);
  };
  const double c = fold_rows(threads, d.z - 1, d.y - 1, 1.0, row, [](double a, double b) { return std::min(a, b); });
  return std::acos(std::clamp(std::copysign(std::sqrt(std::fabs(c)), c), -1.0, 1.0));
}

}  // namespace

double visible_normal_turn(const AnyField& field, double lo, double hi, int threads, VisibleNormalTurnRowFloat rows) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) return 0.0;
  return std::visit([&](const auto& v) { return view_normal_turn(v, lo, hi, std::max(threads, 1), rows); }, field);
}

}  // namespace vismo::detail
