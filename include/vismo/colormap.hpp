// Colormaps: a value in [0, 1] to a colour, by linear interpolation between
// control points (not necessarily equidistant), plus the built-in maps.
#pragma once

#include <string>
#include <vector>

#include "vismo/color.hpp"

namespace vismo {

/// One control point: `color` at `position` in [0, 1].
struct ColorStop {
  double position = 0.0;
  Color color;
};

class Colormap {
 public:
  /// Grey: black at 0, white at 1.
  Colormap();
  /// At least one stop; positions finite, in [0, 1] and non-decreasing (two
  /// equal positions make a step). Throws InvalidArgument naming the stop.
  explicit Colormap(std::vector<ColorStop> stops);
  /// "grey" (also "gray"), "viridis", "plasma", "coolwarm"; throws
  /// InvalidArgument naming the map and listing the known ones.
  static Colormap named(const std::string& name);

  /// The colour at u, clamped to [0, 1] (NaN maps to position 0).
  Color at(double u) const;
  const std::vector<ColorStop>& stops() const { return stops_; }

 private:
  std::vector<ColorStop> stops_;
};

/// Names Colormap::named() accepts, in the order --help lists them.
std::vector<std::string> colormap_names();

}  // namespace vismo
