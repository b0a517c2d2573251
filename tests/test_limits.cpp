// Inputs at the limits of float arithmetic and memory: each is refused with a vismo::Error naming
// the key, field node or size at fault, or renders an image without NaN. Never std::bad_alloc,
// never NaN pixels, never a silently different image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "error_message.hpp"
#include "vismo/vismo.hpp"

namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr float kInff = std::numeric_limits<float>::infinity();

using vismo_test::expect_error_naming;

bool has_nan(const vismo::Image& image) {
  for (std::size_t p = 0; p < 4 * image.pixel_count(); ++p)
    if (std::isnan(image.rgba()[p])) return true;
  return false;
}

// A sphere's distance field on 12^3 interior nodes with `ghost` layers around them (filled with the
// same function), x fastest.
class Limits : public ::testing::Test {
 protected:
  static constexpr int kN = 12;
  void fill(int ghost) {
    ghost_ = ghost;
    const int a = kN + 2 * ghost;
    values_.assign(static_cast<std::size_t>(a) * a * a, 0.0f);
    for (int k = 0; k < a; ++k)
      for (int j = 0; j < a; ++j)
        for (int i = 0; i < a; ++i) {
          const double x = (i - ghost) / 11.0 - 0.5, y = (j - ghost) / 11.0 - 0.5, z = (k - ghost) / 11.0 - 0.5;
          values_[static_cast<std::size_t>(i + a * (j + a * k))] = static_cast<float>(std::sqrt(x * x + y * y + z * z));
        }
  }
  float& node(int i, int j, int k) {
    const int a = kN + 2 * ghost_;
    return values_[static_cast<std::size_t>((i + ghost_) + a * ((j + ghost_) + a * (k + ghost_)))];
  }
  vismo::FieldView<float> view() const {
    return {values_.data(), {kN, kN, kN}, {0, 0, 0}, {1.0 / 11, 1.0 / 11, 1.0 / 11}, {ghost_, {}}, "sphere"};
  }
  vismo::Scene iso_scene() const {
    vismo::Scene s;
    s.isosurfaces.push_back({0.3});
    s.width = 32;
    s.height = 24;
    s.camera = vismo::Camera::perspective({0.5, 0.5, 3}, {0.5, 0.5, 0.5}, {0, 1, 0}, 30);
    s.options.threads = 1;
    return s;
  }
  // One slice through the middle alone, its range [0, 1] given.
  vismo::Scene slice_scene(float opacity) const {
    vismo::Scene s = iso_scene();
    s.isosurfaces.clear();
    vismo::Slice slice;
    slice.plane.point = {0.5, 0.5, 0.5};
    slice.range = vismo::ValueRange{0.0, 1.0};
    slice.opacity = opacity;
    s.slices.push_back(slice);
    return s;
  }
  vismo::Scene volume_scene(double sigma) const {
    vismo::Scene s = iso_scene();
    s.isosurfaces.clear();
    vismo::TransferFunction tf;
    tf.range_lo = 0;
    tf.range_hi = 1;
    tf.extinction = {{0.0, sigma}, {1.0, sigma}};
    s.volume = vismo::Volume{"", tf, true};
    return s;
  }
  vismo::RenderResult render(const vismo::Scene& scene) const { return vismo::render_blocks({vismo::AnyField{view()}}, scene); }

  std::vector<float> values_;
  int ghost_ = 0;
};

TEST_F(Limits, BackgroundThatIsNotAFiniteNonNegativeColourIsRefused) {
  // A NaN background made every pixel NaN.
  fill(0);
  for (const float bad : {kNaNf, kInff, -0.5f, 1e30f}) {
    vismo::Scene s = iso_scene();
    s.background = {0.1f, bad, 0.1f};
    expect_error_naming([&] { render(s); }, "scene.background");
  }
  vismo::Scene s = iso_scene();
  s.background = {0.1f, 0.2f, 0.3f};
  EXPECT_FALSE(has_nan(render(s).image));
}

TEST_F(Limits, LightingAndColoursBeyondFloatProductsAreRefused) {
  fill(0);
  for (const float bad : {kNaNf, kInff, -1.0f, 1e20f}) {
    vismo::Scene s = iso_scene();
    s.lighting.diffuse = bad;
    expect_error_naming([&] { render(s); }, "scene.lighting");
    s = iso_scene();
    s.isosurfaces[0].color = {bad, 0.5f, 0.5f};
    expect_error_naming([&] { render(s); }, "scene.isosurfaces[0].color");
  }
}

TEST_F(Limits, ExtinctionBeyondWhatFloatHoldsIsRefusedAndTheLargestAllowedRendersOpaque) {
  // 1e39 gave NaN pixels and 1e300 a black image, both through validation.
  fill(0);
  for (const double bad : {1e39, 1e300, 1e16}) expect_error_naming([&] { render(volume_scene(bad)); }, "scene.volume.transfer.extinction[0].extinction");
  vismo::Scene s = volume_scene(1e15);
  s.background = {0.0f, 0.0f, 1.0f};
  const vismo::Image image = render(s).image;
  ASSERT_FALSE(has_nan(image));
  // The middle pixel looks through the block: opaque, so none of the blue background shows.
  const std::size_t centre = static_cast<std::size_t>(12 * 32 + 16);
  EXPECT_EQ(image.rgba()[4 * centre + 2], image.rgba()[4 * centre + 0]) << "the background shows through";
  vismo::Scene unit = volume_scene(1.0);
  unit.volume->transfer.unit_distance = 1e-20;
  expect_error_naming([&] { render(unit); }, "scene.volume.transfer.unit_distance");
}

TEST_F(Limits, AnImageMemoryCannotHoldIsAVismoErrorNotBadAlloc) {
  // 46340^2 is below 2^31 pixels, the index cap, but needs 40 GiB of colour and depth.
  fill(0);
  vismo::Scene s = iso_scene();
  s.width = 46340;
  s.height = 46340;
  expect_error_naming([&] { render(s); }, "46340x46340");
  expect_error_naming([] { vismo::Image(46340, 46340); }, "MiB");
}

TEST_F(Limits, NonFiniteGhostNodesAreRefusedNamingTheNode) {
  // The survey checked interior nodes only; NaN or Inf in a ghost layer changed 1,000-7,000 pixels.
  for (const float bad : {kNaNf, kInff}) {
    fill(1);
    node(-1, 5, 6) = bad;
    expect_error_naming([&] { render(iso_scene()); }, "node (-1, 5, 6)");
    expect_error_naming([&] { render(volume_scene(2.0)); }, "node (-1, 5, 6)");
    fill(2);
    node(4, kN + 1, 3) = bad;
    expect_error_naming([&] { render(iso_scene()); }, "ghost node");
  }
  fill(2);
  EXPECT_FALSE(has_nan(render(iso_scene()).image));
}

TEST_F(Limits, SliceOnlySceneWithAGivenRangeRefusesANaNNode) {
  // Nothing marched and the range was given, so nothing read the values: the NaN took the first colour.
  fill(0);
  node(6, 6, 6) = kNaNf;
  const vismo::Scene s = slice_scene(1.0f);
  expect_error_naming([&] { render(s); }, "node (6, 6, 6)");
  node(6, 6, 6) = 0.5f;
  EXPECT_FALSE(has_nan(render(s).image));
}

TEST_F(Limits, SliceSamplesOfInfiniteOrOverflowingNodesAreRefusedBeforeTheyAreTaken) {
  // With the range given nothing else reads the field: an infinity sampled was inf - inf (FE_INVALID
  // under traps) or took the colormap's end, neighbours of +-3e38 a difference beyond float.
  fill(1);
  const vismo::Scene s = slice_scene(1.0f);
  node(6, 6, 6) = kInff;
  expect_error_naming([&] { render(s); }, "node (6, 6, 6)");
  node(6, 6, 6) = 3e38f;
  node(7, 6, 6) = -3e38f;
  expect_error_naming([&] { render(s); }, "overflows float arithmetic");
  fill(1);
  node(6, 6, -1) = kInff;  // a ghost node no sample reads: the slice renders
  EXPECT_FALSE(has_nan(render(s).image));
}

TEST_F(Limits, ValuesWhoseSecondDifferencesLeaveFloatAreRefused) {
  // f(i+1) - 2 f(i) + f(i-1) of values near 1e38 overflowed float (FE_OVERFLOW under traps): a
  // constant region passed the spread rule, and ghost nodes were checked for finiteness only.
  fill(1);
  node(-1, 5, 6) = 1e38f;
  expect_error_naming([&] { render(iso_scene()); }, "node (-1, 5, 6)");
  fill(0);
  for (float& v : values_) v = 1e38f;
  expect_error_naming([&] { render(iso_scene()); }, "beyond 4.2e37");
  for (float& v : values_) v = 4e37f;  // within the bound: renders (nothing crosses 0.3)
  EXPECT_FALSE(has_nan(render(iso_scene()).image));
}

TEST_F(Limits, LevelsStopsAndRangesFloatCannotHoldAreRefusedNamingTheKey) {
  // Marched in float: a level of 1e39 became an infinity (FE_OVERFLOW under traps).
  fill(0);
  vismo::Scene s = iso_scene();
  s.isosurfaces[0].level = 1e39;
  expect_error_naming([&] { render(s); }, "scene.isosurfaces[0].level");
  vismo::Scene v = volume_scene(2.0);
  v.volume->transfer.extinction.front().value = -1e39;
  expect_error_naming([&] { render(v); }, "scene.volume.transfer.extinction[0].value");
  vismo::Scene t = slice_scene(0.5f);
  t.slices[0].range = vismo::ValueRange{-1e39, 1.0};
  expect_error_naming([&] { render(t); }, "scene.slices[0].range");
  s.isosurfaces[0].level = 3e38;  // float holds it: no surface there, no error
  EXPECT_FALSE(has_nan(render(s).image));
}

// The unit-cube sphere scene with coordinates scaled by `length` and values by `value`: the same
// picture, so the same pixels up to float rounding.
vismo::Image scaled_render(const std::vector<float>& unit_values, double length, float value, int n) {
  std::vector<float> values(unit_values);
  for (float& v : values) v *= value;
  const double h = length / (n - 1);
  const vismo::FieldView<float> field(values.data(), {n, n, n}, {0, 0, 0}, {h, h, h}, {}, "sphere");
  vismo::Scene s;
  s.isosurfaces.push_back({0.3 * value});
  s.width = 32;
  s.height = 24;
  s.camera = vismo::Camera::perspective({0.5 * length, 0.6 * length, 3 * length},
                                        {0.5 * length, 0.5 * length, 0.5 * length}, {0, 1, 0}, 30);
  s.options.threads = 1;
  return vismo::render_blocks({vismo::AnyField{field}}, s).image;
}

TEST_F(Limits, ExtremeSpacingAndTinyValuesRenderLikeScaledOnesOrAreRefused) {
  // Spacing 1e-30 and 1e30 lost their normals (flat shading), 1e-40 gave a blank image; values of
  // 1e-30 lost their normals too.
  fill(0);
  const vismo::Image unit = scaled_render(values_, 1.0, 1.0f, kN);
  std::size_t covered = 0;
  for (std::size_t p = 0; p < unit.pixel_count(); ++p) covered += unit.rgba()[4 * p + 3] > 0.0f ? 1 : 0;
  ASSERT_GT(covered, unit.pixel_count() / 10);
  for (const auto& [length, value] : std::vector<std::pair<double, float>>{{1e-15, 1.0f}, {1e15, 1.0f}, {1.0, 1e-30f}, {1e-15, 1e-30f}}) {
    SCOPED_TRACE("length " + std::to_string(length) + " value " + std::to_string(value));
    const vismo::Image scaled = scaled_render(values_, length, value, kN);
    float worst = 0.0f;
    for (std::size_t p = 0; p < 4 * unit.pixel_count(); ++p) worst = std::max(worst, std::fabs(unit.rgba()[p] - scaled.rgba()[p]));
    EXPECT_LT(worst, 2e-3f) << "a channel differs from the unit-scale image by " << worst;
  }
  for (const double length : {1e-30 * 11, 1e30 * 11, 1e-40 * 11})
    expect_error_naming([&] { scaled_render(values_, length, 1.0f, kN); }, "spacing");
}

}  // namespace
