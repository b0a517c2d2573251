// Moments of field blocks (two passes per row, rows merged pairwise) and the
// resolution of isosurface levels given as mean + k sigma.
#include "vismo/statistics.hpp"

#include <cmath>
#include <string>
#include <variant>

#include "composite/wire.hpp"

namespace vismo {

double Moments::standard_deviation() const { return std::sqrt(variance()); }

Moments merge_moments(const Moments& a, const Moments& b) {
  if (a.count == 0) return b;
  if (b.count == 0) return a;
  Moments out;
  out.count = a.count + b.count;
  const double na = static_cast<double>(a.count), nb = static_cast<double>(b.count);
  const double n = static_cast<double>(out.count);
  const double delta = b.mean - a.mean;
  // Chan et al.: the weighted mean moves by delta * nb / n; M2 gains the
  // spread between the two means. Both terms are differences, never a
  // difference of large sums of squares.
  out.mean = a.mean + delta * (nb / n);
  out.m2 = a.m2 + b.m2 + delta * delta * (na * nb / n);
  return out;
}

namespace {

template <class T>
Moments view_moments(const FieldView<T>& v) {
  Moments total;
  // Owned nodes only: a disjoint block's gap node is its neighbour's.
  const Dims3 d = v.owned_dims();
  const std::int64_t nx = d.x;
  const std::ptrdiff_t sx = v.strides().x;
  for (std::int64_t k = 0; k < d.z; ++k) {
    for (std::int64_t j = 0; j < d.y; ++j) {
      const T* row = v.first_node() + v.offset(0, j, k);
      // Two passes over one row (in cache): its mean, then squared deviations.
      double sum = 0;
      for (std::int64_t i = 0; i < nx; ++i) sum += static_cast<double>(row[i * sx]);
      if (!std::isfinite(sum)) {
        for (std::int64_t i = 0; i < nx; ++i)
          if (!std::isfinite(static_cast<double>(row[i * sx]))) throw_non_finite_node(v, i, j, k);
        throw InvalidArgument("field '" + v.name() + "': the values of row (j, k) = (" + std::to_string(j) + ", " +
                              std::to_string(k) + ") overflow a double sum");
      }
      Moments r;
      r.count = nx;
      r.mean = sum / static_cast<double>(nx);
      double m2 = 0;
      for (std::int64_t i = 0; i < nx; ++i) {
        const double dev = static_cast<double>(row[i * sx]) - r.mean;
        m2 += dev * dev;
      }
      r.m2 = m2;
      total = merge_moments(total, r);
    }
  }
  return total;
}

}  // namespace

Moments field_moments(const AnyField& block) {
  return std::visit([](const auto& v) { return view_moments(v); }, block);
}

bool has_level_statistics(const Scene& scene) {
  for (const Isosurface& s : scene.isosurfaces)
    if (s.statistic) return true;
  return false;
}

Scene resolve_level_statistics(const Scene& scene, const Moments& moments) {
  Scene out = scene;
  for (std::size_t k = 0; k < out.isosurfaces.size(); ++k) {
    Isosurface& s = out.isosurfaces[k];
    if (!s.statistic) continue;
    const std::string key = "scene.isosurfaces[" + std::to_string(k) + "].statistic";
    if (!std::isfinite(s.statistic->sigmas)) throw InvalidArgument(key + ".sigmas must be finite");
    if (moments.count == 0) throw InvalidArgument(key + ": the field has no values to take statistics of");
    s.level = moments.mean + s.statistic->sigmas * moments.standard_deviation();
    s.statistic.reset();
  }
  return out;
}

Scene resolve_level_statistics(const Scene& scene, const std::vector<AnyField>& blocks) {
  if (!has_level_statistics(scene)) return scene;
  Moments total;
  for (const AnyField& b : blocks) total = merge_moments(total, field_moments(b));
  return resolve_level_statistics(scene, total);
}

Scene resolve_level_statistics(const Scene& scene, const std::vector<FieldSet>& blocks) {
  Scene out = scene;
  for (std::size_t k = 0; k < scene.isosurfaces.size(); ++k) {
    const Isosurface& s = scene.isosurfaces[k];
    if (!s.statistic) continue;
    // Resolve isosurface k alone, over the blocks' copies of its field.
    Scene one = scene;
    one.isosurfaces = {s};
    const std::string key = "scene.isosurfaces[" + std::to_string(k) + "]";
    out.isosurfaces[k] = resolve_level_statistics(one, select_fields(blocks, s.field, key)).isosurfaces.front();
  }
  return out;
}

Moments global_field_moments(Communicator& comm, const std::vector<AnyField>& blocks) {
  std::vector<Moments> mine;
  std::string error;
  try {
    for (const AnyField& b : blocks) mine.push_back(field_moments(b));
  } catch (const std::exception& e) {
    error = e.what();
  }
  detail::ByteWriter w;
  w.put_vector(mine);
  Moments total;
  for (const ByteBuffer& payload : agree_and_gather(comm, error, w.take())) {
    detail::ByteReader in(payload, "global_field_moments");
    for (const Moments& m : in.get_vector<Moments>()) total = merge_moments(total, m);
  }
  return total;
}

}  // namespace vismo
