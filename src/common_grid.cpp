#include "vismo/detail/common_grid.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <variant>

#include "require.hpp"

namespace vismo::detail {
namespace {

bool same_grid(const AnyField& a, const AnyField& b) {
  const auto grid = [](const AnyField& f) {
    return std::visit(
        [](const auto& v) {
          const Dims3 d = v.dims();
          return std::array<double, 9>{static_cast<double>(d.x), static_cast<double>(d.y), static_cast<double>(d.z),
                                       v.origin().x, v.origin().y, v.origin().z,
                                       v.spacing().x, v.spacing().y, v.spacing().z};
        },
        f);
  };
  return grid(a) == grid(b);
}

}  // namespace

void require_common_grid(const FieldSet& set) {
  for (std::size_t k = 1; k < set.size(); ++k)
    require(same_grid(set.front(), set[k]), "field '" + field_name(set[k]) +
                                                "': every field of a block must share its dims, origin and "
                                                "spacing (those of '" + field_name(set.front()) + "')");
  // Rays march in index space at world-length t, in float: direction
  // components scale as 1 / spacing and steps as spacing. Within these
  // bounds every product stays inside float's normal range (the run search
  // treats components below 1e-30 as 1e-30).
  const Vec3d spacing = std::visit([](const auto& v) { return v.spacing(); }, set.front());
  for (int a = 0; a < 3; ++a) {
    if (std::isfinite(spacing[a]) && spacing[a] >= 1e-20 && spacing[a] <= 1e20) continue;
    char value[32];
    std::snprintf(value, sizeof value, "%g", spacing[a]);
    throw InvalidArgument("field '" + field_name(set.front()) + "': spacing " + value + " along " + "xyz"[a] +
                          " is outside [1e-20, 1e20]; rescale the coordinates (and the camera with them)");
  }
}

}  // namespace vismo::detail
