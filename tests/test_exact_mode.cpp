// The exact refinement mode: crossings of the trilinear interpolant found
// from its cubic per cell, against fixed stepping and dense sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "spheres.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/kernels/exact_cell.hpp"
#include "vismo/vismo.hpp"

namespace {

// A spherical shell thinner than a voxel: f = ||q - c| - r0| / h sampled at
// the nodes; the level 0.25 keeps only about half a voxel around r0.
struct ThinShell {
  int n = 48;
  double h = 1.0 / (n - 1);
  std::vector<float> values;
  ThinShell() {
    values.resize(static_cast<std::size_t>(n) * n * n);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const double x = i * h - 0.5, y = j * h - 0.5, z = k * h - 0.5;
          values[static_cast<std::size_t>(i + n * (j + n * k))] =
              static_cast<float>(std::fabs(std::sqrt(x * x + y * y + z * z) - 0.37) / h);
        }
  }
  vismo::FieldView<float> view() const { return vismo::FieldView<float>(values.data(), {n, n, n}, {0, 0, 0}, {h, h, h}); }
};

int hit_pixels(const vismo::Image& img) {
  int hits = 0;
  for (std::size_t p = 0; p < img.pixel_count(); ++p) hits += std::isfinite(img.depth()[p]) ? 1 : 0;
  return hits;
}

vismo::Scene shell_scene(vismo::HitRefinement refinement, float step) {
  vismo::Scene scene;
  scene.isosurfaces.push_back({0.25});
  scene.width = 160;
  scene.height = 120;
  scene.camera = vismo::Camera::perspective({0.5, 0.6, 2.3}, {0.5, 0.5, 0.5}, {0, 1, 0}, 30.0);
  scene.options.refinement = refinement;
  scene.options.step = step;
  // The trilinear interpolant's crossings: the hit correction's near-miss
  // checks would look for another surface (the corrected one).
  scene.options.hit_correction = vismo::HitCorrection::none;
  return scene;
}

// 16 spheres R/2 on 64^3 nodes per block, front view at 400x200: spheres
// a few voxels across, whose silhouettes trilinear interpolation shrinks.
// Accuracy against the analytic spheres of stepping and of the exact mode,
// each with and without the hit correction, rendered once for every test.
struct SmallSphereAccuracy {
  vismo::spheres::Accuracy stepped, stepped_uncorrected, exact, exact_uncorrected;
};

const SmallSphereAccuracy& small_sphere_accuracy() {
  static const SmallSphereAccuracy measured = [] {
    const vismo::spheres::Dataset data(vismo::spheres::with_size(64, 2, 0.5));
    const vismo::spheres::Params& p = data.params;
    const std::vector<vismo::AnyField>& blocks = data.blocks;
    vismo::Scene scene = vismo::spheres::surface_scene(p, "front", 400, 200);
    scene.options.store_normals = true;
    const auto accuracy = [&](vismo::HitRefinement refinement, vismo::HitCorrection correction) {
      scene.options.refinement = refinement;
      scene.options.hit_correction = correction;
      return vismo::spheres::measure_accuracy(vismo::render_blocks(blocks, scene).image, *scene.camera, p,
                                              scene);
    };
    using vismo::HitCorrection;
    using vismo::HitRefinement;
    return SmallSphereAccuracy{accuracy(HitRefinement::illinois, HitCorrection::quadratic),
                               accuracy(HitRefinement::illinois, HitCorrection::none),
                               accuracy(HitRefinement::exact, HitCorrection::quadratic),
                               accuracy(HitRefinement::exact, HitCorrection::none)};
  }();
  return measured;
}

}  // namespace

TEST(ExactMode, FindsThinShellThatFixedSteppingMisses) {
  const ThinShell shell;
  const vismo::FieldView<float> f = shell.view();
  const vismo::Image exact = vismo::render(f, shell_scene(vismo::HitRefinement::exact, 1.0f));
  const vismo::Image stepped = vismo::render(f, shell_scene(vismo::HitRefinement::illinois, 1.0f));
  const vismo::Image dense = vismo::render(f, shell_scene(vismo::HitRefinement::illinois, 0.01f));
  const int n_exact = hit_pixels(exact), n_stepped = hit_pixels(stepped), n_dense = hit_pixels(dense);
  // Whatever dense sampling (100 samples per voxel) finds, the exact mode
  // finds; it finds a little more (crossings thinner than 0.01 voxel:
  // measured 23 more pixels of about 4200).
  for (std::size_t p = 0; p < exact.pixel_count(); ++p)
    if (std::isfinite(dense.depth()[p])) {
      EXPECT_TRUE(std::isfinite(exact.depth()[p])) << "pixel " << p;
    }
  EXPECT_LE(n_exact, n_dense + n_dense / 100);
  // Stepping one voxel through a shell about half a voxel thick misses much
  // of it (measured: 3045 of 4244 pixels hit).
  EXPECT_LT(n_stepped, 0.9 * n_exact) << "stepped " << n_stepped << " exact " << n_exact;
  std::printf("thin shell: exact %d, dense %d, stepped %d hit pixels\n", n_exact, n_dense, n_stepped);
  // Where both hit, the exact mode agrees with dense sampling to a small
  // fraction of the dense step (0.01 voxel) .
  int compared = 0;
  double worst = 0;
  for (std::size_t p = 0; p < exact.pixel_count(); ++p) {
    if (!std::isfinite(exact.depth()[p]) || !std::isfinite(dense.depth()[p])) continue;
    const double dd = std::fabs(double(exact.depth()[p]) - dense.depth()[p]) / shell.h;
    if (dd < 0.5) {
      ++compared;
      worst = std::max(worst, dd);
    }
  }
  EXPECT_GT(compared, n_dense * 9 / 10);
  EXPECT_LT(worst, 0.02);
}

TEST(ExactMode, TwoCrossingsWithinOneStepBothFound) {
  // A translucent surface crossed twice within one voxel (the ray grazes
  // the shell's inner level set): the exact mode accumulates both.
  const ThinShell shell;
  vismo::Scene scene = shell_scene(vismo::HitRefinement::exact, 1.0f);
  scene.isosurfaces[0].opacity = 0.5f;
  const vismo::RenderResult r = vismo::render_blocks({vismo::AnyField{shell.view()}}, scene);
  // Every ray through the shell crosses the level at least twice (in and
  // out of the thin layer): at least two hits per hit pixel on average.
  EXPECT_GE(r.stats.hits, 2 * static_cast<std::uint64_t>(hit_pixels(r.image)));
}

TEST(ExactMode, SpheresAtLeastAsAccurateAsStepping) {
  const SmallSphereAccuracy& a = small_sphere_accuracy();
  const vismo::spheres::Accuracy& corrected = a.stepped;
  // Stepping through the same interpolant as the exact mode (no correction).
  const vismo::spheres::Accuracy& stepped = a.stepped_uncorrected;
  const vismo::spheres::Accuracy& exact = a.exact_uncorrected;
  EXPECT_LE(exact.mismatched_pixels, stepped.mismatched_pixels);
  // The remaining error is the interpolant's, not the search's: depth p99
  // no worse than stepping's by more than rounding.
  EXPECT_LE(exact.depth_p99_h, stepped.depth_p99_h * 1.05 + 1e-3);
  // Which is why the default, stepping through the corrected interpolant,
  // beats the exact mode on coverage where spheres span a few voxels.
  std::printf("mismatched pixels: exact %lld, stepped %lld, stepped with the hit correction %lld\n",
              static_cast<long long>(exact.mismatched_pixels), static_cast<long long>(stepped.mismatched_pixels),
              static_cast<long long>(corrected.mismatched_pixels));
  EXPECT_LT(corrected.mismatched_pixels, exact.mismatched_pixels);
}

TEST(ExactMode, HitCorrectionKeepsSmallSilhouettes) {
  // With the hit correction (the default) the exact mode checks the cells
  // where the trilinear interpolant turns away from the level within the
  // correction bound, as stepping checks its grazing samples: the spheres'
  // silhouettes that trilinear interpolation shrinks away come back.
  const SmallSphereAccuracy& a = small_sphere_accuracy();
  const vismo::spheres::Accuracy& stepped = a.stepped;
  const vismo::spheres::Accuracy& exact = a.exact;
  const vismo::spheres::Accuracy& uncorrected = a.exact_uncorrected;
  std::printf(
      "mismatched pixels: exact %lld, exact uncorrected %lld, stepped %lld; depth p99 (h) %.4f, %.4f, %.4f\n",
      static_cast<long long>(exact.mismatched_pixels), static_cast<long long>(uncorrected.mismatched_pixels),
      static_cast<long long>(stepped.mismatched_pixels), exact.depth_p99_h, uncorrected.depth_p99_h,
      stepped.depth_p99_h);
  EXPECT_LT(exact.mismatched_pixels, uncorrected.mismatched_pixels / 4);
  EXPECT_LE(exact.mismatched_pixels, stepped.mismatched_pixels + stepped.mismatched_pixels / 4 + 2);
  EXPECT_LE(exact.depth_p99_h, stepped.depth_p99_h * 1.25 + 1e-3);
}

TEST(ExactMode, ClosestTurnFindsWhereTheInterpolantTurnsAwayFromALevel) {
  // One cell with f = 1 - x - y + 2xy (any z): along x = y = s the
  // interpolant is 1 - 2s + 2s^2, lowest (0.5) at s = 0.5.
  const std::vector<float> v = {1, 0, 0, 1, 1, 0, 0, 1};
  const vismo::detail::GridAccess<float> g = vismo::detail::make_grid_access(vismo::FieldView<float>(v.data(), {2, 2, 2}));
  const auto turn = [&](float s0, float s1, float level, float& t, float& gap) {
    const vismo::detail::CellSpan span = vismo::detail::cell_span(g, {s0, s0, 0.5f}, {1, 1, 0}, 0.0f, s1 - s0);
    return vismo::detail::closest_turn(vismo::detail::cell_cubic(g, span, level), t, gap);
  };
  float t = -1, gap = -1;
  // Through the lowest point: an extremum inside the cell, 0.05 above 0.45.
  ASSERT_TRUE(turn(0.0f, 1.0f, 0.45f, t, gap));
  EXPECT_NEAR(t, 0.5f, 1e-5f);
  EXPECT_NEAR(gap, 0.05f, 1e-6f);
  // From 0.6 on the field rises away from the level from the entry on.
  ASSERT_TRUE(turn(0.6f, 1.0f, 0.45f, t, gap));
  EXPECT_NEAR(t, 0.0f, 1e-6f);
  EXPECT_NEAR(gap, 0.52f - 0.45f, 1e-6f);
  // Crossing the level (0.6 > 0.5) is not a turn away from it.
  EXPECT_FALSE(turn(0.0f, 1.0f, 0.6f, t, gap));
  // Approaching the level without turning (the span ends at s = 0.4).
  EXPECT_FALSE(turn(0.0f, 0.4f, 0.45f, t, gap));
}
