// The automatic volume step: the field's gradient over the visible values
// and the rule of docs/accuracy.md ("The automatic step").
#include "frame/volume_step.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <variant>
#include <vector>

#include "thread_count.hpp"

namespace vismo::detail {
namespace {

// The largest squared gradient over the cells of the rows (j, k) of `v`,
// through `rows` (of float bounds) where it applies: unit-stride float
// rows of more than one node.
template <class T>
class RowFold {
 public:
  RowFold(const FieldView<T>& v, double lo, double hi, VisibleGradientRowFloat rows) : v_(v), lo_(lo), hi_(hi) {
    const Dims3 d = v.dims();
    const Strides3 s = v.strides();
    // Along an axis one node long the difference is 0 (a flat block).
    count_ = std::max<std::int64_t>(d.x - 1, 1);
    step_[0] = d.x > 1 ? s.x : 0;
    step_[1] = d.y > 1 ? s.y : 0;
    step_[2] = d.z > 1 ? s.z : 0;
    if constexpr (std::is_same_v<T, float>)
      if (rows != nullptr && s.x == 1 && d.x > 1) {
        rows_ = rows;
        none_ = !float_bounds(lo, hi, lo_f_, hi_f_);
      }
  }
  double operator()(std::int64_t j, std::int64_t k) const {
    const T* row = v_.first_node() + v_.offset(0, j, k);
    if constexpr (std::is_same_v<T, float>)
      if (rows_ != nullptr)
        return none_ ? 0.0 : rows_(row, static_cast<std::size_t>(count_), step_[1], step_[2], lo_f_, hi_f_);
    return row_largest_gradient(row, count_, v_.strides().x, step_, lo_, hi_);
  }

 private:
  const FieldView<T>& v_;
  double lo_, hi_;
  std::int64_t count_ = 1;
  std::ptrdiff_t step_[3] = {0, 0, 0};
  VisibleGradientRowFloat rows_ = nullptr;
  float lo_f_ = 0.0f, hi_f_ = 0.0f;
  bool none_ = false;  // no float in [lo, hi]
};

// The longest forward-difference gradient over the cells of `v` (node
// (i, j, k) and its +x, +y and +z neighbours) that have a value in
// [lo, hi]: each cell is the same in every block that holds it, so the
// largest over the blocks does not depend on how they cut the grid.
template <class T>
double view_visible_gradient(const FieldView<T>& v, double lo, double hi, int threads, VisibleGradientRowFloat rows) {
  const Dims3 d = v.dims();
  const std::int64_t planes = std::max<std::int64_t>(d.z - 1, 1), rows_per_plane = std::max<std::int64_t>(d.y - 1, 1);
  const RowFold<T> fold(v, lo, hi, rows);
  std::vector<double> partial(static_cast<std::size_t>(threads), 0.0);
  std::atomic<std::int64_t> next_plane{0};
  run_workers(threads, [&](int t) {
    double largest = 0.0;
    for (std::int64_t k = next_plane++; k < planes; k = next_plane++)
      for (std::int64_t j = 0; j < rows_per_plane; ++j) largest = std::max(largest, fold(j, k));
    partial[static_cast<std::size_t>(t)] = largest;
  });
  return std::sqrt(*std::max_element(partial.begin(), partial.end()));
}

}  // namespace

double visible_gradient(const AnyField& field, double lo, double hi, int threads, VisibleGradientRowFloat rows) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) return 0.0;
  return std::visit([&](const auto& v) { return view_visible_gradient(v, lo, hi, std::max(threads, 1), rows); },
                    field);
}

void extinction_support(const TransferFunction& tf, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  const auto& s = tf.extinction;
  // (Not validated yet: a non-finite stop, which validation refuses, is not compared.)
  for (const ExtinctionStop& stop : s)
    if (!std::isfinite(stop.value) || !std::isfinite(stop.extinction)) return;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const bool has = s[k].extinction > 0.0 || (k > 0 && s[k - 1].extinction > 0.0) ||
                     (k + 1 < s.size() && s[k + 1].extinction > 0.0);
    if (!has) continue;
    lo = std::min(lo, s[k].value);
    hi = std::max(hi, s[k].value);
  }
}

namespace {

// The values validate_frame accepts (checked after the scene is resolved,
// so the step must be computable from anything: then every product below
// stays finite), tested finite first, without comparing a NaN.
bool inputs_hold(const TransferFunction& tf, double gradient, double voxel_length) {
  const auto within = [](double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; };
  if (!within(tf.unit_distance, 1e-15, 1e15) || !within(gradient, 0.0, 1e39) || !within(voxel_length, 0.0, 1e20))
    return false;
  for (const ExtinctionStop& s : tf.extinction)
    if (!within(s.extinction, 0.0, 1e15) || !within(s.value, -3.5e38, 3.5e38)) return false;
  return true;
}

}  // namespace

float automatic_volume_step(const TransferFunction& tf, bool preintegrated, double gradient, double voxel_length) {
  constexpr double kLongest = 8.0;
  if (!inputs_hold(tf, gradient, voxel_length)) return static_cast<float>(kLongest);
  double peak = 0.0, steepest = 0.0;
  const auto& s = tf.extinction;
  for (std::size_t k = 0; k < s.size(); ++k) {
    peak = std::max(peak, s[k].extinction);
    if (k + 1 < s.size() && s[k + 1].value > s[k].value)
      steepest = std::max(steepest, std::fabs(s[k + 1].extinction - s[k].extinction) / (s[k + 1].value - s[k].value));
  }
  if (!(peak > 0.0) || !(steepest > 0.0) || !(gradient > 0.0)) return static_cast<float>(kLongest);
  // The voxels the steepest feature spans along a ray, and its optical
  // depth over them.
  const double span = peak / steepest / gradient;
  const double depth = peak * voxel_length / tf.unit_distance * span;
  // Fitted to the sweeps of docs/accuracy.md: a translucent bump keeps
  // within the budget up to about its span, an opaque one up to a fifth of
  // it with the trapezoidal rule and a third of it pre-integrated.
  const double opacity_share = preintegrated ? 2.2 : 5.0;
  const double step = span / (1.0 + opacity_share * std::min(depth, 1.0));
  return static_cast<float>(std::clamp(step, static_cast<double>(kSmallestAutomaticStep), kLongest));
}

}  // namespace vismo::detail
