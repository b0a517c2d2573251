// Colormap interpolation and validation; the built-in maps' control points.
#include "vismo/colormap.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "vismo/error.hpp"

namespace vismo {

Colormap::Colormap() : stops_{{0.0, Color{0, 0, 0}}, {1.0, Color{1, 1, 1}}} {}

Colormap::Colormap(std::vector<ColorStop> stops) : stops_(std::move(stops)) {
  if (stops_.empty()) throw InvalidArgument("colormap: at least one control point is needed");
  for (std::size_t k = 0; k < stops_.size(); ++k) {
    const ColorStop& s = stops_[k];
    const std::string key = "colormap stop " + std::to_string(k);
    if (!(std::isfinite(s.position) && s.position >= 0.0 && s.position <= 1.0))
      throw InvalidArgument(key + ": position must lie in [0, 1], got " + std::to_string(s.position));
    if (k > 0 && s.position < stops_[k - 1].position)
      throw InvalidArgument(key + ": positions must not decrease");
    for (float c : {s.color.r, s.color.g, s.color.b})
      if (!(std::isfinite(c) && c >= 0.0f)) throw InvalidArgument(key + ": colour must be finite and non-negative");
  }
}

Color Colormap::at(double u) const {
  if (!(u > 0.0)) u = 0.0;  // NaN too
  if (u > 1.0) u = 1.0;
  if (u <= stops_.front().position) return stops_.front().color;
  if (u >= stops_.back().position) return stops_.back().color;
  // First stop beyond u; the one before it is at or below u.
  const auto hi = std::upper_bound(stops_.begin(), stops_.end(), u,
                                   [](double v, const ColorStop& s) { return v < s.position; });
  const ColorStop& b = *hi;
  const ColorStop& a = *(hi - 1);
  const double span = b.position - a.position;
  const float w = span > 0.0 ? static_cast<float>((u - a.position) / span) : 1.0f;
  return Color{a.color.r + w * (b.color.r - a.color.r), a.color.g + w * (b.color.g - a.color.g),
               a.color.b + w * (b.color.b - a.color.b)};
}

}  // namespace vismo
