// Transfer functions of volume rendering: field value to colour and to
// extinction (opacity per unit length), so that opacity does not depend on
// the sampling step.
#pragma once

#include <vector>

#include "vismo/colormap.hpp"

namespace vismo {

/// Extinction `extinction` (per `TransferFunction::unit_distance` of world
/// length, >= 0) at field value `value`.
struct ExtinctionStop {
  double value = 0.0;
  double extinction = 0.0;
};

/// Emission-absorption: a region of constant value v and world length L lets
/// exp(-extinction(v) * L / unit_distance) of the light behind it through
/// and emits colormap((v - range_lo) / (range_hi - range_lo)) for the rest.
struct TransferFunction {
  Colormap colormap;
  double range_lo = 0.0;  ///< value mapped to colormap position 0
  double range_hi = 1.0;  ///< value mapped to colormap position 1
  /// Piecewise linear in value, values non-decreasing; zero outside
  /// [front().value, back().value]. Empty: the volume is invisible.
  std::vector<ExtinctionStop> extinction;
  /// World length over which an extinction of 1 leaves exp(-1) transmitted. > 0.
  double unit_distance = 1.0;

  /// A Gaussian bump of extinction: peak * exp(-((v - centre) / width)^2 / 2),
  /// sampled as control points out to 4 widths (zero beyond).
  static TransferFunction gaussian(double centre, double width, double peak, Colormap colormap, double range_lo,
                                   double range_hi);
  /// extinction at v (piecewise linear, zero outside the stops).
  double extinction_at(double v) const;
};

}  // namespace vismo
