// Small renders of the paper's sphere dataset through the public API, shared
// by the end-to-end tests of every backend and of every Highway target.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "spheres.hpp"
#include "vismo/render.hpp"
#include "vismo/scene.hpp"

namespace vismo_test {

/// The paper's 2-sphere scene (P = 2, K = 1, s = 1) at n = 48 nodes per
/// axis and 240x120 pixels.
struct SphereScene {
  vismo::spheres::Params params;
  std::vector<float> values;
  std::vector<vismo::AnyField> blocks;

  SphereScene() {
    params.n = 48;
    values = vismo::spheres::make_subdomain(params);
    blocks = vismo::spheres::subdomain_views(values, params);
  }

  vismo::Scene scene(const std::string& view, vismo::Backend backend, int threads, int batch_size) const {
    vismo::Scene s = vismo::spheres::surface_scene(params, view, 240, 120);
    s.options.backend = backend;
    s.options.threads = threads;
    s.options.batch_size = batch_size;
    s.options.store_normals = true;
    return s;
  }
};

/// Errors against the analytic spheres that every backend must stay within
/// at this size (h = 1/47). The scalar backend measures, front / oblique /
/// inside view: coverage 0.13% / 0.10% / 0 of hit pixels (silhouettes),
/// depth p99 0.11 / 0.09 / 0.013 h and max 0.34 / 0.36 / 0.014 h, normal
/// p99 0.33 / 0.28 / 0.03 degrees: the bounds leave about 2x.
inline constexpr double kMaxCoverageMismatch = 0.003;
inline constexpr double kMaxDepthP99H = 0.2;
inline constexpr double kMaxDepthMaxH = 0.75;
inline constexpr double kMaxNormalP99Deg = 0.6;

inline void expect_accurate(const vismo::RenderResult& r, const SphereScene& data, const vismo::Scene& scene) {
  const vismo::spheres::Accuracy acc = vismo::spheres::measure_accuracy(r.image, *scene.camera, data.params, scene);
  EXPECT_GT(acc.true_hit_pixels, 1000);
  EXPECT_LE(acc.coverage_mismatch, kMaxCoverageMismatch);
  EXPECT_LE(acc.depth_p99_h, kMaxDepthP99H);
  EXPECT_LE(acc.depth_max_h, kMaxDepthMaxH);
  EXPECT_LE(acc.normal_p99_deg, kMaxNormalP99Deg);
}

/// Pixels, depth and normals of two renders are the same bits.
inline void expect_identical(const vismo::Image& a, const vismo::Image& b) {
  const std::size_t n = a.pixel_count();
  ASSERT_EQ(n, b.pixel_count());
  EXPECT_TRUE(std::equal(a.rgba(), a.rgba() + 4 * n, b.rgba()));
  EXPECT_TRUE(std::equal(a.depth(), a.depth() + n, b.depth()));  // +inf == +inf where nothing was hit
  EXPECT_TRUE(std::equal(a.normals(), a.normals() + 3 * n, b.normals()));
}

}  // namespace vismo_test
