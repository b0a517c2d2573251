// Opaque slices end to end: a linear field sliced by axis-aligned and
// oblique planes shows the colormap's value at each pixel's analytic point;
// any field of a block colours it; 1, 2, 4 and 8 blocks agree (no seams);
// every backend agrees with scalar; nearer surface or slice wins per pixel;
// slices outside the domain or seen edge-on draw nothing; bad slices are named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "vismo/vismo.hpp"

namespace {

using namespace vismo;

constexpr float kOneLevel = 1.0f / 255.0f;
// Samples are float trilinear interpolants of float nodes: for these fields
// (values below 3) a slice colour is within about 1e-6 of the analytic one.
constexpr float kColorTolerance = 1e-4f;

// A grid of nodes on [0, 2] x [0, 1] x [0, 1] holding f(x, y, z), cut into
// blocks whose neighbours share the nodes of their common face.
class Grid {
 public:
  Grid(int nx, int ny, int nz, const std::function<double(Vec3d)>& f) : n_{nx, ny, nz} {
    values_.resize(static_cast<std::size_t>(nx) * ny * nz);
    doubles_.resize(values_.size());
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const double v = f(node(i, j, k));
          values_[index(i, j, k)] = static_cast<float>(v);
          doubles_[index(i, j, k)] = v;
        }
  }

  Vec3d spacing() const { return {2.0 / (n_[0] - 1), 1.0 / (n_[1] - 1), 1.0 / (n_[2] - 1)}; }
  Vec3d node(int i, int j, int k) const { return mul(Vec3d{double(i), double(j), double(k)}, spacing()); }
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(n_[0]) * (j + static_cast<std::size_t>(n_[1]) * k);
  }

  /// Blocks of a split into parts[0] x parts[1] x parts[2], x fastest.
  template <class T = float>
  std::vector<AnyField> blocks(int px, int py, int pz, const std::string& name = "f") const {
    const int parts[3] = {px, py, pz};
    std::vector<AnyField> out;
    for (int c = 0; c < pz; ++c)
      for (int b = 0; b < py; ++b)
        for (int a = 0; a < px; ++a) {
          const int which[3] = {a, b, c};
          int lo[3], hi[3];
          for (int axis = 0; axis < 3; ++axis) {
            const int cells = n_[axis] - 1;
            lo[axis] = cells * which[axis] / parts[axis];
            hi[axis] = cells * (which[axis] + 1) / parts[axis];
          }
          const Dims3 dims{hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1};
          const Strides3 strides{1, n_[0], static_cast<std::ptrdiff_t>(n_[0]) * n_[1]};
          const T* data = data_of<T>() + index(lo[0], lo[1], lo[2]);
          out.emplace_back(FieldView<T>(data, dims, node(lo[0], lo[1], lo[2]), spacing(), FieldLayout{0, strides}, name));
        }
    return out;
  }

 private:
  template <class T>
  const T* data_of() const {
    if constexpr (std::is_same_v<T, float>) return values_.data();
    else return doubles_.data();
  }
  int n_[3];
  std::vector<float> values_;
  std::vector<double> doubles_;
};

double linear_field(Vec3d p) { return 0.7 * p.x - 0.4 * p.y + 1.3 * p.z; }
double wavy_field(Vec3d p) { return std::sin(2.5 * p.x) * std::cos(3.0 * p.y) + p.z * p.z + 0.3 * p.x * p.y; }

const Box3 kDomain{{0, 0, 0}, {2, 1, 1}};

// Where pixel (x, y)'s ray meets the plane inside the domain, analytically.
struct AnalyticPoint {
  double t;
  Vec3d p;
  double margin;  // distance to the domain's nearest face
};

std::optional<AnalyticPoint> analytic_point(const Camera& camera, int w, int h, int x, int y, const Plane& plane) {
  const Ray ray = camera.ray(x + 0.5, y + 0.5, w, h);
  const Vec3d n = normalize(plane.normal);
  const double denom = dot(ray.direction, n);
  if (denom == 0.0) return std::nullopt;
  const double t = dot(plane.point - ray.origin, n) / denom;
  if (!(t > 0.0)) return std::nullopt;
  const Vec3d p = ray.origin + ray.direction * t;
  double margin = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (p[a] < kDomain.lo[a] || p[a] > kDomain.hi[a]) return std::nullopt;
    margin = std::min({margin, p[a] - kDomain.lo[a], kDomain.hi[a] - p[a]});
  }
  return AnalyticPoint{t, p, margin};
}

Scene slice_scene(const Plane& plane, const Camera& camera, const std::string& colormap = "viridis") {
  Scene s;
  s.width = 80;
  s.height = 40;
  s.camera = camera;
  Slice slice;
  slice.plane = plane;
  slice.colormap = Colormap::named(colormap);
  slice.range = ValueRange{-0.5, 2.8};
  s.slices.push_back(slice);
  s.options.threads = 2;
  return s;
}

// Every pixel shows the colormap at the field's value at its analytic point
// (or nothing where its ray meets the plane outside the domain).
void expect_analytic_slice(const Scene& scene, const std::vector<AnyField>& blocks,
                           const std::function<double(Vec3d)>& field) {
  const RenderResult r = render_local(blocks, scene);
  const Slice& s = scene.slices.front();
  std::size_t checked = 0, empty = 0;
  for (int y = 0; y < scene.height; ++y)
    for (int x = 0; x < scene.width; ++x) {
      const std::size_t p = r.image.index(x, y);
      const float* px = r.image.rgba() + 4 * p;
      const auto hit = analytic_point(*scene.camera, scene.width, scene.height, x, y, s.plane);
      if (hit && hit->margin < 1e-6) continue;  // on the domain's edge: either answer is right
      if (!hit) {
        EXPECT_EQ(px[3], 0.0f) << x << "," << y;
        EXPECT_EQ(r.image.depth()[p], std::numeric_limits<float>::infinity()) << x << "," << y;
        ++empty;
        continue;
      }
      const double u = (field(hit->p) - s.range->lo) / (s.range->hi - s.range->lo);
      const Color want = s.colormap.at(u);
      const std::string where = "pixel " + std::to_string(x) + "," + std::to_string(y);
      EXPECT_EQ(px[3], 1.0f) << where;
      EXPECT_NEAR(px[0], want.r, kColorTolerance) << where;
      EXPECT_NEAR(px[1], want.g, kColorTolerance) << where;
      EXPECT_NEAR(px[2], want.b, kColorTolerance) << where;
      EXPECT_NEAR(r.image.depth()[p], hit->t, 1e-5 * hit->t) << where;
      ++checked;
    }
  EXPECT_GT(checked, static_cast<std::size_t>(scene.width * scene.height / 20));
  // Pixels on the domain's edge may or may not show the slice.
  EXPECT_GE(r.stats.slice_pixels, checked);
  EXPECT_LE(r.stats.slice_pixels, static_cast<std::size_t>(scene.width * scene.height) - empty);
  // Nothing marched: no survey, no queue, no samples.
  EXPECT_EQ(r.stats.rays_queued, 0u);
  EXPECT_EQ(r.stats.batch_steps, 0u);
  EXPECT_EQ(r.stats.samples, 0u);
}

const Camera kFront = Camera::perspective({1.0, 0.5, 2.6}, {1.0, 0.5, 0.5}, {0, 1, 0}, 35.0);
const Camera kOblique = Camera::perspective({2.8, 1.6, 2.4}, {1.0, 0.5, 0.5}, {0, 1, 0}, 40.0);

class LinearField : public ::testing::Test {
 protected:
  Grid grid_{41, 21, 21, linear_field};
};

TEST_F(LinearField, AxisSlicesShowTheColormapAtEachPixelsPoint) {
  expect_analytic_slice(slice_scene({{1, 0.5, 0.5}, {0, 0, 1}}, kFront), grid_.blocks(1, 1, 1), linear_field);
  expect_analytic_slice(slice_scene({{0.37, 0.5, 0.5}, {-3, 0, 0}}, kOblique, "coolwarm"), grid_.blocks(1, 1, 1),
                        linear_field);
  expect_analytic_slice(slice_scene({{1, 0.81, 0.5}, {0, 1, 0}}, kOblique, "plasma"), grid_.blocks(1, 1, 1),
                        linear_field);
}

TEST_F(LinearField, ObliqueSlicesShowTheColormapAtEachPixelsPoint) {
  expect_analytic_slice(slice_scene({{1, 0.5, 0.5}, {0.3, -0.5, 0.8}}, kOblique), grid_.blocks(1, 1, 1),
                        linear_field);
  expect_analytic_slice(slice_scene({{0.6, 0.4, 0.3}, {1, 1, 1}}, kFront, "grey"), grid_.blocks(2, 1, 1),
                        linear_field);
}

TEST_F(LinearField, DoubleFieldsAndOrthographicCameras) {
  const Camera ortho = Camera::orthographic({1.0, 0.5, 3.0}, {1.0, 0.5, 0.5}, {0, 1, 0}, 1.3);
  expect_analytic_slice(slice_scene({{1, 0.5, 0.25}, {0, 0, 1}}, ortho), grid_.blocks<double>(2, 1, 1),
                        linear_field);
}

TEST_F(LinearField, AbsentRangeIsTheFieldsMinimumAndMaximum) {
  Scene explicit_range = slice_scene({{1, 0.5, 0.5}, {0.3, -0.5, 0.8}}, kOblique);
  // The linear field's extremes sit on the domain's corners.
  explicit_range.slices[0].range = ValueRange{linear_field({0, 1, 0}), linear_field({2, 0, 1})};
  Scene absent = explicit_range;
  absent.slices[0].range.reset();
  const auto blocks = grid_.blocks(2, 2, 1);
  const Image a = render_local(blocks, explicit_range).image;
  const Image b = render_local(blocks, absent).image;
  float worst = 0;
  for (std::size_t i = 0; i < 4 * a.pixel_count(); ++i) worst = std::max(worst, std::fabs(a.rgba()[i] - b.rgba()[i]));
  EXPECT_LE(worst, 1e-6f);
}

TEST_F(LinearField, EqualRangeEndsMakeAStepAtThatValue) {
  Scene scene = slice_scene({{1, 0.5, 0.5}, {0, 0, 1}}, kFront, "grey");
  scene.slices[0].range = ValueRange{1.0, 1.0};
  const RenderResult r = render_local(grid_.blocks(1, 1, 1), scene);
  std::size_t above = 0, below = 0;
  for (int y = 0; y < scene.height; ++y)
    for (int x = 0; x < scene.width; ++x) {
      const auto hit = analytic_point(*scene.camera, scene.width, scene.height, x, y, scene.slices[0].plane);
      if (!hit || hit->margin < 1e-6 || std::fabs(linear_field(hit->p) - 1.0) < 1e-4) continue;
      const float want = linear_field(hit->p) > 1.0 ? 1.0f : 0.0f;
      EXPECT_EQ(r.image.rgba()[4 * r.image.index(x, y)], want) << x << "," << y;
      (want > 0 ? above : below) += 1;
    }
  EXPECT_GT(above, 0u);
  EXPECT_GT(below, 0u);
}

TEST(SliceFields, AnyFieldOfTheBlockColoursTheSlice) {
  const Grid first(41, 21, 21, wavy_field);
  const Grid second(41, 21, 21, linear_field);
  std::vector<FieldSet> sets;
  const auto a = first.blocks(2, 1, 1, "wavy");
  const auto b = second.blocks<double>(2, 1, 1, "linear");
  for (std::size_t i = 0; i < a.size(); ++i) sets.push_back(FieldSet{a[i], b[i]});
  Scene scene = slice_scene({{1, 0.5, 0.5}, {0.3, -0.5, 0.8}}, kOblique);
  scene.slices[0].field = "linear";
  const Image by_name = render_local(sets, scene).image;
  const Image alone = render_local(b, scene).image;
  scene.slices[0].field = "";
  const Image first_field = render_local(sets, scene).image;
  const Image wavy_alone = render_local(a, scene).image;
  std::size_t differ_from_first = 0;
  for (std::size_t i = 0; i < 4 * by_name.pixel_count(); ++i) {
    EXPECT_EQ(by_name.rgba()[i], alone.rgba()[i]) << i;
    EXPECT_EQ(first_field.rgba()[i], wavy_alone.rgba()[i]) << i;
    differ_from_first += by_name.rgba()[i] != first_field.rgba()[i] ? 1 : 0;
  }
  EXPECT_GT(differ_from_first, by_name.pixel_count() / 4);

  scene.slices[0].field = "pressure";
  try {
    render_local(sets, scene);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("scene.slices[0].field"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pressure"), std::string::npos) << e.what();
  }
}

struct ImageGap {
  float max_rgba = 0;
  std::size_t alpha_or_depth_mismatches = 0;
};

ImageGap gap(const Image& a, const Image& b) {
  ImageGap g;
  for (std::size_t p = 0; p < a.pixel_count(); ++p) {
    for (int c = 0; c < 4; ++c) g.max_rgba = std::max(g.max_rgba, std::fabs(a.rgba()[4 * p + c] - b.rgba()[4 * p + c]));
    const bool depth_differs = !(a.depth()[p] == b.depth()[p]);
    g.alpha_or_depth_mismatches += (a.rgba()[4 * p + 3] != b.rgba()[4 * p + 3] || depth_differs) ? 1 : 0;
  }
  return g;
}

TEST(SliceSeams, OneTwoFourAndEightBlocksGiveTheSameImage) {
  const Grid grid(41, 21, 21, wavy_field);
  for (const Plane& plane : {Plane{{1, 0.5, 0.5}, {0.3, -0.5, 0.8}}, Plane{{1.0, 0.5, 0.5}, {1, 0, 0}},
                             Plane{{1, 0.5, 0.5}, {0, 0, 1}}}) {
    Scene scene = slice_scene(plane, kOblique, "plasma");
    scene.slices[0].range.reset();
    const Image one = render_local(grid.blocks(1, 1, 1), scene).image;
    for (const auto& [px, py, pz] : {std::tuple{2, 1, 1}, std::tuple{2, 2, 1}, std::tuple{2, 2, 2}, std::tuple{8, 1, 1}}) {
      const RenderResult split = render_local(grid.blocks(px, py, pz), scene);
      const ImageGap g = gap(one, split.image);
      const std::string what = std::to_string(px * py * pz) + " blocks";
      EXPECT_LE(g.max_rgba, kOneLevel) << what;
      EXPECT_LE(g.max_rgba, kColorTolerance) << what << ": tighter than required, as the nodes are shared";
      EXPECT_EQ(g.alpha_or_depth_mismatches, 0u) << what;
    }
  }
}

TEST(SliceBackends, EveryBackendAgreesWithScalar) {
  const Grid grid(41, 21, 21, wavy_field);
  Scene scene = slice_scene({{1, 0.5, 0.5}, {0.3, -0.5, 0.8}}, kOblique, "viridis");
  scene.isosurfaces.push_back(Isosurface{0.9});
  scene.options.backend = Backend::scalar;
  const Image reference = render_local(grid.blocks(2, 1, 1), scene).image;
  for (Backend b : available_backends()) {
    scene.options.backend = b;
    for (int batch : {1, 16, 256}) {
      scene.options.batch_size = batch;
      const RenderResult r = render_local(grid.blocks(2, 1, 1), scene);
      const ImageGap g = gap(reference, r.image);
      EXPECT_LE(g.max_rgba, kOneLevel) << backend_name(b) << ", batch " << batch;
      EXPECT_GT(r.stats.slice_pixels, 0u);
    }
  }
}

TEST(SliceThreads, ThreadCountChangesNothing) {
  const Grid grid(41, 21, 21, wavy_field);
  Scene scene = slice_scene({{1, 0.5, 0.5}, {0.3, -0.5, 0.8}}, kOblique);
  scene.isosurfaces.push_back(Isosurface{0.9});
  scene.options.threads = 1;
  const Image one = render_local(grid.blocks(2, 1, 1), scene).image;
  scene.options.threads = 3;
  const Image three = render_local(grid.blocks(2, 1, 1), scene).image;
  const ImageGap g = gap(one, three);
  EXPECT_EQ(g.max_rgba, 0.0f);
  EXPECT_EQ(g.alpha_or_depth_mismatches, 0u);
}

// A ball of radius 0.3 around (1, 0.5, 0.5): the isosurface at 0.3 of the distance.
double ball_distance(Vec3d p) { return length(p - Vec3d{1, 0.5, 0.5}); }

double ball_hit(const Ray& ray) {
  const Vec3d oc = ray.origin - Vec3d{1, 0.5, 0.5};
  const double half_b = dot(oc, ray.direction);
  const double disc = half_b * half_b - (dot(oc, oc) - 0.09);
  if (disc < 0) return std::numeric_limits<double>::infinity();
  return -half_b - std::sqrt(disc);
}

TEST(SliceAndIsosurface, TheNearerWinsAtEachPixel) {
  const Grid grid(41, 21, 21, ball_distance);
  const Camera camera = Camera::perspective({1.2, 0.7, 2.8}, {1.0, 0.5, 0.5}, {0, 1, 0}, 22.0);
  // Through the ball, in front of its centre: the cap in front of the plane
  // shows the surface; around it the slice hides the rest of the ball.
  Scene scene = slice_scene({{1, 0.5, 0.65}, {0, 0, 1}}, camera, "grey");
  scene.slices[0].range = ValueRange{0.0, 1.0};
  scene.isosurfaces.push_back(Isosurface{0.3, {1.0f, 0.8f, 0.3f}});
  const double h = 0.05;
  const RenderResult r = render_local(grid.blocks(2, 1, 1), scene);
  std::size_t surface_wins = 0, slice_wins = 0;
  for (int y = 0; y < scene.height; ++y)
    for (int x = 0; x < scene.width; ++x) {
      const auto slice = analytic_point(camera, scene.width, scene.height, x, y, scene.slices[0].plane);
      const double t_ball = ball_hit(camera.ray(x + 0.5, y + 0.5, scene.width, scene.height));
      if (!slice || slice->margin < 1e-6 || std::fabs(t_ball - slice->t) < 0.5 * h) continue;
      const std::size_t p = r.image.index(x, y);
      const float* px = r.image.rgba() + 4 * p;
      const std::string where = std::to_string(x) + "," + std::to_string(y);
      if (t_ball < slice->t) {
        EXPECT_NEAR(r.image.depth()[p], t_ball, 0.2 * h) << where;
        EXPECT_NEAR(px[1], 0.8f * px[0], 1e-4f) << where << ": the surface's colour";
        ++surface_wins;
      } else {
        EXPECT_NEAR(r.image.depth()[p], slice->t, 1e-5 * slice->t) << where;
        const float grey = static_cast<float>(ball_distance(slice->p));
        EXPECT_NEAR(px[0], grey, 0.01f) << where << ": the slice's grey";
        EXPECT_NEAR(px[2], px[0], 1e-6f) << where;
        ++slice_wins;
      }
    }
  EXPECT_GT(surface_wins, 50u);
  EXPECT_GT(slice_wins, 500u);
}

TEST(SliceAndIsosurface, RaysStopAtTheSliceSoASurfaceBehindItIsNotMarched) {
  const Grid grid(41, 21, 21, ball_distance);
  Scene scene = slice_scene({{1, 0.5, 0.9}, {0, 0, 1}}, kFront, "grey");
  scene.isosurfaces.push_back(Isosurface{0.3});
  const RenderResult with_slice = render_local(grid.blocks(2, 1, 1), scene);
  scene.slices.clear();
  const RenderResult without = render_local(grid.blocks(2, 1, 1), scene);
  EXPECT_GT(without.stats.hits, 0u);
  EXPECT_GT(without.stats.rays_queued, 0u);
  // The slice covers the ball from this side: rays end before the surface,
  // and those whose active cells all lie behind the slice are not queued.
  EXPECT_EQ(with_slice.stats.hits, 0u);
  EXPECT_LT(with_slice.stats.rays_queued, without.stats.rays_queued);
  EXPECT_LT(with_slice.stats.lane_steps, without.stats.lane_steps);
}

TEST(SliceEdgeCases, OutsideTheDomainDrawsNothing) {
  const Grid grid(41, 21, 21, linear_field);
  for (const Plane& plane : {Plane{{1, 0.5, 1.5}, {0, 0, 1}}, Plane{{-0.5, 0, 0}, {1, 0, 0}},
                             Plane{{5, 5, 5}, {1, 1, 1}}}) {
    const RenderResult r = render_local(grid.blocks(2, 1, 1), slice_scene(plane, kOblique));
    EXPECT_EQ(r.stats.slice_pixels, 0u);
    for (std::size_t p = 0; p < r.image.pixel_count(); ++p) {
      ASSERT_EQ(r.image.rgba()[4 * p + 3], 0.0f) << p;
      ASSERT_EQ(r.image.depth()[p], std::numeric_limits<float>::infinity()) << p;
    }
  }
}

TEST(SliceEdgeCases, CameraOnThePlaneDrawsNothingAndNoNan) {
  const Grid grid(41, 21, 21, linear_field);
  // The eye in the plane z = 0.5, inside the domain and outside it.
  for (const Vec3d eye : {Vec3d{0.3, 0.5, 0.5}, Vec3d{-1.0, 0.5, 0.5}}) {
    const Camera camera = Camera::perspective(eye, {1.5, 0.5, 0.5}, {0, 1, 0}, 40.0);
    Scene scene = slice_scene({{1, 0.5, 0.5}, {0, 0, 1}}, camera);
    scene.width = 81;  // an odd width: the middle column's rays lie in the plane
    const RenderResult r = render_local(grid.blocks(2, 1, 1), scene);
    EXPECT_EQ(r.stats.slice_pixels, 0u);
    for (std::size_t p = 0; p < r.image.pixel_count(); ++p) {
      for (int c = 0; c < 4; ++c) ASSERT_EQ(r.image.rgba()[4 * p + c], 0.0f) << p;
      ASSERT_FALSE(std::isnan(r.image.depth()[p])) << p;
    }
  }
}

TEST(SliceEdgeCases, RenderBlocksPutsTheBackgroundAroundTheSlice) {
  const Grid grid(41, 21, 21, linear_field);
  Scene scene = slice_scene({{1, 0.5, 0.5}, {0, 0, 1}}, kFront, "grey");
  scene.background = {0.2f, 0.4f, 0.6f};
  const RenderResult r = render_blocks(grid.blocks(1, 1, 1), scene);
  const float* corner = r.image.rgba();  // pixel (0, 0): its ray passes above the domain
  EXPECT_FLOAT_EQ(corner[0], 0.2f);
  EXPECT_FLOAT_EQ(corner[2], 0.6f);
  const float* centre = r.image.rgba() + 4 * r.image.index(scene.width / 2, scene.height / 2);
  EXPECT_NEAR(centre[0], centre[2], 1e-6f);  // grey, not the background
}

void expect_scene_error(const Scene& scene, const std::string& key) {
  const Grid grid(9, 5, 5, linear_field);
  try {
    render_local(grid.blocks(1, 1, 1), scene);
    FAIL() << "expected InvalidArgument naming " << key;
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(SliceValidation, BadSlicesAreNamedByKey) {
  const Scene good = slice_scene({{1, 0.5, 0.5}, {0, 0, 1}}, kFront);
  Scene s = good;
  s.slices[0].plane.normal = {0, 0, 0};
  expect_scene_error(s, "scene.slices[0].plane.normal");
  s = good;
  s.slices[0].plane.normal = {0, std::nan(""), 1};
  expect_scene_error(s, "scene.slices[0].plane.normal");
  s = good;
  s.slices[0].plane.point = {0, std::numeric_limits<double>::infinity(), 1};
  expect_scene_error(s, "scene.slices[0].plane.point");
  s = good;
  s.slices.push_back(good.slices[0]);
  s.slices[1].opacity = 1.5f;
  expect_scene_error(s, "scene.slices[1].opacity");
  s = good;
  s.slices[0].opacity = -0.5f;
  expect_scene_error(s, "scene.slices[0].opacity");
  s = good;
  s.slices[0].range = ValueRange{2.0, 1.0};
  expect_scene_error(s, "scene.slices[0].range");
  s = good;
  s.slices[0].range = ValueRange{0.0, std::nan("")};
  expect_scene_error(s, "scene.slices[0].range");
}

TEST(SliceValidation, NonFiniteNodeIsNamedWhenTheRangeComesFromTheData) {
  std::vector<float> values(5 * 5 * 5, 1.0f);
  values[3 + 5 * (2 + 5 * 1)] = std::nanf("");
  const FieldView<float> view(values.data(), {5, 5, 5}, {0, 0, 0}, {0.25, 0.25, 0.25}, {}, "rho");
  Scene scene = slice_scene({{0.5, 0.5, 0.5}, {0, 0, 1}}, kFront);
  scene.slices[0].range.reset();
  try {
    render_local({AnyField{view}}, scene);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("field 'rho'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(3, 2, 1)"), std::string::npos) << e.what();
  }
}

}  // namespace
