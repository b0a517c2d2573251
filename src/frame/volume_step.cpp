// The automatic volume step: the field's gradient over the visible values
// and the rule of docs/accuracy.md ("The automatic step").
#include "frame/volume_step.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <variant>
#include <vector>

#include "thread_count.hpp"
#include "vismo/detail/float_bits.hpp"

namespace vismo::detail {
namespace {

// The largest squared forward-difference gradient, in double (a float
// field's squares could overflow float), over the `count` cells of a row
// from `row` (node stride `sx`, neighbours `step` away) that have a value
// in [lo, hi]. Branch-free over kWays independent maxima, so that the
// compiler vectorises it without reordering one running maximum; a cell
// with a non-finite value, tested on its bits, counts as 0 before any
// comparison (a NaN compared would trap).
template <class T>
double row_largest_gradient(const T* row, std::int64_t count, std::ptrdiff_t sx, const std::ptrdiff_t (&step)[3],
                            double lo, double hi) {
  constexpr int kWays = 16;
  double largest[kWays] = {};
  const auto fold = [&](int w, const T* p) {
    const T raw[4] = {p[0], p[step[0]], p[step[1]], p[step[2]]};
    const bool finite = finite_bits(raw[0]) & finite_bits(raw[1]) & finite_bits(raw[2]) & finite_bits(raw[3]);
    double v[4];
    // How far the nearest of the cell's values lies outside [lo, hi] (at
    // most 0 where one lies inside), in min and max, which vectorise.
    double outside = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 4; ++c) {
      v[c] = finite ? static_cast<double>(raw[c]) : 0.0;
      outside = std::min(outside, std::max(lo - v[c], v[c] - hi));
    }
    const double gx = v[1] - v[0], gy = v[2] - v[0], gz = v[3] - v[0];
    const double g2 = finite ? gx * gx + gy * gy + gz * gz : 0.0;
    largest[w] = std::max(largest[w], outside <= 0.0 ? g2 : 0.0);
  };
  std::int64_t i = 0;
  for (; sx == 1 && i + kWays <= count; i += kWays)
    for (int w = 0; w < kWays; ++w) fold(w, row + i + w);
  for (; i < count; ++i) fold(0, row + i * sx);
  return *std::max_element(largest, largest + kWays);
}

// The longest forward-difference gradient over the cells of `v` (node
// (i, j, k) and its +x, +y and +z neighbours) that have a value in
// [lo, hi]: each cell is the same in every block that holds it, so the
// largest over the blocks does not depend on how they cut the grid.
template <class T>
double view_visible_gradient(const FieldView<T>& v, double lo, double hi, int threads) {
  const Dims3 d = v.dims();
  const Strides3 s = v.strides();
  // Along an axis one node long the difference is 0 (a flat block).
  const std::int64_t cells[3] = {std::max<std::int64_t>(d.x - 1, 1), std::max<std::int64_t>(d.y - 1, 1),
                                 std::max<std::int64_t>(d.z - 1, 1)};
  const std::ptrdiff_t step[3] = {d.x > 1 ? s.x : 0, d.y > 1 ? s.y : 0, d.z > 1 ? s.z : 0};
  std::vector<double> partial(static_cast<std::size_t>(threads), 0.0);
  std::atomic<std::int64_t> next_plane{0};
  run_workers(threads, [&](int t) {
    double largest = 0.0;
    for (std::int64_t k = next_plane++; k < cells[2]; k = next_plane++)
      for (std::int64_t j = 0; j < cells[1]; ++j)
        largest = std::max(largest, row_largest_gradient(v.first_node() + v.offset(0, j, k), cells[0], s.x, step, lo, hi));
    partial[static_cast<std::size_t>(t)] = largest;
  });
  return std::sqrt(*std::max_element(partial.begin(), partial.end()));
}

}  // namespace

double visible_gradient(const AnyField& field, double lo, double hi, int threads) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) return 0.0;
  return std::visit([&](const auto& v) { return view_visible_gradient(v, lo, hi, std::max(threads, 1)); }, field);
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
