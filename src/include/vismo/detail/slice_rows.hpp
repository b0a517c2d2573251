// Opaque slices' per-row set-up: each pixel's camera ray against every
// slice plane, in double precision, the nearest point inside the data
// domain and the box that owns it. The reference is one pixel at a time;
// backends may compute a row over vectors, bit for bit alike.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "vismo/camera.hpp"
#include "vismo/detail/ray_fields.hpp"
#include "vismo/vec3.hpp"

namespace vismo::detail {

/// A slice plane in set-up form: a point, the unit normal, and the axis
/// when the normal is axis-aligned (-1 otherwise): points on such a plane
/// keep its coordinate exactly, so a slice on a face of the domain is not
/// lost to rounding.
struct SlicePlane {
  Vec3d point;
  Vec3d normal;
  int axis = -1;
};

/// What the set-up of a row reads: the camera, the image size, the planes
/// and the boxes of the domain in the order every rank agrees on (a point
/// belongs to the first box that holds it, faces included).
struct SliceRowScene {
  const Camera* camera = nullptr;
  int width = 0, height = 0;
  const SlicePlane* planes = nullptr;
  std::size_t plane_count = 0;
  const Box3* boxes = nullptr;
  std::size_t box_count = 0;
};

/// One image row's nearest slice points, per pixel x (structure of arrays,
/// padded so that vector code needs no remainder loop): t = +inf where the
/// ray meets no slice inside the domain (slice, box and point are then
/// unset).
struct SliceRowPoints {
  std::vector<double> t, x, y, z;
  std::vector<std::int32_t> slice, box;

  /// Room for a row of `width` pixels.
  void resize(int width) {
    const std::size_t n = (static_cast<std::size_t>(width) + kMaxSimdLanes - 1) / kMaxSimdLanes * kMaxSimdLanes;
    for (auto* v : {&t, &x, &y, &z}) v->resize(n);
    for (auto* v : {&slice, &box}) v->resize(n);
  }
};

/// Fills `out` (resized for the row) for every pixel of image row y.
/// Implementations agree bit for bit with setup_slice_row.
using SliceRowSetup = void (*)(const SliceRowScene& scene, int y, SliceRowPoints& out);

/// Whether `box` holds `p`, faces included.
inline bool box_contains(const Box3& box, const Vec3d& p) {
  return p.x >= box.lo.x && p.x <= box.hi.x && p.y >= box.lo.y && p.y <= box.hi.y && p.z >= box.lo.z &&
         p.z <= box.hi.z;
}

/// The reference set-up, one pixel at a time: for each plane in order, a
/// point nearer than the best so far (t > 0: the eye on the plane is no
/// hit; a ray in or parallel to the plane meets none) replaces it when a
/// box holds it.
inline void setup_slice_row(const SliceRowScene& s, int y, SliceRowPoints& out) {
  for (int x = 0; x < s.width; ++x) {
    const Ray ray = s.camera->ray(x + 0.5, y + 0.5, s.width, s.height);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < s.plane_count; ++k) {
      const SlicePlane& plane = s.planes[k];
      const double denom = dot(ray.direction, plane.normal);
      if (denom == 0.0) continue;
      const double t = dot(plane.point - ray.origin, plane.normal) / denom;
      if (!(t > 0.0 && t < best)) continue;
      Vec3d point = ray.origin + ray.direction * t;
      if (plane.axis >= 0) point[plane.axis] = plane.point[plane.axis];
      std::size_t box = 0;
      while (box < s.box_count && !box_contains(s.boxes[box], point)) ++box;
      if (box == s.box_count) continue;
      best = t;
      const std::size_t i = static_cast<std::size_t>(x);
      out.slice[i] = static_cast<std::int32_t>(k);
      out.box[i] = static_cast<std::int32_t>(box);
      out.x[i] = point.x;
      out.y[i] = point.y;
      out.z[i] = point.z;
    }
    out.t[static_cast<std::size_t>(x)] = best;
  }
}

}  // namespace vismo::detail
