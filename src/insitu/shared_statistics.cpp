// Statistics shared across the scenes and views of one publish.
#include "shared_statistics.hpp"

#include <cmath>
#include <limits>

namespace vismo::detail {
namespace {

template <class T>
void widen(const FieldView<T>& v, double& lo, double& hi) {
  for (std::int64_t k = 0; k < v.dims().z; ++k)
    for (std::int64_t j = 0; j < v.dims().y; ++j)
      for (std::int64_t i = 0; i < v.dims().x; ++i) {
        const double value = static_cast<double>(v(i, j, k));
        lo = value < lo ? value : lo;  // NaN compares false: skipped
        hi = value > hi ? value : hi;
      }
}

}  // namespace

ValueRange SharedStatistics::extrema(const std::string& field) {
  if (auto it = extrema_.find(field); it != extrema_.end()) return it->second;
  double bounds[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi = -bounds[1];
  for (const AnyField& f : fields_.blocks(field)) std::visit([&](const auto& v) { widen(v, bounds[0], hi); }, f);
  bounds[1] = -hi;  // one min-reduction for both ends
  comm_.allreduce(bounds, 2, ReduceOp::min);
  const ValueRange range{bounds[0], -bounds[1]};
  return extrema_[field] = range;
}

Moments SharedStatistics::moments(const std::string& field) {
  if (auto it = moments_.find(field); it != moments_.end()) return it->second;
  return moments_[field] = global_field_moments(comm_, fields_.blocks(field));
}

Scene SharedStatistics::resolve(const Scene& scene, const std::string& scene_key) {
  Scene out = scene;
  for (std::size_t i = 0; i < out.isosurfaces.size(); ++i) {
    Isosurface& iso = out.isosurfaces[i];
    if (!iso.statistic) continue;
    const Moments m = moments(iso.field);
    if (m.count == 0)
      throw InvalidArgument(scene_key + ".isosurfaces[" + std::to_string(i) + "]: field '" + iso.field +
                            "' has no nodes on any rank");
    iso.level = m.mean + iso.statistic->sigmas * m.standard_deviation();
    iso.statistic.reset();
  }
  for (Slice& slice : out.slices)
    if (!slice.range) slice.range = extrema(slice.field);
  return out;
}

}  // namespace vismo::detail
