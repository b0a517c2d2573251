// Cameras of explicit and orbit views.
#include "views.hpp"

#include <cmath>

namespace vismo::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3d unit_axis(int axis) {
  return {axis == 0 ? 1.0 : 0.0, axis == 1 ? 1.0 : 0.0, axis == 2 ? 1.0 : 0.0};
}

// Far enough that the bounding sphere of `domain` fills the vertical fov
// with a margin of 10%.
double fitting_distance(const Box3& domain, double fov_deg) {
  const double radius = 0.5 * length(domain.hi - domain.lo);
  return 1.1 * radius / std::sin(0.5 * fov_deg * kPi / 180.0);
}

}  // namespace

Camera view_camera(const ViewSpec& view, const Box3& domain) {
  const Vec3d centre = (domain.lo + domain.hi) * 0.5;
  const Vec3d axis = unit_axis(view.axis);
  if (view.eye) {
    // Up defaults to the orbit axis unless that is the view direction.
    const Vec3d target = view.target.value_or(centre);
    Vec3d up = view.up.value_or(axis);
    if (!view.up && length(cross(normalize(target - *view.eye), up)) < 1e-6) up = unit_axis((view.axis + 1) % 3);
    return Camera::perspective(*view.eye, target, up, view.fov_deg);
  }
  const Vec3d first = unit_axis((view.axis + 1) % 3);
  const Vec3d second = cross(axis, first);
  const double az = view.azimuth_deg * kPi / 180.0;
  const double el = view.elevation_deg * kPi / 180.0;
  const Vec3d around = first * std::cos(az) + second * std::sin(az);
  const Vec3d direction = around * std::cos(el) + axis * std::sin(el);
  const Vec3d target = view.center.value_or(centre);
  const double distance = view.distance.value_or(fitting_distance(domain, view.fov_deg));
  // Looking straight along the axis, up is the azimuth's direction instead.
  const bool along_axis = std::fabs(view.elevation_deg) > 89.999;
  const Vec3d up = view.up.value_or(along_axis ? around * -std::copysign(1.0, view.elevation_deg) : axis);
  return Camera::perspective(target + direction * distance, target, up, view.fov_deg);
}

}  // namespace vismo::detail
