// Adaptive stepping: leaps bounded by the field's largest neighbour
// difference find what fixed stepping finds, with fewer samples.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "spheres.hpp"
#include "vismo/vismo.hpp"

namespace {

struct SphereScene {
  vismo::spheres::Params params;
  std::vector<float> values;
  std::vector<vismo::AnyField> blocks;
  vismo::Scene scene;

  explicit SphereScene(int K, double s) {
    params.n = 96;
    params.K = K;
    params.s = s;
    values = vismo::spheres::make_subdomain(params);
    blocks = vismo::spheres::subdomain_views(values, params);
    scene = vismo::spheres::surface_scene(params, "oblique", 480, 240);
    scene.options.store_normals = true;
    // Samples of the march alone (the correction adds two per hit to both).
    scene.options.hit_correction = vismo::HitCorrection::none;
  }
  vismo::RenderResult render(vismo::Stepping stepping) {
    scene.options.stepping = stepping;
    return vismo::render_blocks(blocks, scene);
  }
};

}  // namespace

TEST(AdaptiveStepping, SameSpheresAsFixedWithFewerSamples) {
  for (int K : {1, 3}) {
    SphereScene s(K, 0.5);
    // Macro cells of 8 leave room for leaps: in cells of 4 (the default)
    // rays enter a few voxels from the surface, and adaptive stepping saves
    // only 11-13% of the samples on this grid.
    s.scene.options.block_size = 8;
    const vismo::RenderResult fixed = s.render(vismo::Stepping::fixed);
    const vismo::RenderResult adaptive = s.render(vismo::Stepping::adaptive);
    const vismo::spheres::Accuracy a_fixed =
        vismo::spheres::measure_accuracy(fixed.image, *s.scene.camera, s.params, s.scene);
    const vismo::spheres::Accuracy a_adaptive =
        vismo::spheres::measure_accuracy(adaptive.image, *s.scene.camera, s.params, s.scene);
    SCOPED_TRACE("K = " + std::to_string(K));
    // Sample positions differ, so a few grazing silhouette rays may flip
    // either way (measured: within 5 pixels of 10^4-10^5 hit pixels).
    EXPECT_LE(a_adaptive.mismatched_pixels, a_fixed.mismatched_pixels + 8);
    EXPECT_NEAR(a_adaptive.depth_p99_h, a_fixed.depth_p99_h, 0.01);
    EXPECT_NEAR(a_adaptive.normal_p99_deg, a_fixed.normal_p99_deg, 0.05);
    EXPECT_EQ(adaptive.stats.pixels, fixed.stats.pixels);
    // Rays entering an active macro cell far from the surface leap to it.
    EXPECT_LT(static_cast<double>(adaptive.stats.samples), 0.8 * static_cast<double>(fixed.stats.samples))
        << "adaptive " << adaptive.stats.samples << " fixed " << fixed.stats.samples;
  }
}

TEST(AdaptiveStepping, LeapsLandOnAPlaneAtItsExactDepth) {
  // f = z on a 40^3 grid, level 27.25: from the block face a ray's first
  // leap reaches the plane; the hit must be where the closed form says.
  const int n = 40;
  std::vector<float> v(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i + n * (j + n * k))] = static_cast<float>(k);
  const vismo::FieldView<float> f(v.data(), {n, n, n});
  vismo::Scene scene;
  scene.isosurfaces.push_back({27.25});
  scene.width = 64;
  scene.height = 64;
  const vismo::Vec3d eye{19.5, 19.5, 90.0};
  scene.camera = vismo::Camera::perspective(eye, {19.5, 19.5, 0.0}, {0, 1, 0}, 20.0);
  for (vismo::Stepping stepping : {vismo::Stepping::fixed, vismo::Stepping::adaptive}) {
    scene.options.stepping = stepping;
    const vismo::RenderResult r = vismo::render_blocks({vismo::AnyField{f}}, scene);
    int hits = 0;
    double worst = 0;
    for (int y = 0; y < scene.height; ++y)
      for (int x = 0; x < scene.width; ++x) {
        const float depth = r.image.depth()[static_cast<std::size_t>(x + scene.width * y)];
        if (!std::isfinite(depth)) continue;
        ++hits;
        const vismo::Ray ray = scene.camera->ray(x + 0.5, y + 0.5, scene.width, scene.height);
        const double t = (27.25 - ray.origin.z) / ray.direction.z;
        worst = std::max(worst, std::fabs(depth - t));
      }
    EXPECT_EQ(hits, scene.width * scene.height);
    EXPECT_LT(worst, 1e-3) << (stepping == vismo::Stepping::adaptive ? "adaptive" : "fixed");
    if (stepping == vismo::Stepping::adaptive) {
      // One sample on the run start, one leap to the plane, refinement.
      EXPECT_LT(r.stats.samples, static_cast<std::uint64_t>(12 * hits));
    }
  }
}
