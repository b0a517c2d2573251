// Viewpoints of a scene: explicit cameras and orbits around a point, and
// the paper's "n views around an axis".
#pragma once

#include <optional>
#include <string>

#include "vismo/camera.hpp"
#include "vismo/vec3.hpp"

namespace vismo::detail {

/// One viewpoint, world coordinates. Explicit when `eye` is set; otherwise an
/// orbit: the eye at `distance` from `center` (default: the domain's centre
/// and a distance that fits the domain's bounding sphere in the view),
/// `azimuth` degrees around `axis` (from the first axis after it: x for z,
/// y for x, z for y) and `elevation` degrees above the plane normal to it.
struct ViewSpec {
  std::string name;
  std::optional<Vec3d> eye;
  std::optional<Vec3d> target;  ///< explicit: default the domain's centre
  std::optional<Vec3d> up;      ///< default: the orbit axis
  double fov_deg = 30.0;
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
  std::optional<double> distance;
  std::optional<Vec3d> center;
  int axis = 2;  ///< 0 x, 1 y, 2 z
};

/// The camera of `view` for a domain spanning `domain` (the union of every
/// rank's blocks). Throws InvalidArgument (from Camera) for a degenerate one.
Camera view_camera(const ViewSpec& view, const Box3& domain);

}  // namespace vismo::detail
