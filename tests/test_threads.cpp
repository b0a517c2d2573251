// Determinism: the image does not depend on the number of worker threads (bitwise) nor on the batch
// size (same coverage, depths within float rounding).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "image_compare.hpp"
#include "spheres.hpp"
#include "vismo/detail/marcher.hpp"
#include "vismo/vismo.hpp"

namespace {

// Two blocks of 16 small spheres with an opaque and a translucent isosurface, so that rays cross block
// faces, hit several surfaces and blend front to back. 200x72 does not divide into the 64x16 screen
// tiles the threads share out, so partial tiles are covered too.
class Determinism : public ::testing::Test {
 protected:
  vismo::RenderResult render(int threads, int batch_size, const std::string& view = "oblique") const {
    vismo::Scene scene;
    scene.isosurfaces.push_back({1.0, {1.0f, 0.8f, 0.3f}, 1.0f});
    scene.isosurfaces.push_back({1.6, {0.2f, 0.5f, 1.0f}, 0.4f});  // a translucent shell around each sphere
    scene.width = 200;
    scene.height = 72;
    scene.camera = vismo::spheres::view_camera(view, data_.params);
    scene.options.threads = threads;
    scene.options.batch_size = batch_size;
    scene.options.store_normals = true;
    return vismo::render_blocks(data_.blocks, scene);
  }

  const vismo::spheres::Dataset data_{vismo::spheres::with_size(40, 2, 0.5)};  // P = 2 blocks
};

TEST_F(Determinism, OneTwoAndThreeThreadsGiveBitwiseIdenticalImages) {
  // Every pixel's ray is marched by exactly one thread per block and blocks are composited one after
  // the other, so nothing about the result may depend on which thread took which tile.
  for (const std::string view : {"oblique", "inside"}) {
    SCOPED_TRACE(view);
    const vismo::RenderResult one = render(1, 0, view);
    ASSERT_EQ(one.stats.threads, 1);
    const std::size_t hits = vismo_test::hit_pixels(one.image);
    ASSERT_GT(hits, one.image.pixel_count() / 10);
    for (const int threads : {2, 3}) {
      SCOPED_TRACE(std::to_string(threads) + " threads");
      const vismo::RenderResult many = render(threads, 0, view);
      EXPECT_EQ(many.stats.threads, threads);
      EXPECT_IMAGES_BITWISE_EQUAL(one.image, many.image);
      EXPECT_EQ(many.stats.rays_queued, one.stats.rays_queued);
      EXPECT_EQ(many.stats.hits, one.stats.hits);
    }
  }
}

TEST_F(Determinism, RepeatedRendersWithThreeThreadsAreBitwiseIdentical) {
  const vismo::RenderResult first = render(3, 0);
  for (int repeat = 0; repeat < 3; ++repeat) EXPECT_IMAGES_BITWISE_EQUAL(first.image, render(3, 0).image);
}

TEST_F(Determinism, AllCoresByDefaultMatchesOneThread) {
  const vismo::RenderResult automatic = render(0, 0);
  EXPECT_GE(automatic.stats.threads, 1);
  EXPECT_IMAGES_BITWISE_EQUAL(render(1, 0).image, automatic.image);
}

TEST_F(Determinism, BatchSizesGiveTheSameCoverageAndDepth) {
  // A ray's marching does not depend on which other rays share its batch; lanes differ only in how
  // SIMD backends may round (fused multiply-add), so depths may differ by float rounding of t
  // (~1e-6 relative) but coverage may not.
  const vismo::RenderResult reference = render(2, 256);
  ASSERT_EQ(reference.stats.batch_size, 256);
  for (const int batch : {1, 3, 16, 100, 255, 257, 1024}) {
    SCOPED_TRACE("batch " + std::to_string(batch));
    const vismo::RenderResult r = render(2, batch);
    EXPECT_EQ(r.stats.batch_size, batch);
    const vismo_test::ImageDiff d = vismo_test::diff_images(reference.image, r.image);
    EXPECT_EQ(d.coverage_pixels, 0u) << vismo_test::describe(d, r.image.width());
    for (std::size_t p = 0; p < r.image.pixel_count(); ++p) {
      const float a = reference.image.depth()[p], b = r.image.depth()[p];
      if (std::isfinite(a)) {
        ASSERT_NEAR(a, b, 1e-6f * a) << "pixel " << p;
      }
    }
    EXPECT_LE(d.max_rgba, 1e-5) << vismo_test::describe(d, r.image.width());
    EXPECT_EQ(r.stats.rays_queued, reference.stats.rays_queued);
  }
}

TEST_F(Determinism, DefaultBatchSizeIsTheDocumentedOne) {
  EXPECT_EQ(render(1, 0).stats.batch_size, vismo::detail::kDefaultBatchSize);
}

}  // namespace

namespace {

// render.hpp's thread-safety contract: calls from several host threads at once (each with its own
// workers) give each the image it gives alone, whether they share the field and scene or not.
TEST_F(Determinism, ConcurrentRendersOfTheSameSceneMatchARenderAlone) {
  const vismo::RenderResult alone = render(2, 0);
  std::vector<vismo::RenderResult> results(4);
  std::vector<std::thread> callers;
  for (std::size_t t = 0; t < results.size(); ++t) callers.emplace_back([&, t] { results[t] = render(2, 0); });
  for (std::thread& c : callers) c.join();
  for (const vismo::RenderResult& r : results) EXPECT_IMAGES_BITWISE_EQUAL(alone.image, r.image);
}

TEST_F(Determinism, ConcurrentRendersOfDifferentFieldsMatchRendersAlone) {
  // A second field: the same spheres scaled (other levels cross them elsewhere), and a view each.
  std::vector<float> scaled(data_.values);
  for (float& v : scaled) v *= 1.25f;
  const std::vector<vismo::AnyField> other = vismo::spheres::subdomain_views(scaled, data_.params);
  const auto render_other = [&] {
    vismo::Scene scene;
    scene.isosurfaces.push_back({1.5, {0.3f, 1.0f, 0.3f}, 1.0f});
    scene.width = 120;
    scene.height = 60;
    scene.camera = vismo::spheres::view_camera("inside", data_.params);
    scene.options.threads = 2;
    return vismo::render_blocks(other, scene);
  };
  const vismo::RenderResult first_alone = render(2, 0), second_alone = render_other();
  vismo::RenderResult first, second;
  std::thread a([&] { first = render(2, 0); }), b([&] { second = render_other(); });
  a.join();
  b.join();
  EXPECT_IMAGES_BITWISE_EQUAL(first_alone.image, first.image);
  EXPECT_IMAGES_BITWISE_EQUAL(second_alone.image, second.image);
  EXPECT_GT(vismo_test::hit_pixels(second.image), 0u);
}

}  // namespace
