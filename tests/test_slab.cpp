// The ray/box slab test (intersect_box) at its edge cases and against dense sampling, and
// screen_footprint's promise that no pixel whose ray meets a box lies outside its rectangle.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "vismo/camera.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace {

using vismo::Box3;
using vismo::Camera;
using vismo::detail::intersect_box;
using vismo::detail::PixelRect;
using vismo::Ray;
using vismo::Vec3d;

const Box3 kUnitBox{{0, 0, 0}, {1, 1, 1}};
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Interval {
  bool hit = false;
  double enter = std::numeric_limits<double>::quiet_NaN(), exit = std::numeric_limits<double>::quiet_NaN();
};

Interval slab(Vec3d origin, Vec3d direction, const Box3& box = kUnitBox) {
  Interval i;
  i.hit = intersect_box(Ray{origin, direction}, box, i.enter, i.exit);
  return i;
}

bool inside_closed(const Box3& box, Vec3d p, double tolerance = 0.0) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < box.lo[a] - tolerance || p[a] > box.hi[a] + tolerance) return false;
  return true;
}

TEST(IntersectBox, ZeroDirectionComponentInsideSlabHits) {
  const Interval i = slab({0.5, 0.25, -1}, {0, 0, 1});
  ASSERT_TRUE(i.hit);
  EXPECT_EQ(i.enter, 1.0);
  EXPECT_EQ(i.exit, 2.0);
  // Two zero components: only the third slab limits the interval.
  const Interval j = slab({0.5, 2.0, 0.5}, {0, -1, 0});
  ASSERT_TRUE(j.hit);
  EXPECT_EQ(j.enter, 1.0);
  EXPECT_EQ(j.exit, 2.0);
}

TEST(IntersectBox, ZeroDirectionComponentOutsideSlabMisses) {
  EXPECT_FALSE(slab({1.5, 0.5, -1}, {0, 0, 1}).hit);
  EXPECT_FALSE(slab({-1e-12, 0.5, -1}, {0, 0, 1}).hit);
  EXPECT_FALSE(slab({0.5, 1.0 + 1e-12, -1}, {0, 0, 1}).hit);
  // Parallel to x and outside the y slab, although it would cross the x range.
  EXPECT_FALSE(slab({-1, 2, 0.5}, {1, 0, 0}).hit);
}

TEST(IntersectBox, RayInThePlaneOfAFaceHitsTheClosedBox) {
  for (double face : {0.0, 1.0}) {
    SCOPED_TRACE("face x = " + std::to_string(face));
    const Interval i = slab({face, 0.5, -1}, {0, 0, 1});
    ASSERT_TRUE(i.hit);
    EXPECT_EQ(i.enter, 1.0);
    EXPECT_EQ(i.exit, 2.0);
  }
  // In the face plane but beside the face.
  EXPECT_FALSE(slab({0.0, 1.5, -1}, {0, 0, 1}).hit);
  // Along an edge of the box (in two face planes at once).
  const Interval edge = slab({1, 0, -1}, {0, 0, 1});
  ASSERT_TRUE(edge.hit);
  EXPECT_EQ(edge.enter, 1.0);
  EXPECT_EQ(edge.exit, 2.0);
}

TEST(IntersectBox, RayThroughAnEdgeIsAZeroLengthHit) {
  // From (-1, 1, 0.5) along (1, -1, 0)/sqrt(2): touches the box only on the edge x = 0, y = 0.
  const Vec3d d = vismo::normalize(Vec3d{1, -1, 0});
  const Interval i = slab({-1, 1, 0.5}, d);
  ASSERT_TRUE(i.hit);
  EXPECT_EQ(i.enter, i.exit);
  EXPECT_NEAR(i.enter, std::sqrt(2.0), 1e-12);
  // Shifted off the edge by a hair, it misses.
  EXPECT_FALSE(slab({-1, 1 - 1e-9, 0.5}, d).hit);
}

TEST(IntersectBox, RayThroughACornerIsAZeroLengthHit) {
  // From (-1, 1, 1) along (1, -1, -1)/sqrt(3): touches the box only at the corner (0, 0, 0).
  const Vec3d d = vismo::normalize(Vec3d{1, -1, -1});
  const Interval i = slab({-1, 1, 1}, d);
  ASSERT_TRUE(i.hit);
  EXPECT_EQ(i.enter, i.exit);
  EXPECT_NEAR(i.enter, std::sqrt(3.0), 1e-12);
  EXPECT_FALSE(slab({-1, 1 - 1e-9, 1}, d).hit);
}

TEST(IntersectBox, CameraInsideTheBoxEntersAtZero) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 100; ++k) {
    const Vec3d d = vismo::normalize(Vec3d{normal(rng), normal(rng), normal(rng)});
    const Interval i = slab({0.25, 0.5, 0.75}, d);
    ASSERT_TRUE(i.hit);
    EXPECT_EQ(i.enter, 0.0);
    EXPECT_GT(i.exit, 0.0);
    EXPECT_TRUE(inside_closed(kUnitBox, Vec3d{0.25, 0.5, 0.75} + d * i.exit, 1e-12));
  }
  const Interval axis = slab({0.25, 0.5, 0.5}, {1, 0, 0});
  ASSERT_TRUE(axis.hit);
  EXPECT_EQ(axis.enter, 0.0);
  EXPECT_EQ(axis.exit, 0.75);
}

TEST(IntersectBox, CameraOnAFaceLookingOutIsAZeroLengthHit) {
  const Interval out = slab({1, 0.5, 0.5}, {1, 0, 0});
  ASSERT_TRUE(out.hit);
  EXPECT_EQ(out.enter, 0.0);
  EXPECT_EQ(out.exit, 0.0);
  const Interval in = slab({1, 0.5, 0.5}, {-1, 0, 0});
  ASSERT_TRUE(in.hit);
  EXPECT_EQ(in.enter, 0.0);
  EXPECT_EQ(in.exit, 1.0);
}

TEST(IntersectBox, BoxBehindTheCameraMisses) {
  EXPECT_FALSE(slab({0.5, 0.5, 2}, {0, 0, 1}).hit);
  EXPECT_FALSE(slab({2, 3, 4}, vismo::normalize(Vec3d{1, 1, 1})).hit);
  // Just past the far face, looking away.
  EXPECT_FALSE(slab({0.5, 0.5, 1 + 1e-12}, {0, 0, 1}).hit);
}

TEST(IntersectBox, SubnormalDirectionComponentsGiveTheExactAnswer) {
  // A reciprocal-based slab test turns 0 * (1 / subnormal) into NaN; with division the answer is exact:
  // over t in [1, 2] the ray drifts by a subnormal amount along x, so it stays inside the x slab when it
  // starts strictly inside or on a face drifting inwards, and is outside for every t > 0 otherwise.
  const double tiny = std::numeric_limits<double>::denorm_min();
  ASSERT_GT(tiny, 0.0);
  for (double sub : {tiny, -tiny, 1e-310, -1e-310}) {
    for (double x : {0.0, 0.5, 1.0, -0.5, 1.5}) {
      SCOPED_TRACE("d.x = " + std::to_string(sub) + ", o.x = " + std::to_string(x));
      const bool expect_hit = (x > 0.0 && x < 1.0) || (x == 0.0 && sub > 0.0) || (x == 1.0 && sub < 0.0);
      const Interval i = slab({x, 0.5, -1}, {sub, 0, 1});
      EXPECT_EQ(i.hit, expect_hit);
      if (i.hit) {
        EXPECT_EQ(i.enter, 1.0);
        EXPECT_EQ(i.exit, 2.0);
      }
    }
  }
  // Subnormal components on every axis but one.
  const Interval all = slab({0.5, 0.5, -1}, {tiny, -tiny, 1});
  ASSERT_TRUE(all.hit);
  EXPECT_EQ(all.enter, 1.0);
  EXPECT_EQ(all.exit, 2.0);
}

TEST(IntersectBox, RandomRaysAgreeWithDenseSampling) {
  // Sample each ray every 1e-3 from t = 0 to past the farthest box point: the sampled inside interval
  // must match [t_enter, t_exit] to within one sample spacing, and a miss must sample nothing inside.
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> coord(-3, 3), lo_coord(-1, 1), extent(0.05, 2);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> flat_axes(0, 5);
  constexpr double kSpacing = 1e-3, kLength = 12.0;  // origins and boxes lie in [-3, 3]^3: < 10.4 apart
  int hits = 0, misses = 0, with_zero_component = 0;
  for (int k = 0; k < 600; ++k) {
    Box3 box;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = lo_coord(rng);
      box.hi[a] = box.lo[a] + extent(rng);
    }
    Vec3d o{coord(rng), coord(rng), coord(rng)}, d{normal(rng), normal(rng), normal(rng)};
    if (k % 2 == 0) {  // half the rays aim at a point near the box, so that about half of all rays hit
      std::uniform_real_distribution<double> near(-0.2, 1.2);
      for (int a = 0; a < 3; ++a) d[a] = box.lo[a] + near(rng) * (box.hi[a] - box.lo[a]) - o[a];
    }
    // A third of the rays get one axis-aligned component: zero direction, and often an origin in a face
    // plane.
    if (const int axis = flat_axes(rng); axis < 3) {
      d[axis] = 0.0;
      if (k % 3 == 0) o[axis] = (k % 2 == 0) ? box.lo[axis] : box.hi[axis];
      ++with_zero_component;
    }
    d = vismo::normalize(d);
    SCOPED_TRACE("ray " + std::to_string(k));
    const Interval i = slab(o, d, box);
    double first = kInf, last = -kInf;
    for (int s = 0; s * kSpacing <= kLength; ++s) {
      const double t = s * kSpacing;
      if (inside_closed(box, o + d * t)) {
        first = std::min(first, t);
        last = t;
      }
    }
    if (first <= last) {
      ASSERT_TRUE(i.hit) << "sampling found the box inside [" << first << ", " << last << "]";
      EXPECT_LE(i.enter, first + 1e-12);
      EXPECT_GE(i.enter, first - kSpacing - 1e-12);
      EXPECT_GE(i.exit, last - 1e-12);
      EXPECT_LE(i.exit, last + kSpacing + 1e-12);
    }
    if (i.hit) {
      ++hits;
      EXPECT_GE(i.enter, 0.0);
      EXPECT_LE(i.enter, i.exit);
      EXPECT_TRUE(inside_closed(box, o + d * i.enter, 1e-12));
      EXPECT_TRUE(inside_closed(box, o + d * i.exit, 1e-12));
      EXPECT_TRUE(inside_closed(box, o + d * (0.5 * (i.enter + i.exit)), 1e-12));
      // Only a grazing interval shorter than the spacing can fall between samples.
      if (first > last) {
        EXPECT_LT(i.exit - i.enter, kSpacing);
      }
    } else {
      ++misses;
    }
  }
  // The random set must exercise both outcomes and the zero-component branch.
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 100);
  EXPECT_GT(with_zero_component, 100);
}

// --- screen_footprint ---

bool reaches_behind_eye(const Camera& camera, const Box3& box) {
  for (int c = 0; c < 8; ++c) {
    const Vec3d p{(c & 1) ? box.hi.x : box.lo.x, (c & 2) ? box.hi.y : box.lo.y,
                  (c & 4) ? box.hi.z : box.lo.z};
    if (vismo::dot(p - camera.eye(), camera.forward()) <= 0.0) return true;
  }
  return false;
}

bool contains(const PixelRect& r, int x, int y) { return x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1; }

TEST(ScreenFootprint, ContainsEveryPixelWhoseRayMeetsTheBox) {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> coord(-4, 4), lo_coord(-1.5, 1.5), extent(0.01, 1.5), fov(10, 120),
      view_height(0.5, 6);
  std::uniform_int_distribution<int> size(1, 24);
  int pixels_hit = 0, partial_footprints = 0;
  for (int k = 0; k < 400; ++k) {
    Box3 box;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = lo_coord(rng);
      box.hi[a] = box.lo[a] + extent(rng);
    }
    const Vec3d eye{coord(rng), coord(rng), coord(rng)};
    const Vec3d target{lo_coord(rng), lo_coord(rng), lo_coord(rng)};
    const Camera camera = k % 3 == 2 ? Camera::orthographic(eye, target, {0, 1, 0}, view_height(rng))
                                     : Camera::perspective(eye, target, {0, 1, 0}, fov(rng));
    const int width = size(rng), height = size(rng);
    const PixelRect rect = vismo::detail::screen_footprint(camera, width, height, box);
    SCOPED_TRACE("case " + std::to_string(k) + ", " + std::to_string(width) + "x" + std::to_string(height));
    EXPECT_GE(rect.x0, 0);
    EXPECT_GE(rect.y0, 0);
    EXPECT_LE(rect.x1, width);
    EXPECT_LE(rect.y1, height);
    if (rect.area() < std::int64_t{width} * height) ++partial_footprints;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        double t0, t1;
        if (!intersect_box(camera.ray(x + 0.5, y + 0.5, width, height), box, t0, t1)) continue;
        ++pixels_hit;
        EXPECT_TRUE(contains(rect, x, y))
            << "pixel (" << x << ", " << y << ") meets the box outside [" << rect.x0 << ", " << rect.x1
            << ") x [" << rect.y0 << ", " << rect.y1 << ")";
      }
  }
  EXPECT_GT(pixels_hit, 2000);
  EXPECT_GT(partial_footprints, 100);  // the check must not pass only because footprints are whole images
}

TEST(ScreenFootprint, CoversTheWholeImageWhenTheBoxReachesBehindTheEye) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> coord(-2, 2), extent(0.1, 3);
  int behind = 0;
  for (int k = 0; k < 300; ++k) {
    Box3 box;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = coord(rng);
      box.hi[a] = box.lo[a] + extent(rng);
    }
    const Camera camera = Camera::perspective({coord(rng), coord(rng), coord(rng)},
                                              {coord(rng), coord(rng), 5}, {0, 1, 0}, 40.0);
    if (!reaches_behind_eye(camera, box)) continue;
    ++behind;
    const PixelRect rect = vismo::detail::screen_footprint(camera, 17, 9, box);
    EXPECT_EQ(rect.x0, 0);
    EXPECT_EQ(rect.y0, 0);
    EXPECT_EQ(rect.x1, 17);
    EXPECT_EQ(rect.y1, 9);
  }
  EXPECT_GT(behind, 50);
}

TEST(ScreenFootprint, EyeInsideTheBoxCoversTheWholeImage) {
  const Camera camera = Camera::perspective({0.5, 0.5, 0.5}, {0.5, 0.5, -3}, {0, 1, 0}, 30.0);
  const PixelRect rect = vismo::detail::screen_footprint(camera, 32, 16, kUnitBox);
  EXPECT_EQ(rect.area(), 32 * 16);
}

TEST(ScreenFootprint, BoxInFrontIsBoundedByItsProjection) {
  // 90 degree fov, 64x64: the box's front face z = -2, |x|, |y| <= 0.5, projects to pixels [24, 40); the
  // back face is smaller. The rectangle may add about a pixel of margin each side, not more.
  const Camera camera = Camera::perspective({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 90.0);
  const PixelRect rect = vismo::detail::screen_footprint(camera, 64, 64, Box3{{-0.5, -0.5, -3}, {0.5, 0.5, -2}});
  EXPECT_LE(rect.x0, 24);
  EXPECT_GE(rect.x0, 21);
  EXPECT_GE(rect.x1, 40);
  EXPECT_LE(rect.x1, 43);
  EXPECT_LE(rect.y0, 24);
  EXPECT_GE(rect.y0, 21);
  EXPECT_GE(rect.y1, 40);
  EXPECT_LE(rect.y1, 43);
}

TEST(ScreenFootprint, BoxOutsideTheViewIsEmpty) {
  const Camera camera = Camera::perspective({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 30.0);
  EXPECT_TRUE(vismo::detail::screen_footprint(camera, 64, 32, Box3{{10, -0.5, -3}, {11, 0.5, -2}}).empty());
  const Camera ortho = Camera::orthographic({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 2.0);
  EXPECT_TRUE(vismo::detail::screen_footprint(ortho, 64, 32, Box3{{-0.5, 3, -3}, {0.5, 4, -2}}).empty());
}

}  // namespace
