// Several fields per block: scene elements pick theirs by name, and fields
// that do not share the block's grid are refused naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "vismo/vismo.hpp"

namespace {

constexpr int kN = 17;

// |p - centre| / radius on the unit cube, scaled by `scale`.
std::vector<float> sphere_values(double radius, double scale) {
  std::vector<float> v(kN * kN * kN);
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) {
        const double x = i / 16.0 - 0.5, y = j / 16.0 - 0.5, z = k / 16.0 - 0.5;
        v[static_cast<std::size_t>(i + kN * (j + kN * k))] =
            static_cast<float>(scale * std::sqrt(x * x + y * y + z * z) / radius);
      }
  return v;
}

class FieldSetTest : public ::testing::Test {
 protected:
  std::vector<float> small_ = sphere_values(0.2, 1.0), large_ = sphere_values(0.4, 1.0);
  vismo::FieldView<float> small_view_{small_.data(), {kN, kN, kN}, {0, 0, 0}, {1.0 / 16, 1.0 / 16, 1.0 / 16}, {},
                                      "small"};
  vismo::FieldView<float> large_view_{large_.data(), {kN, kN, kN}, {0, 0, 0}, {1.0 / 16, 1.0 / 16, 1.0 / 16}, {},
                                      "large"};
  vismo::Scene scene_ = [] {
    vismo::Scene s;
    s.isosurfaces.push_back({1.0});
    s.width = 64;
    s.height = 64;
    s.camera = vismo::Camera::perspective({0.5, 0.5, 3}, {0.5, 0.5, 0.5}, {0, 1, 0}, 30);
    return s;
  }();

  std::int64_t covered_pixels(const vismo::Scene& scene) {
    const vismo::RenderResult r = vismo::render_local(std::vector<vismo::FieldSet>{{small_view_, large_view_}}, scene);
    std::int64_t n = 0;
    for (std::size_t p = 0; p < r.image.pixel_count(); ++p) n += r.image.rgba()[4 * p + 3] > 0.5f ? 1 : 0;
    return n;
  }
};

TEST_F(FieldSetTest, IsosurfacePicksItsFieldByName) {
  vismo::Scene first = scene_, small = scene_, large = scene_;
  small.isosurfaces[0].field = "small";
  large.isosurfaces[0].field = "large";
  const std::int64_t n_first = covered_pixels(first), n_small = covered_pixels(small), n_large = covered_pixels(large);
  EXPECT_EQ(n_first, n_small);  // empty name: the first field
  // Twice the radius covers about four times the pixels.
  EXPECT_GT(n_small, 100);
  EXPECT_NEAR(static_cast<double>(n_large) / static_cast<double>(n_small), 4.0, 0.5);
}

TEST_F(FieldSetTest, UnknownFieldIsNamedWithTheKnownOnes) {
  vismo::Scene scene = scene_;
  scene.isosurfaces[0].field = "pressure";
  try {
    covered_pixels(scene);
    FAIL() << "no exception";
  } catch (const vismo::InvalidArgument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene.isosurfaces[0].field"), std::string::npos) << what;
    EXPECT_NE(what.find("'pressure'"), std::string::npos) << what;
    EXPECT_NE(what.find("'small', 'large'"), std::string::npos) << what;
  }
}

TEST_F(FieldSetTest, FieldsOfOneBlockMustShareTheGrid) {
  const vismo::FieldView<float> shifted{large_.data(), {kN, kN, kN}, {0.5, 0, 0}, {1.0 / 16, 1.0 / 16, 1.0 / 16},
                                        {}, "shifted"};
  try {
    vismo::render_local(std::vector<vismo::FieldSet>{{small_view_, shifted}}, scene_);
    FAIL() << "no exception";
  } catch (const vismo::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("field 'shifted'"), std::string::npos) << e.what();
  }
}

}  // namespace
