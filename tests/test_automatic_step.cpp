// The automatic volume step (RenderOptions::volume_step =
// kAutomaticVolumeStep) against a converged image: a translucent bump is
// stepped farther than the default and an opaque one closer, each within
// the budget of docs/accuracy.md (2/255, 0.3/255 RMS), where the default
// step misses it on the opaque one; the step is the same however the blocks
// cut the grid, and at most a voxel on disjoint blocks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "decomposition_fixture.hpp"
#include "error_message.hpp"
#include "vismo/render.hpp"

namespace {

constexpr int kNodes = 97;           // the unit cube, 96 cells a side
constexpr double kRadius = 0.3;      // 28.8 voxels: the field is 1 on the sphere

// The distance from the cube's centre over kRadius, cut along x into
// `pieces` blocks that share their face nodes.
struct SphereBlocks {
  std::vector<std::vector<float>> storage;
  std::vector<vismo::FieldSet> sets;
};

SphereBlocks sphere_blocks(int pieces) {
  SphereBlocks out;
  const double h = 1.0 / (kNodes - 1);
  const int cells = (kNodes - 1) / pieces;
  out.storage.reserve(static_cast<std::size_t>(pieces));
  for (int p = 0; p < pieces; ++p) {
    const int first = p * cells, nx = (p + 1 == pieces ? kNodes - 1 - first : cells) + 1;
    std::vector<float> v(static_cast<std::size_t>(nx) * kNodes * kNodes);
    for (int k = 0; k < kNodes; ++k)
      for (int j = 0; j < kNodes; ++j)
        for (int i = 0; i < nx; ++i) {
          const double x = (first + i) * h - 0.5, y = j * h - 0.5, z = k * h - 0.5;
          v[static_cast<std::size_t>(i + nx * (j + kNodes * k))] = static_cast<float>(std::sqrt(x * x + y * y + z * z) / kRadius);
        }
    out.storage.push_back(std::move(v));
    out.sets.push_back({vismo::FieldView<float>(out.storage.back().data(), {nx, kNodes, kNodes}, {first * h, 0, 0},
                                                {h, h, h}, {}, "distance")});
  }
  return out;
}

// A Gaussian bump of extinction around the sphere (world unit: the cube).
vismo::Scene bump_scene(double width, double peak) {
  vismo::Scene scene;
  scene.width = 160;
  scene.height = 120;
  scene.camera = vismo::Camera::perspective({0.5, 0.5, 2.6}, {0.5, 0.5, 0.5}, {0, 1, 0}, 30);
  const vismo::Colormap colors({{0.0, {0.9f, 0.5f, 0.2f}}, {1.0, {0.2f, 0.6f, 1.0f}}});
  scene.volume = vismo::Volume{"", vismo::TransferFunction::gaussian(1.0, width, peak, colors, 0.8, 1.2), false};
  scene.options.volume_integration = vismo::VolumeIntegration::trapezoid;
  scene.options.threads = 2;
  return scene;
}

struct Difference {
  double largest = 0, rms = 0;  // of 255 levels, over the colour channels
};

Difference difference(const vismo::Image& a, const vismo::Image& b) {
  Difference d;
  double sum = 0;
  const std::size_t n = a.pixel_count();
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      const double e = std::fabs(a.rgba()[4 * p + c] - b.rgba()[4 * p + c]);
      d.largest = std::max(d.largest, 255.0 * e);
      sum += e * e;
    }
  d.rms = 255.0 * std::sqrt(sum / (3.0 * static_cast<double>(n)));
  return d;
}

vismo::RenderResult render_at(const SphereBlocks& blocks, vismo::Scene scene, float volume_step) {
  scene.options.volume_step = volume_step;
  return vismo::render_blocks(blocks.sets, scene);
}

TEST(AutomaticVolumeStep, TranslucentBumpStepsFartherWithinTheBudget) {
  const SphereBlocks blocks = sphere_blocks(1);
  const vismo::Scene scene = bump_scene(0.1, 6.0);
  const vismo::RenderResult reference = render_at(blocks, scene, 1.0f / 16);
  const vismo::RenderResult automatic = render_at(blocks, scene, vismo::kAutomaticVolumeStep);
  EXPECT_GT(automatic.stats.step, 1.0f);
  EXPECT_LT(automatic.stats.samples, render_at(blocks, scene, 1.0f).stats.samples);
  const Difference d = difference(automatic.image, reference.image);
  EXPECT_LE(d.largest, 2.0) << "step " << automatic.stats.step;
  EXPECT_LE(d.rms, 0.3) << "step " << automatic.stats.step;
}

TEST(AutomaticVolumeStep, OpaqueBumpStepsCloserWithinTheBudgetTheDefaultMisses) {
  const SphereBlocks blocks = sphere_blocks(1);
  const vismo::Scene scene = bump_scene(0.05, 550.0);
  const vismo::RenderResult reference = render_at(blocks, scene, 1.0f / 16);
  const Difference at_default = difference(render_at(blocks, scene, 1.0f).image, reference.image);
  EXPECT_GT(std::max(at_default.largest / 2.0, at_default.rms / 0.3), 1.0) << "the default step keeps the budget here";
  for (const auto integration : {vismo::VolumeIntegration::trapezoid, vismo::VolumeIntegration::preintegrated}) {
    vismo::Scene s = scene;
    s.options.volume_integration = integration;
    const vismo::RenderResult automatic = render_at(blocks, s, vismo::kAutomaticVolumeStep);
    EXPECT_LT(automatic.stats.step, 1.0f);
    EXPECT_GE(automatic.stats.step, 0.25f);
    const Difference d = difference(automatic.image, reference.image);
    EXPECT_LE(d.largest, 2.0) << "step " << automatic.stats.step;
    EXPECT_LE(d.rms, 0.3) << "step " << automatic.stats.step;
  }
}

TEST(AutomaticVolumeStep, IsTheSameHoweverTheBlocksCutTheGrid) {
  const vismo::Scene scene = bump_scene(0.1, 6.0);
  const float one = render_at(sphere_blocks(1), scene, vismo::kAutomaticVolumeStep).stats.step;
  for (int pieces : {2, 3, 5})
    EXPECT_EQ(render_at(sphere_blocks(pieces), scene, vismo::kAutomaticVolumeStep).stats.step, one) << pieces;
}

// Disjoint blocks march the global lattice, whose seams are closed at
// steps of at most a voxel: there the step stops, where the assembled grid
// steps farther.
TEST(AutomaticVolumeStep, IsAtMostAVoxelOnDisjointBlocks) {
  using vismo::testing::even_cuts;
  vismo::Scene scene = bump_scene(0.4, 1.0);
  scene.camera = vismo::Camera::perspective({1.0, 0.5, 3.2}, {1.0, 0.5, 0.5}, {0, 1, 0}, 40);
  scene.options.volume_step = vismo::kAutomaticVolumeStep;
  for (int ghost : {1, 3}) {
    vismo::testing::BlockShape shape;
    shape.cuts = {even_cuts(97, 3), even_cuts(49, 2), even_cuts(49, 1)};
    for (int a = 0; a < 3; ++a) shape.ghosts.lo[a] = shape.ghosts.hi[a] = ghost;
    const vismo::testing::DecomposedField field({97, 49, 49}, shape);
    const vismo::RenderResult whole = vismo::render_blocks({vismo::FieldSet{field.reference()}}, scene);
    std::vector<vismo::FieldSet> sets;
    for (const vismo::AnyField& b : field.blocks()) sets.push_back({b});
    EXPECT_GT(whole.stats.step, 2.0f) << ghost;
    EXPECT_EQ(vismo::render_blocks(sets, scene).stats.step, 1.0f) << ghost;
  }
}

TEST(AutomaticVolumeStep, IsTheLongestWhereTheFieldIsFlatOrTheVolumeEmpty) {
  SphereBlocks blocks = sphere_blocks(1);
  std::fill(blocks.storage[0].begin(), blocks.storage[0].end(), 1.0f);
  EXPECT_EQ(render_at(blocks, bump_scene(0.1, 6.0), vismo::kAutomaticVolumeStep).stats.step, 8.0f);
  vismo::Scene empty = bump_scene(0.1, 6.0);
  for (auto& stop : empty.volume->transfer.extinction) stop.extinction = 0.0;
  EXPECT_EQ(render_at(sphere_blocks(1), empty, vismo::kAutomaticVolumeStep).stats.step, 8.0f);
}

// The gradient pass runs before the survey that reports non-finite nodes:
// it must pass over them without a floating-point exception (this test
// runs trapped), and the render still fails with the survey's error.
TEST(AutomaticVolumeStep, NonFiniteNodesStillReachTheSurveysError) {
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    SphereBlocks blocks = sphere_blocks(1);
    blocks.storage[0][static_cast<std::size_t>(48 + kNodes * (48 + kNodes * 30))] = bad;
    vismo_test::expect_error_naming([&] { render_at(blocks, bump_scene(0.1, 6.0), vismo::kAutomaticVolumeStep); },
                                    "node (48, 48, 30)");
  }
}

TEST(AutomaticVolumeStep, ScenesWithIsosurfacesKeepTheirStep) {
  vismo::Scene scene = bump_scene(0.1, 6.0);
  vismo::Isosurface inner;
  inner.level = 0.5;
  scene.isosurfaces.push_back(inner);
  scene.options.step = 0.5f;
  EXPECT_EQ(render_at(sphere_blocks(1), scene, vismo::kAutomaticVolumeStep).stats.step, 0.5f);
}

}  // namespace
