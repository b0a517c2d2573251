// The normals' turn across a cell over the visible values, for the
// automatic step's shading term (docs/accuracy.md, "The automatic step").
#include "frame/normal_turn.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <variant>
#include <vector>

#include "thread_count.hpp"
#include "vismo/detail/visible_gradient_row.hpp"

namespace vismo::detail {
namespace {

// The least cell_turn_cosine over the cells of row (j, k) of `v`, through
// `rows` (of float bounds) where it applies: unit-stride float rows.
template <class T>
class RowFold {
 public:
  RowFold(const FieldView<T>& v, double lo, double hi, VisibleNormalTurnRowFloat rows) : v_(v), lo_(lo), hi_(hi) {
    const Strides3 s = v.strides();
    const std::ptrdiff_t corner[8] = {0, s.x, s.y, s.x + s.y, s.z, s.x + s.z, s.y + s.z, s.x + s.y + s.z};
    std::copy(corner, corner + 8, corner_);
    if constexpr (std::is_same_v<T, float>) {
      if (rows != nullptr && s.x == 1) {
        rows_ = rows;
        none_ = !float_bounds(lo, hi, lo_f_, hi_f_);
      }
    }
  }
  double operator()(std::int64_t j, std::int64_t k, double least) const {
    const T* row = v_.first_node() + v_.offset(0, j, k);
    const std::int64_t cells = v_.dims().x - 1;
    if constexpr (std::is_same_v<T, float>) {
      if (rows_ != nullptr) {
        if (none_) return least;
        const Strides3 s = v_.strides();
        return std::min(least, rows_(row, static_cast<std::size_t>(cells), s.y, s.z, lo_f_, hi_f_));
      }
    }
    return row_least_cosine(row, cells, v_.strides().x, corner_, lo_, hi_, least);
  }

 private:
  const FieldView<T>& v_;
  double lo_, hi_;
  std::ptrdiff_t corner_[8] = {};  // the cell's nodes, in cell_turn_cosine's order
  VisibleNormalTurnRowFloat rows_ = nullptr;
  bool none_ = false;  // no float lies in [lo, hi]: no cell counts
  float lo_f_ = 0.0f, hi_f_ = 0.0f;
};

template <class T>
double view_normal_turn(const FieldView<T>& v, double lo, double hi, int threads, VisibleNormalTurnRowFloat rows) {
  const Dims3 d = v.dims();
  if (d.x < 2 || d.y < 2 || d.z < 2) return 0.0;
  const RowFold<T> fold(v, lo, hi, rows);
  std::vector<double> partial(static_cast<std::size_t>(threads), 1.0);
  std::atomic<std::int64_t> next_plane{0};
  run_workers(threads, [&](int t) {
    double least = 1.0;
    for (std::int64_t k = next_plane++; k < d.z - 1; k = next_plane++)
      for (std::int64_t j = 0; j + 1 < d.y; ++j) least = fold(j, k, least);
    partial[static_cast<std::size_t>(t)] = least;
  });
  const double c = *std::min_element(partial.begin(), partial.end());
  return std::acos(std::clamp(std::copysign(std::sqrt(std::fabs(c)), c), -1.0, 1.0));
}

}  // namespace

double visible_normal_turn(const AnyField& field, double lo, double hi, int threads, VisibleNormalTurnRowFloat rows) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) return 0.0;
  return std::visit([&](const auto& v) { return view_normal_turn(v, lo, hi, std::max(threads, 1), rows); }, field);
}

}  // namespace vismo::detail
