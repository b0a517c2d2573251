// HitArithmetic::float64 on the sphere field (float data): without the hit
// correction it gives the float32 image up to rounding; with it, hits and
// normals no less accurate against the analytic spheres. The double field
// with a large offset, where float32 hits are a voxel off, and the scene
// with a slice in front are in test_extremes.cpp (Extremes.LargeOffset*).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "spheres.hpp"
#include "vismo/vismo.hpp"

namespace {

using vismo::HitArithmetic;
using vismo::HitCorrection;

// The dataset's two subdomains of n^3 nodes with K^3 spheres each of radius s R.
struct Spheres {
  Spheres(int n, int K, double s)
      : params{2, n, K, s},
        values(vismo::spheres::make_subdomain(params)),
        blocks(vismo::spheres::subdomain_views(values, params)) {}
  vismo::spheres::Params params;
  std::vector<float> values;
  std::vector<vismo::AnyField> blocks;
};

vismo::Scene spheres_scene(const Spheres& st, HitCorrection correction, HitArithmetic arithmetic,
                           int threads = 2) {
  vismo::Scene scene = vismo::spheres::surface_scene(st.params, "front", 512, 256);
  scene.options.store_normals = true;
  scene.options.threads = threads;
  scene.options.hit_correction = correction;
  scene.options.hit_arithmetic = arithmetic;
  return scene;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

bool same_pixels(const vismo::Image& a, const vismo::Image& b) {
  const std::size_t n = a.pixel_count();
  return std::equal(a.rgba(), a.rgba() + 4 * n, b.rgba()) &&
         std::equal(a.depth(), a.depth() + n, b.depth()) &&
         std::equal(a.normals(), a.normals() + 3 * n, b.normals());
}

}  // namespace

TEST(HitArithmetic, WithoutCorrectionDoubleGivesTheFloatImageUpToRounding) {
  const Spheres st(96, 1, 1.0);
  const vismo::Image float32 =
      vismo::render_blocks(st.blocks, spheres_scene(st, HitCorrection::none, HitArithmetic::float32)).image;
  const vismo::Image float64 =
      vismo::render_blocks(st.blocks, spheres_scene(st, HitCorrection::none, HitArithmetic::float64)).image;
  const double h = st.params.spacing();
  std::vector<double> depth_h, colour;
  std::size_t changed = 0;
  for (std::size_t p = 0; p < float32.pixel_count(); ++p) {
    ASSERT_EQ(std::isfinite(float32.depth()[p]), std::isfinite(float64.depth()[p])) << "pixel " << p;
    if (!std::isfinite(float32.depth()[p])) continue;
    depth_h.push_back(std::fabs(static_cast<double>(float64.depth()[p]) - float32.depth()[p]) / h);
    changed += float64.depth()[p] != float32.depth()[p] ? 1 : 0;
    for (int c = 0; c < 3; ++c)
      colour.push_back(std::fabs(float64.rgba()[4 * p + c] - float32.rgba()[4 * p + c]));
  }
  ASSERT_GT(depth_h.size(), 20000u);
  // The float march refines each crossing with 3 Illinois iterations, the
  // double pass to convergence: a few pixels move by that refinement's error.
  EXPECT_LT(quantile(depth_h, 0.99), 1e-4);
  EXPECT_LT(quantile(depth_h, 0.999), 1e-3);
  EXPECT_LT(quantile(colour, 0.999), 1e-3);
  EXPECT_LT(quantile(colour, 1.0), 5e-3);
  // The hits were solved again: depths move by their float rounding.
  EXPECT_GT(changed, depth_h.size() / 20);
  // Per pixel, so the same on any number of threads.
  const vismo::Image one_thread =
      vismo::render_blocks(st.blocks, spheres_scene(st, HitCorrection::none, HitArithmetic::float64, 1))
          .image;
  EXPECT_TRUE(same_pixels(one_thread, float64));
}

TEST(HitArithmetic, WithTheCorrectionDoubleIsNoLessAccurateOnSpheres) {
  // Large spheres (rho = 38 voxels) and small ones (rho = 9.5).
  for (const auto& [K, s] : {std::pair{1, 1.0}, std::pair{2, 0.5}}) {
    const Spheres st(96, K, s);
    vismo::spheres::Accuracy accuracy[2];
    for (HitArithmetic a : {HitArithmetic::float32, HitArithmetic::float64}) {
      const vismo::Scene scene = spheres_scene(st, HitCorrection::quadratic, a);
      const vismo::Image img = vismo::render_blocks(st.blocks, scene).image;
      accuracy[static_cast<int>(a)] = vismo::spheres::measure_accuracy(img, *scene.camera, st.params, scene);
    }
    const vismo::spheres::Accuracy &float32 = accuracy[0], &float64 = accuracy[1];
    const std::string where = "K " + std::to_string(K) + " s " + std::to_string(s);
    ASSERT_GT(float32.both_hit_pixels, 10000) << where;
    // The same pixels hit: the march decides coverage, not the re-solve.
    EXPECT_EQ(float64.mismatched_pixels, float32.mismatched_pixels) << where;
    // The corrected crossing solved to convergence instead of the kernel's
    // one Newton step: depth errors fall (measured: p99 by 3x for K 1, 9x
    // for K 2). RMS and max include the few silhouette pixels whose rays
    // pass a small sphere and hit one far behind (39 h for K 2), which the
    // march decides: only no worse there, but for the more exact solve of
    // that far hit (a few 1e-4 h).
    EXPECT_LT(float64.depth_p99_h, 0.5 * float32.depth_p99_h) << where;
    EXPECT_LE(float64.depth_rms_h, float32.depth_rms_h + 1e-3) << where;
    EXPECT_LE(float64.depth_max_h, float32.depth_max_h + 1e-3) << where;
    // Normals at the corrected hit rather than at the trilinear one
    // (measured: p99 9x and 8x lower).
    EXPECT_LT(float64.normal_p99_deg, 0.5 * float32.normal_p99_deg) << where;
    EXPECT_LE(float64.normal_rms_deg, float32.normal_rms_deg) << where;
    EXPECT_GE(float64.psnr_db, float32.psnr_db - 0.1) << where;
  }
}

TEST(HitArithmetic, ScenesWithMoreThanOpaqueHitsAreNamedErrors) {
  const Spheres st(16, 1, 1.0);
  const vismo::Scene base = spheres_scene(st, HitCorrection::quadratic, HitArithmetic::float64);
  const auto expect_named = [&](const vismo::Scene& scene, const std::string& key) {
    try {
      vismo::render_blocks(st.blocks, scene);
      ADD_FAILURE() << "no error for " << key;
    } catch (const vismo::InvalidArgument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("options.hit_arithmetic"), std::string::npos) << what;
      EXPECT_NE(what.find(key), std::string::npos) << what;
    }
  };
  vismo::Scene translucent = base;
  translucent.isosurfaces[0].opacity = 0.5f;
  expect_named(translucent, "scene.isosurfaces[0]");
  vismo::Scene with_volume = base;
  with_volume.volume = vismo::Volume{
      "", vismo::TransferFunction::gaussian(1.0, 0.1, 6.0, vismo::Colormap::named("plasma"), 0.5, 1.5)};
  expect_named(with_volume, "scene.volume");
  vismo::Scene translucent_slice = base;
  vismo::Slice slice;
  slice.plane = {{1, 0.5, 0.5}, {0, 0, 1}};
  slice.opacity = 0.5f;
  translucent_slice.slices.push_back(slice);
  expect_named(translucent_slice, "scene.slices[0]");
  vismo::Scene not_an_enumerator = base;
  not_an_enumerator.options.hit_arithmetic = static_cast<HitArithmetic>(7);
  expect_named(not_an_enumerator, "float32 or float64");
  // An opaque slice is not an error: its pixels keep their colours.
  vismo::Scene opaque_slice = base;
  slice.opacity = 1.0f;
  opaque_slice.slices.push_back(slice);
  EXPECT_NO_THROW(vismo::render_blocks(st.blocks, opaque_slice));
}
