// Camera: the rays of perspective and orthographic cameras, the orthonormal basis, and the errors
// that degenerate or non-finite input must raise.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "vismo/camera.hpp"

namespace {

using vismo::Camera;
using vismo::Projection;
using vismo::Ray;
using vismo::Vec3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double degrees_between(Vec3d a, Vec3d b) {
  const double c = vismo::dot(vismo::normalize(a), vismo::normalize(b));
  // atan2 of |cross| and dot keeps precision near 0 and 180 degrees, where acos does not.
  return std::atan2(vismo::length(vismo::cross(vismo::normalize(a), vismo::normalize(b))), c) * 180.0 / kPi;
}

void expect_near_vec(Vec3d a, Vec3d b, double tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

void expect_orthonormal_right_handed(const Camera& c) {
  EXPECT_NEAR(vismo::length(c.forward()), 1.0, 1e-15);
  EXPECT_NEAR(vismo::length(c.right()), 1.0, 1e-15);
  EXPECT_NEAR(vismo::length(c.up()), 1.0, 1e-15);
  EXPECT_NEAR(vismo::dot(c.forward(), c.right()), 0.0, 1e-15);
  EXPECT_NEAR(vismo::dot(c.forward(), c.up()), 0.0, 1e-15);
  EXPECT_NEAR(vismo::dot(c.right(), c.up()), 0.0, 1e-15);
  // x to the right and y up on screen while looking along forward: right x up points back at the viewer.
  expect_near_vec(vismo::cross(c.right(), c.up()), -c.forward(), 1e-15);
}

TEST(Camera, PerspectiveCentrePixelRayIsTheForwardAxis) {
  const Vec3d eye{1, 2, 3}, target{-2, 0.5, -1};
  const Camera c = Camera::perspective(eye, target, {0, 1, 0}, 30.0);
  expect_near_vec(c.forward(), vismo::normalize(target - eye), 1e-15);
  for (const auto& [w, h] : {std::pair{64, 32}, std::pair{33, 17}, std::pair{1, 1}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    const Ray r = c.ray(w / 2.0, h / 2.0, w, h);
    EXPECT_EQ(r.origin, eye);
    expect_near_vec(r.direction, c.forward(), 1e-15);
  }
  // For odd sizes the middle pixel's centre is the image centre.
  expect_near_vec(c.ray(16 + 0.5, 8 + 0.5, 33, 17).direction, c.forward(), 1e-15);
}

TEST(Camera, PerspectiveEdgeAndCornerRaysMatchFovAndAspect) {
  for (const double fov : {10.0, 30.0, 90.0, 150.0}) {
    for (const auto& [w, h] : {std::pair{64, 32}, std::pair{40, 10}, std::pair{16, 48}}) {
      SCOPED_TRACE("fov " + std::to_string(fov) + ", " + std::to_string(w) + "x" + std::to_string(h));
      const Camera c = Camera::perspective({0.3, -1, 2}, {4, 2, -7}, {0, 0, 1}, fov);
      const double aspect = static_cast<double>(w) / h, tan_half = std::tan(fov * kPi / 360.0);
      EXPECT_NEAR(c.half_height(), tan_half, 1e-15 * tan_half);
      // Middle of the top edge: half the vertical fov, straight up.
      const Ray top = c.ray(w / 2.0, 0, w, h);
      EXPECT_NEAR(degrees_between(top.direction, c.forward()), fov / 2, 1e-9);
      EXPECT_NEAR(vismo::dot(top.direction, c.right()), 0.0, 1e-15);
      EXPECT_GT(vismo::dot(top.direction, c.up()), 0.0);
      // Middle of the left edge: the horizontal half-angle follows from the aspect ratio.
      const Ray left = c.ray(0, h / 2.0, w, h);
      EXPECT_NEAR(degrees_between(left.direction, c.forward()), std::atan(tan_half * aspect) * 180 / kPi,
                  1e-9);
      EXPECT_LT(vismo::dot(left.direction, c.right()), 0.0);
      // Image corners: top left is up and left, bottom right down and right, both at the diagonal angle.
      const double diagonal = std::atan(tan_half * std::sqrt(1 + aspect * aspect)) * 180 / kPi;
      const Ray top_left = c.ray(0, 0, w, h), bottom_right = c.ray(w, h, w, h);
      EXPECT_NEAR(degrees_between(top_left.direction, c.forward()), diagonal, 1e-9);
      EXPECT_NEAR(degrees_between(bottom_right.direction, c.forward()), diagonal, 1e-9);
      EXPECT_GT(vismo::dot(top_left.direction, c.up()), 0.0);
      EXPECT_LT(vismo::dot(top_left.direction, c.right()), 0.0);
      EXPECT_LT(vismo::dot(bottom_right.direction, c.up()), 0.0);
      EXPECT_GT(vismo::dot(bottom_right.direction, c.right()), 0.0);
      EXPECT_NEAR(vismo::length(top_left.direction), 1.0, 1e-15);
    }
  }
}

TEST(Camera, PerspectivePixelCentresAreEvenlySpacedOnTheImagePlane) {
  // On the plane one unit ahead, neighbouring pixel centres are 2 tan(fov/2) / height apart both ways
  // (square pixels).
  const Camera c = Camera::perspective({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 60.0);
  const int w = 30, h = 20;
  const double pitch = 2 * std::tan(30 * kPi / 180) / h;
  for (int y = 0; y < h; y += 7)
    for (int x = 0; x < w; x += 5) {
      const Vec3d d = c.ray(x + 0.5, y + 0.5, w, h).direction;
      const Vec3d on_plane = d / vismo::dot(d, c.forward());
      EXPECT_NEAR(vismo::dot(on_plane, c.right()), (x + 0.5 - w / 2.0) * pitch, 1e-14);
      EXPECT_NEAR(vismo::dot(on_plane, c.up()), (h / 2.0 - y - 0.5) * pitch, 1e-14);
    }
}

TEST(Camera, OrthographicRaysAreParallelAndSpanTheViewHeight) {
  const Vec3d eye{5, 1, -2}, target{0, 0, 0};
  const double view_height = 3.0;
  const Camera c = Camera::orthographic(eye, target, {0, 1, 0}, view_height);
  EXPECT_EQ(c.projection(), Projection::orthographic);
  const int w = 24, h = 12;
  const double pitch = view_height / h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Ray r = c.ray(x + 0.5, y + 0.5, w, h);
      EXPECT_EQ(r.direction, c.forward());
      // Origins lie on the image plane through the eye, one pixel pitch apart.
      const Vec3d offset = r.origin - eye;
      EXPECT_NEAR(vismo::dot(offset, c.forward()), 0.0, 1e-14);
      EXPECT_NEAR(vismo::dot(offset, c.right()), (x + 0.5 - w / 2.0) * pitch, 1e-14);
      EXPECT_NEAR(vismo::dot(offset, c.up()), (h / 2.0 - y - 0.5) * pitch, 1e-14);
    }
  // The image edges are half the view height above and below the eye.
  EXPECT_NEAR(vismo::dot(c.ray(w / 2.0, 0, w, h).origin - eye, c.up()), view_height / 2, 1e-14);
}

TEST(Camera, LookAtBuildsARightHandedOrthonormalBasis) {
  // An up vector that is neither unit length nor perpendicular to the view.
  const Camera c = Camera::perspective({0, 0, 5}, {0, 0, 0}, {0.3, 2.0, 0.7}, 45.0);
  expect_orthonormal_right_handed(c);
  expect_near_vec(c.forward(), {0, 0, -1}, 1e-15);
  // Up is the given up made perpendicular to the view: it stays in the plane of view and given up.
  EXPECT_NEAR(vismo::dot(c.up(), vismo::cross(c.forward(), Vec3d{0.3, 2.0, 0.7})), 0.0, 1e-15);
  EXPECT_GT(vismo::dot(c.up(), Vec3d{0.3, 2.0, 0.7}), 0.0);
  // The conventional view: looking down -z with +y up puts +x on the right.
  const Camera standard = Camera::perspective({0, 0, 1}, {0, 0, 0}, {0, 1, 0}, 30.0);
  expect_near_vec(standard.right(), {1, 0, 0}, 1e-15);
  expect_near_vec(standard.up(), {0, 1, 0}, 1e-15);
}

TEST(Camera, ExplicitBasisKeepsForwardAndOrthonormalisesUp) {
  for (const Projection p : {Projection::perspective, Projection::orthographic}) {
    const Vec3d forward{0.3, -0.2, -2.0}, up{0.5, 1.0, 0.1};
    const Camera c = Camera::from_basis(p, {1, 2, 3}, forward, up, p == Projection::perspective ? 40.0 : 2.5);
    EXPECT_EQ(c.projection(), p);
    expect_orthonormal_right_handed(c);
    expect_near_vec(c.forward(), vismo::normalize(forward), 1e-15);
    expect_near_vec(c.right(), vismo::normalize(vismo::cross(forward, up)), 1e-15);
    EXPECT_GT(vismo::dot(c.up(), up), 0.0);
    if (p == Projection::perspective) {
      EXPECT_EQ(c.fov_y_deg(), 40.0);
    } else {
      EXPECT_EQ(c.half_height(), 1.25);
    }
  }
}

TEST(Camera, ExplicitBasisFarFromTheOriginKeepsForwardExactly) {
  // Simulations in physical units put the eye at large coordinates (1e17 cm is ~0.03 pc). The view
  // direction must not be recovered as (eye + forward) - eye, which loses it to rounding there.
  const Vec3d eye{1e17, -3e16, 5e16}, forward{0.3, -0.2, -1.0};
  const Camera c = Camera::from_basis(Projection::perspective, eye, forward, {0, 1, 0}, 30.0);
  expect_near_vec(c.forward(), vismo::normalize(forward), 1e-15);
  expect_orthonormal_right_handed(c);
  const Camera o = Camera::from_basis(Projection::orthographic, eye, forward, {0, 1, 0}, 1e15);
  expect_near_vec(o.forward(), vismo::normalize(forward), 1e-15);
}

TEST(Camera, HugeAndTinyVectorsGiveTheSameBasis) {
  // Only directions matter; lengths near the limits of double must neither overflow nor underflow.
  const Camera reference = Camera::perspective({0, 0, 0}, {0, 0, -1}, {0, 1, 0.1}, 30);
  for (const double scale : {1e-200, 1e200}) {
    SCOPED_TRACE("scale " + std::to_string(scale));
    const Camera c = Camera::from_basis(Projection::perspective, {0, 0, 0}, Vec3d{0, 0, -1} * scale,
                                        Vec3d{0, 1, 0.1} * scale, 30);
    expect_near_vec(c.forward(), reference.forward(), 1e-15);
    expect_near_vec(c.up(), reference.up(), 1e-15);
    expect_near_vec(c.right(), reference.right(), 1e-15);
  }
}

// --- errors ---

template <class Fn>
void expect_camera_error(Fn&& make, const std::string& what) {
  try {
    make();
    ADD_FAILURE() << "no exception; expected one about " << what;
  } catch (const vismo::InvalidArgument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("camera"), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << "message does not say '" << what << "': " << message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

TEST(CameraErrors, EyeEqualToTargetThrows) {
  expect_camera_error([] { Camera::perspective({1, 2, 3}, {1, 2, 3}, {0, 1, 0}, 30); }, "eye equals target");
  expect_camera_error([] { Camera::orthographic({1, 2, 3}, {1, 2, 3}, {0, 1, 0}, 1); }, "eye equals target");
}

TEST(CameraErrors, ZeroForwardInExplicitBasisThrows) {
  expect_camera_error(
      [] {
        Camera::from_basis(Projection::perspective, {1, 2, 3}, {0, 0, 0}, {0, 1, 0}, 30);
      },
      "zero");
}

TEST(CameraErrors, UpParallelToViewThrows) {
  expect_camera_error([] { Camera::perspective({0, 0, 0}, {0, 5, 0}, {0, 1, 0}, 30); }, "parallel");
  expect_camera_error([] { Camera::perspective({0, 0, 0}, {0, 5, 0}, {0, -3, 0}, 30); }, "parallel");
  expect_camera_error([] { Camera::orthographic({1, 1, 1}, {2, 2, 2}, {1, 1, 1}, 1); }, "parallel");
  // Parallel up to rounding (1e-12 rad off) still cannot give a basis.
  expect_camera_error([] { Camera::perspective({0, 0, 0}, {0, 0, -1}, {1e-12, 0, 1}, 30); }, "parallel");
  // Clearly not parallel: fine.
  EXPECT_NO_THROW(Camera::perspective({0, 0, 0}, {0, 0, -1}, {1e-3, 0, 1}, 30));
}

TEST(CameraErrors, ZeroUpThrows) {
  expect_camera_error([] { Camera::perspective({0, 0, 1}, {0, 0, 0}, {0, 0, 0}, 30); }, "up vector is zero");
}

TEST(CameraErrors, FovOutsideZeroTo180Throws) {
  for (const double fov : {0.0, -10.0, 180.0, 180.0001, 1000.0, kNaN, kInf, -kInf}) {
    SCOPED_TRACE("fov " + std::to_string(fov));
    expect_camera_error([&] { Camera::perspective({0, 0, 1}, {0, 0, 0}, {0, 1, 0}, fov); }, "fov");
  }
  EXPECT_NO_THROW(Camera::perspective({0, 0, 1}, {0, 0, 0}, {0, 1, 0}, 1e-3));
  EXPECT_NO_THROW(Camera::perspective({0, 0, 1}, {0, 0, 0}, {0, 1, 0}, 179.9));
}

TEST(CameraErrors, NonPositiveOrNonFiniteOrthographicHeightThrows) {
  for (const double height : {0.0, -1.0, kNaN, kInf}) {
    SCOPED_TRACE("height " + std::to_string(height));
    expect_camera_error(
        [&] {
          Camera::orthographic({0, 0, 1}, {0, 0, 0}, {0, 1, 0}, height);
        },
        "view height");
  }
}

TEST(CameraErrors, NonFiniteEyeTargetOrUpThrows) {
  for (const double bad : {kNaN, kInf, -kInf}) {
    SCOPED_TRACE(std::to_string(bad));
    expect_camera_error([&] { Camera::perspective({bad, 0, 1}, {0, 0, 0}, {0, 1, 0}, 30); }, "finite");
    expect_camera_error([&] { Camera::perspective({0, 0, 1}, {0, bad, 0}, {0, 1, 0}, 30); }, "finite");
    expect_camera_error([&] { Camera::perspective({0, 0, 1}, {0, 0, 0}, {0, 1, bad}, 30); }, "finite");
    expect_camera_error([&] { Camera::orthographic({0, 0, 1}, {0, 0, 0}, {bad, 1, 0}, 2); }, "finite");
    expect_camera_error(
        [&] {
          Camera::from_basis(Projection::perspective, {0, 0, 1}, {0, 0, bad}, {0, 1, 0}, 30);
        },
        "finite");
  }
  // Finite but so large that the view vector overflows.
  expect_camera_error(
      [] {
        Camera::perspective({-1e308, 0, 0}, {1e308, 0, 0}, {0, 1, 0}, 30);
      },
      "too far apart");
}

}  // namespace
