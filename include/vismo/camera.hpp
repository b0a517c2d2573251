// A pinhole (perspective) or orthographic camera in world coordinates.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "vismo/error.hpp"
#include "vismo/vec3.hpp"

namespace vismo {

enum class Projection { perspective, orthographic };

/// A world-space ray: origin plus unit direction; t is world distance.
struct Ray {
  Vec3d origin;
  Vec3d direction;
};

/// Maps image pixels to world-space rays. Pixel (x, y): x to the right,
/// y downwards; its ray passes through the pixel centre (x + 0.5, y + 0.5).
class Camera {
 public:
  /// Vertical field of view `fov_y_deg` in degrees, 0 < fov < 180.
  /// Throws InvalidArgument when eye == target, up is parallel to the view
  /// direction, or any input is non-finite.
  static Camera perspective(Vec3d eye, Vec3d target, Vec3d up, double fov_y_deg) {
    require_finite(eye, target, up, "eye, target and up");
    return perspective_along(eye, view_between(eye, target), up, fov_y_deg, "camera: eye equals target");
  }

  /// `view_height` is the world-space height the image spans.
  static Camera orthographic(Vec3d eye, Vec3d target, Vec3d up, double view_height) {
    require_finite(eye, target, up, "eye, target and up");
    return orthographic_along(eye, view_between(eye, target), up, view_height, "camera: eye equals target");
  }

  /// An explicit basis: `forward` is the view direction; right and up span
  /// the image plane. The three are orthonormalised (forward kept, up
  /// adjusted, right recomputed). `size` is the fov (perspective, degrees)
  /// or the view height (orthographic).
  static Camera from_basis(Projection projection, Vec3d eye, Vec3d forward, Vec3d up, double size) {
    require_finite(eye, forward, up, "eye, forward and up");
    // forward is used as given: recovering it as (eye + forward) - eye would
    // lose it to rounding when the eye sits at large coordinates.
    constexpr const char* kZeroForward = "camera: forward vector is zero";
    return projection == Projection::perspective ? perspective_along(eye, forward, up, size, kZeroForward)
                                                 : orthographic_along(eye, forward, up, size, kZeroForward);
  }

  Projection projection() const { return projection_; }
  Vec3d eye() const { return eye_; }
  Vec3d forward() const { return forward_; }
  Vec3d right() const { return right_; }
  Vec3d up() const { return up_; }
  double fov_y_deg() const { return fov_y_deg_; }
  double half_height() const { return half_height_; }

  /// The ray through pixel centre (px, py) given in continuous pixel units
  /// (pass x + 0.5, y + 0.5 for pixel (x, y)) of a width x height image.
  Ray ray(double px, double py, int width, int height) const {
    const double aspect = static_cast<double>(width) / static_cast<double>(height);
    const double u = (2.0 * px / width - 1.0) * half_height_ * aspect;
    const double v = (1.0 - 2.0 * py / height) * half_height_;
    if (projection_ == Projection::perspective) {
      return {eye_, normalize(forward_ + right_ * u + up_ * v)};
    }
    return {eye_ + right_ * u + up_ * v, forward_};
  }

 private:
  static constexpr double kPi = 3.14159265358979323846;

  static void require_finite(Vec3d a, Vec3d b, Vec3d c, const char* names) {
    if (!is_finite(a) || !is_finite(b) || !is_finite(c))
      throw InvalidArgument(std::string("camera: ") + names + " must be finite");
  }

  /// target - eye, refused before it is computed when it would overflow (a
  /// host that traps FE_OVERFLOW would die of the subtraction): halves
  /// cannot overflow, and their difference shows whether the whole would.
  static Vec3d view_between(Vec3d eye, Vec3d target) {
    const double half_largest = 0.5 * std::numeric_limits<double>::max();
    for (int axis = 0; axis < 3; ++axis)
      if (std::fabs(0.5 * target[axis] - 0.5 * eye[axis]) > half_largest)
        throw InvalidArgument("camera: eye and target are too far apart to be finite");
    return target - eye;
  }

  static Camera perspective_along(Vec3d eye, Vec3d view, Vec3d up, double fov_y_deg, const char* zero_view) {
    // Quiet compares: a NaN fov is refused without raising FE_INVALID.
    if (!(std::isgreater(fov_y_deg, 0.0) && std::isless(fov_y_deg, 180.0)))
      throw InvalidArgument("camera: fov must lie in (0, 180) degrees, got " + std::to_string(fov_y_deg));
    Camera c = look_along(Projection::perspective, eye, view, up, zero_view);
    c.fov_y_deg_ = fov_y_deg;
    c.half_height_ = std::tan(fov_y_deg * 0.5 * kPi / 180.0);
    return c;
  }

  static Camera orthographic_along(Vec3d eye, Vec3d view, Vec3d up, double view_height,
                                   const char* zero_view) {
    if (!std::isfinite(view_height) || !(view_height > 0.0))
      throw InvalidArgument("camera: orthographic view height must be positive and finite");
    Camera c = look_along(Projection::orthographic, eye, view, up, zero_view);
    c.half_height_ = 0.5 * view_height;
    return c;
  }

  /// `v` divided by its largest component magnitude: its length then cannot
  /// overflow or underflow. Zero stays zero.
  static Vec3d rescaled(Vec3d v) {
    const double m = std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
    return m > 0.0 ? v / m : v;
  }

  static Camera look_along(Projection projection, Vec3d eye, Vec3d view, Vec3d up, const char* zero_view) {
    // eye and target are finite; their difference overflows only when they are ~1e308 apart.
    if (!is_finite(view)) throw InvalidArgument("camera: eye and target are too far apart to be finite");
    const Vec3d v = rescaled(view);
    const double view_len = length(v);
    if (!(view_len > 0.0)) throw InvalidArgument(zero_view);
    const Vec3d u = rescaled(up);
    const double up_len = length(u);
    if (!(up_len > 0.0)) throw InvalidArgument("camera: up vector is zero");
    Camera c;
    c.projection_ = projection;
    c.eye_ = eye;
    c.forward_ = v / view_len;
    const Vec3d r = cross(c.forward_, u / up_len);
    const double r_len = length(r);
    // sin of the angle between up and the view direction; 1e-9 rad is parallel.
    if (!(r_len > 1e-9)) throw InvalidArgument("camera: up is parallel to the view direction");
    c.right_ = r / r_len;
    c.up_ = cross(c.right_, c.forward_);
    return c;
  }

  Projection projection_ = Projection::perspective;
  Vec3d eye_{0, 0, 1};
  Vec3d forward_{0, 0, -1};
  Vec3d right_{1, 0, 0};
  Vec3d up_{0, 1, 0};
  double fov_y_deg_ = 30.0;
  double half_height_ = 0.2679491924311227;  // tan(15 deg)
};

}  // namespace vismo
