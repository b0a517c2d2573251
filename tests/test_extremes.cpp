// Numerical stability at the extremes: tiny grids, anisotropic spacing, far
// origins, axis-aligned rays along grid planes, odd camera placements,
// levels at the field's extremes, plateaus, constant fields, huge images.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "vismo/vismo.hpp"

namespace {

// A linear field f = offset + dot(g, p - origin) on an n^3 grid: trilinear
// interpolation reproduces it, so the isosurface is exactly the plane
// offset + dot(g, p - origin) = level and every hit has a closed form.
struct LinearField {
  vismo::Dims3 dims;
  vismo::Vec3d origin, spacing, gradient;
  double offset;
  std::vector<double> values;
  LinearField(vismo::Dims3 d, vismo::Vec3d o, vismo::Vec3d h, vismo::Vec3d g, double offset_value = 0.0)
      : dims(d), origin(o), spacing(h), gradient(g), offset(offset_value) {
    values.resize(static_cast<std::size_t>(d.x * d.y * d.z));
    for (std::int64_t k = 0; k < d.z; ++k)
      for (std::int64_t j = 0; j < d.y; ++j)
        for (std::int64_t i = 0; i < d.x; ++i)
          values[static_cast<std::size_t>(i + d.x * (j + d.y * k))] =
              offset + (g.x * i * h.x + g.y * j * h.y + g.z * k * h.z);
  }
  vismo::FieldView<double> view() const {
    return vismo::FieldView<double>(values.data(), dims, origin, spacing, {}, "linear");
  }
  // The block of nodes i0..i1 along x (all of y and z), viewing the same values.
  vismo::FieldView<double> slab(std::int64_t i0, std::int64_t i1) const {
    const vismo::Strides3 strides{1, dims.x, dims.x * dims.y};
    return vismo::FieldView<double>(values.data() + i0, {i1 - i0 + 1, dims.y, dims.z},
                                    origin + vismo::Vec3d{static_cast<double>(i0) * spacing.x, 0, 0}, spacing,
                                    {0, strides}, "linear");
  }
  vismo::Box3 box() const { return view().bounds(); }
  // The world distance along the ray to the plane, if it lies inside the box.
  bool plane_hit(const vismo::Ray& ray, double level, double& t) const {
    const double denom = vismo::dot(gradient, ray.direction);
    if (denom == 0) return false;
    t = (level - offset - vismo::dot(gradient, ray.origin - origin)) / denom;
    if (!(t >= 0)) return false;
    const vismo::Vec3d p = ray.origin + ray.direction * t;
    const vismo::Box3 b = box();
    const double slack = 1e-9 * (vismo::length(b.hi - b.lo) + vismo::length(p));
    for (int a = 0; a < 3; ++a)
      if (p[a] < b.lo[a] - slack || p[a] > b.hi[a] + slack) return false;
    return true;
  }
};

struct PlaneErrors {
  int compared = 0;
  int coverage_mismatch = 0;
  double worst_depth_in_h = 0;
  double worst_normal_rad = 0;  ///< when the image stores normals
};

// Compares every pixel of `img` (a render of `scene`) whose ray hits the
// plane well inside the box (away from its faces, where in/out is decided by
// rounding) against the closed form.
PlaneErrors plane_errors(const LinearField& field, const vismo::Scene& scene, double level,
                         const vismo::Image& img, bool include_faces = false) {
  PlaneErrors e;
  const double h_min = std::min({field.spacing.x, field.spacing.y, field.spacing.z});
  for (int y = 0; y < scene.height; ++y)
    for (int x = 0; x < scene.width; ++x) {
      const vismo::Ray ray = scene.camera->ray(x + 0.5, y + 0.5, scene.width, scene.height);
      double t;
      const bool truth = field.plane_hit(ray, level, t);
      const float depth = img.depth()[img.index(x, y)];
      if (!truth) continue;
      // Skip hits within 0.1% of the box size from its faces (in/out there
      // is decided by rounding).
      const vismo::Vec3d p = ray.origin + ray.direction * t;
      const vismo::Box3 b = field.box();
      bool near_face = false;
      for (int a = 0; a < 3; ++a)
        near_face |= std::min(p[a] - b.lo[a], b.hi[a] - p[a]) < 1e-3 * (b.hi[a] - b.lo[a]);
      if (near_face && !include_faces) continue;
      ++e.compared;
      if (!std::isfinite(depth)) {
        ++e.coverage_mismatch;
        continue;
      }
      // Depth error measured along the ray, in units of the finest spacing
      // projected on the plane normal.
      const double err = std::fabs(depth - t) * std::fabs(vismo::dot(vismo::normalize(field.gradient), ray.direction));
      e.worst_depth_in_h = std::max(e.worst_depth_in_h, err / h_min);
      if (!img.has_normals()) continue;
      const float* n = img.normals() + 3 * img.index(x, y);
      const vismo::Vec3d stored{n[0], n[1], n[2]};
      const double cosine = vismo::dot(stored, vismo::normalize(field.gradient)) / vismo::length(stored);
      e.worst_normal_rad = std::max(e.worst_normal_rad, std::acos(std::min(1.0, cosine)));
    }
  return e;
}

PlaneErrors compare_to_plane(const LinearField& field, const vismo::Scene& scene, double level,
                             bool include_faces = false) {
  return plane_errors(field, scene, level, vismo::render(field.view(), scene), include_faces);
}

// Both arithmetics, for the extremes that must hold in either.
constexpr vismo::HitArithmetic kArithmetics[] = {vismo::HitArithmetic::float32,
                                                 vismo::HitArithmetic::float64};

const char* arithmetic_name(vismo::HitArithmetic a) {
  return a == vismo::HitArithmetic::float64 ? "float64" : "float32";
}

vismo::Scene plane_scene(const vismo::Camera& camera, double level, int w = 64, int h = 48) {
  vismo::Scene s;
  s.isosurfaces.push_back({level});
  s.camera = camera;
  s.width = w;
  s.height = h;
  return s;
}

}  // namespace

TEST(Extremes, SmallestGridTwoByTwoByTwo) {
  const LinearField f({2, 2, 2}, {0, 0, 0}, {1, 1, 1}, {1, 0.3, 0.2});
  const vismo::Camera cam = vismo::Camera::perspective({0.5, 0.5, 4}, {0.5, 0.5, 0.5}, {0, 1, 0}, 20);
  const PlaneErrors e = compare_to_plane(f, plane_scene(cam, 0.6), 0.6);
  EXPECT_GT(e.compared, 100);
  EXPECT_EQ(e.coverage_mismatch, 0);
  EXPECT_LT(e.worst_depth_in_h, 1e-4);
}

TEST(Extremes, AnisotropicSpacingFromMicroToMega) {
  for (double s : {1e-6, 1e6}) {
    for (int axis = 0; axis < 3; ++axis) {
      vismo::Vec3d h{1, 1, 1};
      h[axis] = s;
      const vismo::Dims3 d{9, 7, 8};
      vismo::Vec3d g{1 / h.x, 0.5 / h.y, 0.25 / h.z};  // the plane crosses the box in every case
      const LinearField f(d, {0, 0, 0}, h, g);
      const vismo::Box3 box = f.box();
      const vismo::Vec3d c = (box.lo + box.hi) * 0.5, ext = box.hi - box.lo;
      // Orthographic, looking down the longest... axis 2 unless it is the stretched one.
      const int view_axis = axis == 2 ? 0 : 2;
      vismo::Vec3d eye = c;
      eye[view_axis] += 2 * ext[view_axis];
      const vismo::Vec3d up = view_axis == 2 ? vismo::Vec3d{0, 1, 0} : vismo::Vec3d{0, 0, 1};
      const double extent = std::max({ext.x, ext.y, ext.z});
      const vismo::Camera cam = vismo::Camera::orthographic(eye, c, up, extent);
      const double level = vismo::dot(g, ext) * 0.45;
      for (vismo::HitArithmetic arithmetic : kArithmetics) {
        vismo::Scene scene = plane_scene(cam, level);
        scene.options.hit_arithmetic = arithmetic;
        const PlaneErrors e = compare_to_plane(f, scene, level);
        const std::string what = "spacing " + std::to_string(s) + " axis " + std::to_string(axis) + " " +
                                 arithmetic_name(arithmetic);
        EXPECT_EQ(e.coverage_mismatch, 0) << what;
        EXPECT_LT(e.worst_depth_in_h, 1e-3) << what;
      }
    }
  }
}

TEST(Extremes, OriginFarFromZeroKeepsHitPrecision) {
  const vismo::Vec3d far{1e6, -1e6, 1e6};
  const double h = 1.0 / 63;
  const LinearField f({64, 64, 64}, far, {h, h, h}, {0.3, 0.2, 1.0});
  const vismo::Vec3d c = far + vismo::Vec3d{0.5, 0.5, 0.5};
  const vismo::Camera cam = vismo::Camera::perspective(c + vismo::Vec3d{0.2, 0.3, 2.5}, c, {0, 1, 0}, 25);
  const PlaneErrors e = compare_to_plane(f, plane_scene(cam, 0.7), 0.7);
  EXPECT_GT(e.compared, 500);
  EXPECT_EQ(e.coverage_mismatch, 0);
  // Computing in the block's index space keeps the error at float rounding
  // of unit-sized numbers, not of 1e6 (which would be ~0.06 in world units).
  EXPECT_LT(e.worst_depth_in_h, 2e-3);
}

TEST(Extremes, AxisParallelRaysAlongGridPlanesEdgesAndNodes) {
  // Grid spacing 1 on [0, 8]^3 and an orthographic view whose pixel centres
  // fall exactly on grid lines (16 pixels over 16 units centred at 4.5: all
  // the camera arithmetic is exact), so rays run exactly along grid planes,
  // edges and nodes, and along the box's faces and edges.
  for (int view_axis = 0; view_axis < 3; ++view_axis) {
    // The plane faces the view axis (gradient mostly along it).
    vismo::Vec3d g{0.1, 0.2, 0.15};
    g[view_axis] = 1.0;
    const LinearField f({9, 9, 9}, {0, 0, 0}, {1, 1, 1}, g);
    vismo::Vec3d eye{4.5, 4.5, 4.5}, target{4.5, 4.5, 4.5};
    eye[view_axis] = 20;
    target[view_axis] = 0;
    const vismo::Vec3d up = view_axis == 1 ? vismo::Vec3d{0, 0, 1} : vismo::Vec3d{0, 1, 0};
    const vismo::Camera cam = vismo::Camera::orthographic(eye, target, up, 16);
    const PlaneErrors e = compare_to_plane(f, plane_scene(cam, 4.5, 16, 16), 4.5, true);
    EXPECT_EQ(e.compared, 81) << "axis " << view_axis;  // 9 x 9 grid lines meet the closed box
    EXPECT_EQ(e.coverage_mismatch, 0) << "axis " << view_axis;
    EXPECT_LT(e.worst_depth_in_h, 1e-4) << "axis " << view_axis;
  }
}

TEST(Extremes, CameraInsideOnAFaceAndFarAwayWithTinyFov) {
  const double h = 1.0 / 47;
  const LinearField f({48, 48, 48}, {0, 0, 0}, {h, h, h}, {0.2, 0.1, 1.0});
  const vismo::Vec3d c{0.5, 0.5, 0.5};
  struct Case {
    const char* name;
    vismo::Camera camera;
  };
  const Case cases[] = {
      {"inside", vismo::Camera::perspective({0.45, 0.52, 0.9}, {0.5, 0.5, 0.0}, {0, 1, 0}, 60)},
      {"on a face", vismo::Camera::perspective({0.5, 0.5, 1.0}, {0.5, 0.5, 0.0}, {0, 1, 0}, 60)},
      {"far, tiny fov", vismo::Camera::perspective(c + vismo::Vec3d{0, 0, 1e5}, c, {0, 1, 0}, 1e-4)},
  };
  for (const Case& k : cases)
    for (vismo::HitArithmetic arithmetic : kArithmetics) {
      vismo::Scene scene = plane_scene(k.camera, 0.5);
      scene.options.hit_arithmetic = arithmetic;
      const PlaneErrors e = compare_to_plane(f, scene, 0.5);
      const std::string what = std::string(k.name) + " " + arithmetic_name(arithmetic);
      EXPECT_GT(e.compared, 100) << what;
      EXPECT_EQ(e.coverage_mismatch, 0) << what;
      // Far away, t ~ 1e5 in float: a relative 6e-8 is 0.3 h at h = 1/47,
      // in the float depth either arithmetic stores.
      EXPECT_LT(e.worst_depth_in_h, std::string(k.name) == "far, tiny fov" ? 0.5 : 1e-3) << what;
    }
}

namespace {

vismo::Image render_values(const std::vector<float>& v, vismo::Dims3 d, double level) {
  const vismo::FieldView<float> f(v.data(), d);
  vismo::Scene s;
  s.isosurfaces.push_back({level});
  s.width = 48;
  s.height = 32;
  s.camera = vismo::default_camera(f.bounds(), s.width, s.height);
  s.options.store_normals = true;
  return vismo::render(f, s);
}

int hits(const vismo::Image& img) {
  int n = 0;
  for (std::size_t p = 0; p < img.pixel_count(); ++p) n += std::isfinite(img.depth()[p]) ? 1 : 0;
  return n;
}

bool all_finite_colours(const vismo::Image& img) {
  for (std::size_t i = 0; i < 4 * img.pixel_count(); ++i)
    if (!std::isfinite(img.rgba()[i])) return false;
  for (std::size_t i = 0; img.has_normals() && i < 3 * img.pixel_count(); ++i)
    if (!std::isfinite(img.normals()[i])) return false;
  return true;
}

}  // namespace

TEST(Extremes, LevelsAtMinMaxAndExactNodeValues) {
  const vismo::Dims3 d{9, 9, 9};
  std::vector<float> v(729);
  for (int k = 0; k < 9; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 9; ++i) v[static_cast<std::size_t>(i + 9 * (j + 9 * k))] = static_cast<float>(i + j + k);
  // Level = min (one node, 0) or max (one node, 24): the surface is a point at a
  // corner; at most a few pixels, no NaN.
  for (double level : {0.0, 24.0}) {
    const vismo::Image img = render_values(v, d, level);
    EXPECT_LE(hits(img), 4) << level;
    EXPECT_TRUE(all_finite_colours(img)) << level;
  }
  // Level equal to node values (12: a plane through nodes): a full plane of hits.
  const vismo::Image img = render_values(v, d, 12.0);
  EXPECT_GT(hits(img), 200);
  EXPECT_TRUE(all_finite_colours(img));
}

TEST(Extremes, PlateauEqualToLevelAndConstantFields) {
  const vismo::Dims3 d{8, 8, 8};
  // Constant fields: nothing to cross, whatever the level, and no NaN.
  for (double level : {-1.0, 0.5, 1.0}) {
    const std::vector<float> constant(512, 0.5f);
    const vismo::Image img = render_values(constant, d, level);
    EXPECT_EQ(hits(img), 0) << level;
    EXPECT_TRUE(all_finite_colours(img));
  }
  // A plateau at the level (z >= 4 holds exactly the level, below it rises
  // to it): rays reaching the plateau from below hit its boundary; normals
  // stay finite (where the gradient vanishes they face the light).
  std::vector<float> plateau(512);
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i)
        plateau[static_cast<std::size_t>(i + 8 * (j + 8 * k))] = k >= 4 ? 1.0f : 0.25f * static_cast<float>(k);
  const vismo::FieldView<float> f(plateau.data(), d);
  vismo::Scene s;
  s.isosurfaces.push_back({1.0});
  s.width = 32;
  s.height = 32;
  s.options.store_normals = true;
  // Looking up from below (from z < 0 towards +z): the rays come from below the level.
  s.camera = vismo::Camera::perspective({3.5, 3.5, -6}, {3.5, 3.5, 3.5}, {0, 1, 0}, 30);
  const vismo::Image img = vismo::render(f, s);
  EXPECT_GT(hits(img), 100);
  EXPECT_TRUE(all_finite_colours(img));
  // From above, the rays start on the plateau (at the level) and never leave
  // it from below: nothing is crossed until the ramp, which they leave downwards.
  s.camera = vismo::Camera::perspective({3.5, 3.5, 13}, {3.5, 3.5, 3.5}, {0, 1, 0}, 30);
  EXPECT_TRUE(all_finite_colours(vismo::render(f, s)));
}

TEST(Extremes, DoubleFieldsNearFloatLimits) {
  const vismo::Dims3 d{6, 6, 6};
  // Values of 1e37 magnitude: representable in float, differences too.
  std::vector<double> big(216);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) big[static_cast<std::size_t>(i + 6 * (j + 6 * k))] = 1e37 * (k - 2.5 + 0.3 * i);
  const vismo::FieldView<double> f(big.data(), d, {0, 0, 0}, {1, 1, 1}, {}, "big");
  vismo::Scene s;
  s.isosurfaces.push_back({0.0});
  s.width = 32;
  s.height = 32;
  s.camera = vismo::default_camera(f.bounds(), 32, 32);
  const vismo::Image img = vismo::render(f, s);
  EXPECT_GT(hits(img), 100);
  EXPECT_TRUE(all_finite_colours(img));
  // Neighbouring values whose difference overflows float: a clear error naming the field.
  std::vector<double> huge(big);
  for (std::size_t i = 0; i < huge.size(); ++i) huge[i] = (i % 2 ? 3e38 : -3e38);
  const vismo::FieldView<double> g(huge.data(), d, {0, 0, 0}, {1, 1, 1}, {}, "huge");
  try {
    vismo::render(g, s);
    FAIL() << "no error";
  } catch (const vismo::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("huge"), std::string::npos) << e.what();
  }
}

TEST(Extremes, OnePixelAndHugeImages) {
  const LinearField f({8, 8, 8}, {0, 0, 0}, {1, 1, 1}, {0, 0, 1});
  vismo::Scene s = plane_scene(vismo::Camera::perspective({3.5, 3.5, 30}, {3.5, 3.5, 3.5}, {0, 1, 0}, 5), 3.0, 1, 1);
  const vismo::Image one = vismo::render(f.view(), s);
  ASSERT_EQ(one.pixel_count(), 1u);
  EXPECT_NEAR(one.depth()[0], 30 - 3.0, 1e-4);
  // 16384 x 8192 (134 M pixels, ~2.7 GB of image): the field covers a few
  // pixels; memory and time stay proportional to the image, not worse.
  s.width = 16384;
  s.height = 8192;
  s.camera = vismo::Camera::perspective({3.5, 3.5, 3000}, {3.5, 3.5, 3.5}, {0, 1, 0}, 5);
  const vismo::RenderResult big = vismo::render_blocks({vismo::AnyField{f.view()}}, s);
  EXPECT_EQ(big.image.width(), 16384);
  const std::size_t centre = big.image.index(8192, 4096);
  EXPECT_NEAR(big.image.depth()[centre], 3000 - 3.0, 1e-2);
  EXPECT_LT(big.stats.rays_queued, 1'000'000u);
}

namespace {

// A double field of large values that vary little per voxel: 1e5 plus 0.01
// per voxel (along z; less along x and y). Float's ulp at 1e5 is 0.0078, so
// the float march sees the field, and the level, rounded to steps of about
// 0.8 voxel; double resolves it.
LinearField large_offset_field() {
  const double h = 1.0 / 47;
  return LinearField({48, 48, 48}, {0, 0, 0}, {h, h, h}, vismo::Vec3d{0.2, 0.1, 1.0} * (0.01 / h), 1e5);
}
constexpr double kOffsetLevel = 1e5 + 0.3;

vismo::Camera large_offset_camera() {
  return vismo::Camera::perspective({0.45, 0.6, 2.5}, {0.5, 0.5, 0.5}, {0, 1, 0}, 30);
}

}  // namespace

TEST(Extremes, LargeOffsetFloatHitsAreOffDoubleHitsAreNot) {
  const LinearField f = large_offset_field();
  for (vismo::HitCorrection correction : {vismo::HitCorrection::none, vismo::HitCorrection::quadratic}) {
    vismo::Scene s = plane_scene(large_offset_camera(), kOffsetLevel, 96, 64);
    s.options.hit_correction = correction;
    s.options.store_normals = true;
    // Float: the level alone rounds by up to 0.4 voxel along the gradient.
    const PlaneErrors float32 = compare_to_plane(f, s, kOffsetLevel);
    EXPECT_GT(float32.compared, 3000);
    EXPECT_GT(float32.worst_depth_in_h, 0.1);
    EXPECT_GT(float32.worst_normal_rad, 1e-3);  // neighbour differences of rounded values
    s.options.hit_arithmetic = vismo::HitArithmetic::float64;
    const vismo::Image one_block = vismo::render(f.view(), s);
    // Two blocks sharing the face x = 24 h: each hit is solved in the block holding it.
    const vismo::Image two_blocks =
        vismo::render_blocks({vismo::AnyField{f.slab(0, 24)}, vismo::AnyField{f.slab(24, 47)}}, s).image;
    for (const vismo::Image* img : {&one_block, &two_blocks}) {
      const PlaneErrors float64 = plane_errors(f, s, kOffsetLevel, *img);
      EXPECT_EQ(float64.compared, float32.compared);
      EXPECT_EQ(float64.coverage_mismatch, 0);
      // What is left is the float depth the image stores (a relative 6e-8: 1e-5 h here).
      EXPECT_LT(float64.worst_depth_in_h, 1e-4);
      // Float normals, 3e-8, is what is left of the normals.
      EXPECT_LT(float64.worst_normal_rad, 1e-6);
    }
  }
}

TEST(Extremes, LargeOffsetDoubleHitsLeaveSlicePixelsAlone) {
  const LinearField f = large_offset_field();
  vismo::Scene s = plane_scene(large_offset_camera(), kOffsetLevel, 96, 64);
  // A slice through the isosurface's plane, tilted against it: in front of
  // it on one side of the image and behind it on the other, and within a
  // voxel in front of it near where they meet, so a pass that took slice
  // pixels for hits would find the isosurface right behind them.
  // The isosurface is 0.2 x + 0.1 y + z = 0.3 / 0.47; the slice meets it along x = 0.5.
  vismo::Slice slice;
  slice.plane = {{0.5, 0.5, 0.3 / 0.47 - 0.15}, {0.6, 0.1, 1.0}};
  slice.range = vismo::ValueRange{1e5, 1e5 + 0.6};
  s.slices.push_back(slice);
  const vismo::RenderResult float32 = vismo::render_blocks({vismo::AnyField{f.view()}}, s);
  s.options.hit_arithmetic = vismo::HitArithmetic::float64;
  const vismo::RenderResult float64 = vismo::render_blocks({vismo::AnyField{f.view()}}, s);
  const double h = f.spacing.x;
  int slice_pixels = 0, slice_just_in_front = 0, isosurface_pixels = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const vismo::Ray ray = s.camera->ray(x + 0.5, y + 0.5, s.width, s.height);
      const std::size_t p = float32.image.index(x, y);
      const double t_slice = vismo::dot(slice.plane.point - ray.origin, slice.plane.normal) /
                             vismo::dot(ray.direction, slice.plane.normal);
      double t_iso;
      if (!f.plane_hit(ray, kOffsetLevel, t_iso)) continue;
      const float depth = float32.image.depth()[p];
      // Slice colours are grey (the default colormap), the isosurface's are not.
      const float* shown = float32.image.rgba() + 4 * p;
      if (shown[0] == shown[1] && shown[1] == shown[2]) {
        EXPECT_NEAR(depth, t_slice, 1e-6 * t_slice) << x << "," << y;
        ++slice_pixels;
        slice_just_in_front += t_iso - t_slice < h ? 1 : 0;
        for (int c = 0; c < 4; ++c)
          EXPECT_EQ(float64.image.rgba()[4 * p + c], float32.image.rgba()[4 * p + c]) << x << "," << y;
        EXPECT_EQ(float64.image.depth()[p], depth) << x << "," << y;
      } else if (t_iso < t_slice - 2 * h) {
        // The isosurface well in front of the slice: its hits are solved in double.
        ++isosurface_pixels;
        const double along_normal = std::fabs(vismo::dot(vismo::normalize(f.gradient), ray.direction));
        EXPECT_LT(std::fabs(float64.image.depth()[p] - t_iso) * along_normal / h, 1e-4) << x << "," << y;
      }
    }
  EXPECT_GT(slice_pixels, 1000);
  EXPECT_GT(slice_just_in_front, 30);
  EXPECT_GT(isosurface_pixels, 1000);
}
