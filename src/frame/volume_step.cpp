// The automatic volume step: the field's gradient over the visible values
// and the rule of docs/accuracy.md ("The automatic step").
#include "frame/volume_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <variant>

#include "frame/row_passes.hpp"

namespace vismo::detail {
namespace {

// The longest forward-difference gradient over the cells of `v` (node
// (i, j, k) and its +x, +y and +z neighbours) that have a value in
// [lo, hi]: each cell is the same in every block that holds it, so the
// largest over the blocks does not depend on how they cut the grid. Rows
// go through `rows` where it applies (FloatRowFold).
template <class T>
double view_visible_gradient(const FieldView<T>& v, double lo, double hi, int threads, VisibleGradientRowFloat rows) {
  const Dims3 d = v.dims();
  const Strides3 s = v.strides();
  // Along an axis one node long the difference is 0 (a flat block).
  const std::int64_t count = std::max<std::int64_t>(d.x - 1, 1);
  const std::ptrdiff_t step[3] = {d.x > 1 ? s.x : 0, d.y > 1 ? s.y : 0, d.z > 1 ? s.z : 0};
  const FloatRowFold<VisibleGradientRowFloat> simd(v, lo, hi, rows);
  const auto row = [&](std::int64_t j, std::int64_t k) {
    const T* first = v.first_node() + v.offset(0, j, k);
    if constexpr (std::is_same_v<T, float>)
      if (simd.rows != nullptr)
        return simd.none ? 0.0
                         : simd.rows(first, static_cast<std::size_t>(count), step[1], step[2], simd.lo, simd.hi);
    return row_largest_gradient(first, count, s.x, step, lo, hi);
  };
  const double largest =
      fold_rows(threads, std::max<std::int64_t>(d.z - 1, 1), std::max<std::int64_t>(d.y - 1, 1), 0.0, row,
                [](double a, double b) { return std::max(a, b); });
  return std::sqrt(largest);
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
bool inputs_hold(const TransferFunction& tf, double gradient, double voxel_length, double shade_change) {
  const auto within = [](double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; };
  if (!within(tf.unit_distance, 1e-15, 1e15) || !within(gradient, 0.0, 1e39) || !within(voxel_length, 0.0, 1e20) ||
      !within(shade_change, 0.0, 1e15))
    return false;
  if (!within(tf.range_lo, -3.5e38, 3.5e38) || !within(tf.range_hi, -3.5e38, 3.5e38)) return false;
  for (const ExtinctionStop& s : tf.extinction)
    if (!within(s.extinction, 0.0, 1e15) || !within(s.value, -3.5e38, 3.5e38)) return false;
  return true;
}

// The steepest change of the colormap's channels per value unit over the
// colour stops' segments that meet the values with extinction [lo, hi]
// (clamped to 1e30; a step between two stops of one position is a jump,
// which no step length resolves, and is left out).
double steepest_colour_slope(const TransferFunction& tf, double lo, double hi) {
  constexpr double kSteepest = 1e30;
  const double range = tf.range_hi - tf.range_lo;
  if (!(range > 0.0) || !(lo <= hi)) return 0.0;
  const auto& c = tf.colormap.stops();
  double steepest = 0.0;
  for (std::size_t k = 0; k + 1 < c.size(); ++k) {
    const double v0 = tf.range_lo + c[k].position * range, v1 = tf.range_lo + c[k + 1].position * range;
    if (!(v1 > v0) || v1 < lo || v0 > hi) continue;
    const double change = std::max({std::fabs(double(c[k + 1].color.r) - c[k].color.r),
                                    std::fabs(double(c[k + 1].color.g) - c[k].color.g),
                                    std::fabs(double(c[k + 1].color.b) - c[k].color.b)});
    steepest = std::max(steepest, change >= kSteepest * (v1 - v0) ? kSteepest : change / (v1 - v0));
  }
  return steepest;
}

// The trapezoidal rule's error in the colour a ray ends with, per unit of
// colour change over one step, where each step has optical depth x: in a
// region of constant extinction whose colour changes linearly along the
// ray it composites 1/2 + 1/(e^x - 1) - 1/x of one step's change too far
// (x/12 while x is small, 1/2 once a step is opaque).
double colour_error_share(double x) {
  if (x < 1e-4) return x / 12.0;
  if (x > 40.0) return 0.5 - 1.0 / x;
  return 0.5 + 1.0 / std::expm1(x) - 1.0 / x;
}

// The longest step within [0, longest] whose colour error, `change` of
// colour per voxel times colour_error_share(`depth` per voxel x step),
// stays within `budget` (the error grows with the step: bisection).
double colour_step(double change, double depth, double budget, double longest) {
  const auto error = [&](double step) { return change * step * colour_error_share(depth * step); };
  if (!(error(longest) > budget)) return longest;
  double lo = 0.0, hi = longest;
  for (int k = 0; k < 48; ++k) {
    const double mid = 0.5 * (lo + hi);
    (error(mid) > budget ? hi : lo) = mid;
  }
  return lo;
}

}  // namespace

float automatic_volume_step(const TransferFunction& tf, const AutomaticStepInputs& in) {
  constexpr double kLongest = 8.0;
  if (!inputs_hold(tf, in.gradient, in.voxel_length, in.shade_change)) return static_cast<float>(kLongest);
  double peak = 0.0, steepest = 0.0;
  const auto& s = tf.extinction;
  for (std::size_t k = 0; k < s.size(); ++k) {
    peak = std::max(peak, s[k].extinction);
    if (k + 1 < s.size() && s[k + 1].value > s[k].value)
      steepest = std::max(steepest, std::fabs(s[k + 1].extinction - s[k].extinction) / (s[k + 1].value - s[k].value));
  }
  if (!(peak > 0.0) || !(steepest > 0.0) || !(in.gradient > 0.0)) return static_cast<float>(kLongest);
  // The voxels the steepest feature spans along a ray, and its optical
  // depth over them.
  const double span = peak / steepest / in.gradient;
  const double depth_per_voxel = peak * in.voxel_length / tf.unit_distance;
  const double depth = depth_per_voxel * span;
  // Fitted to the sweeps of docs/accuracy.md: a translucent bump keeps
  // within the budget up to about its span, an opaque one up to a sixth of
  // it with the trapezoidal rule and a third of it pre-integrated. The
  // trapezoidal rule's error grows with the square of the optical depth of
  // a step, so its share falls with the square of the depth; the
  // pre-integrated one keeps the linear share that its sweeps need.
  const double opaque = std::min(depth, 1.0);
  double step = in.preintegrated ? span / (1.0 + 2.2 * opaque) : span / (1.0 + 5.0 * opaque * opaque);
  // Where the ray ends inside the volume, the colour it ends with.
  double lo = 0.0, hi = 0.0;
  extinction_support(tf, lo, hi);
  // A shaded sample's colour is the colormap's times the shade, which
  // follows the normal (a colour of at most 1).
  const double colour_change =
      std::min(steepest_colour_slope(tf, lo, hi) * in.gradient, 1e69) + std::min(in.shade_change, 1e3);
  step = std::min(step, colour_step(colour_change, depth_per_voxel, kColourErrorBudget, kLongest));
  return static_cast<float>(std::clamp(step, static_cast<double>(kSmallestAutomaticStep), kLongest));
}

}  // namespace vismo::detail
