// Bands: a frame rendered and composited band after band of rows
// (RenderOptions::band_rows) is the frame rendered whole, bit for bit, for
// every kind of scene element and for bands that do not divide the image or
// the 64x16 screen tiles the threads share out.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "image_compare.hpp"
#include "spheres.hpp"
#include "vismo/vismo.hpp"

namespace {

class Bands : public ::testing::Test {
 protected:
  // 200x72: neither the tiles nor most band heights divide it.
  vismo::Scene base_scene(const std::string& view = "oblique") const {
    vismo::Scene scene;
    scene.width = 200;
    scene.height = 72;
    scene.camera = vismo::spheres::view_camera(view, data_.params);
    scene.options.threads = 2;
    scene.options.store_normals = true;
    return scene;
  }

  static vismo::Slice opaque_slice(double x, float opacity) {
    vismo::Slice slice;
    slice.plane = {{x, 0.5, 0.5}, {1, 0.3, 0.1}};
    slice.range = vismo::ValueRange{0.0, 3.0};
    slice.opacity = opacity;
    return slice;
  }

  // Every band height against one band, the whole image.
  void expect_bands_change_nothing(vismo::Scene scene) const {
    scene.options.band_rows = 0;
    const vismo::RenderResult whole = vismo::render_blocks(data_.blocks, scene);
    ASSERT_GT(vismo_test::hit_pixels(whole.image), whole.image.pixel_count() / 20);
    for (const int rows : {1, 7, 16, 40, 71, 72, 1000}) {
      SCOPED_TRACE(std::to_string(rows) + " rows a band");
      scene.options.band_rows = rows;
      const vismo::RenderResult banded = vismo::render_blocks(data_.blocks, scene);
      EXPECT_IMAGES_BITWISE_EQUAL(whole.image, banded.image);
      EXPECT_EQ(whole.stats.rays_queued, banded.stats.rays_queued);
      EXPECT_EQ(whole.stats.samples, banded.stats.samples);
      EXPECT_EQ(whole.stats.slice_pixels, banded.stats.slice_pixels);
    }
  }

  const vismo::spheres::Dataset data_{vismo::spheres::with_size(40, 2, 0.5)};  // P = 2 blocks
};

TEST_F(Bands, OpaqueAndTranslucentIsosurfaces) {
  for (const std::string view : {"oblique", "inside"}) {
    SCOPED_TRACE(view);
    vismo::Scene scene = base_scene(view);
    scene.isosurfaces.push_back({1.0, {1.0f, 0.8f, 0.3f}, 1.0f});
    scene.isosurfaces.push_back({1.6, {0.2f, 0.5f, 1.0f}, 0.4f});
    expect_bands_change_nothing(scene);
  }
}

TEST_F(Bands, DoubleHitsAndOpaqueSlices) {
  vismo::Scene scene = base_scene();
  scene.isosurfaces.push_back({1.0, {1.0f, 0.8f, 0.3f}, 1.0f});
  scene.slices.push_back(opaque_slice(0.45, 1.0f));
  scene.options.hit_arithmetic = vismo::HitArithmetic::float64;
  expect_bands_change_nothing(scene);
}

TEST_F(Bands, OpaqueSlicesAlone) {
  vismo::Scene scene = base_scene();
  scene.slices.push_back(opaque_slice(0.45, 1.0f));
  scene.options.store_normals = false;
  expect_bands_change_nothing(scene);
}

TEST_F(Bands, JitteredVolumeWithTranslucentSliceAndSurface) {
  vismo::Scene scene = base_scene();
  scene.volume = vismo::Volume{"", vismo::TransferFunction::gaussian(1.0, 0.2, 8.0,
                                                                  vismo::Colormap::named("viridis"), 0.0, 3.0),
                               true};
  scene.isosurfaces.push_back({0.8, {1.0f, 0.8f, 0.3f}, 0.5f});
  scene.slices.push_back(opaque_slice(0.6, 0.3f));
  scene.options.jitter = true;
  expect_bands_change_nothing(scene);
}

TEST_F(Bands, ANegativeBandHeightIsNamed) {
  vismo::Scene scene = base_scene();
  scene.isosurfaces.push_back({1.0, {1.0f, 0.8f, 0.3f}, 1.0f});
  scene.options.band_rows = -1;
  try {
    vismo::render_blocks(data_.blocks, scene);
    FAIL() << "a negative band height was accepted";
  } catch (const vismo::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("options.band_rows"), std::string::npos) << e.what();
  }
}

}  // namespace
