// Transfer-function helpers.
#include "vismo/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace vismo {

TransferFunction TransferFunction::gaussian(double centre, double width, double peak, Colormap colormap,
                                            double range_lo, double range_hi) {
  TransferFunction tf;
  tf.colormap = std::move(colormap);
  tf.range_lo = range_lo;
  tf.range_hi = range_hi;
  // 65 control points over +-4 widths: piecewise-linear error below 0.2% of the peak.
  constexpr int kPoints = 65;
  for (int k = 0; k < kPoints; ++k) {
    const double x = -4.0 + 8.0 * k / (kPoints - 1);
    const double e = k == 0 || k == kPoints - 1 ? 0.0 : peak * std::exp(-0.5 * x * x);
    tf.extinction.push_back({centre + x * width, e});
  }
  return tf;
}

double TransferFunction::extinction_at(double v) const {
  if (extinction.empty() || !(v >= extinction.front().value) || v > extinction.back().value) return 0.0;
  const auto hi = std::upper_bound(extinction.begin(), extinction.end(), v,
                                   [](double x, const ExtinctionStop& s) { return x < s.value; });
  if (hi == extinction.end()) return extinction.back().extinction;
  const ExtinctionStop& b = *hi;
  const ExtinctionStop& a = *(hi - 1);
  const double span = b.value - a.value;
  const double w = span > 0.0 ? (v - a.value) / span : 1.0;
  return a.extinction + w * (b.extinction - a.extinction);
}

}  // namespace vismo
