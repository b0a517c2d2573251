// The automatic volume step (RenderOptions::volume_step =
// kAutomaticVolumeStep) against a converged image: a translucent bump is
// stepped farther than step 1 and an opaque one closer, each within
// the budget of docs/accuracy.md (2/255, 0.3/255 RMS), where step 1
// misses it on the opaque one; on a curved field, shaded, under a
// colormap narrower than the bump or opaque past depth 1 across it, within
// the budget where step 1 keeps it; the step is the same however the
// blocks cut the grid, and at most a voxel on disjoint blocks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "decomposition_fixture.hpp"
#include "error_message.hpp"
#include "vismo/render.hpp"

namespace {

constexpr int kNodes = 97;           // the unit cube, 96 cells a side
constexpr double kRadius = 0.3;      // 28.8 voxels: the field is 1 on the sphere

// A field over the unit cube (f(x, y, z), coordinates from 0 to 1), cut
// along x into `pieces` blocks that share their face nodes.
struct FieldBlocks {
  std::vector<std::vector<float>> storage;
  std::vector<vismo::FieldSet> sets;
};

template <class Field>
FieldBlocks field_blocks(int pieces, Field f) {
  FieldBlocks out;
  const double h = 1.0 / (kNodes - 1);
  const int cells = (kNodes - 1) / pieces;
  out.storage.reserve(static_cast<std::size_t>(pieces));
  for (int p = 0; p < pieces; ++p) {
    const int first = p * cells, nx = (p + 1 == pieces ? kNodes - 1 - first : cells) + 1;
    std::vector<float> v(static_cast<std::size_t>(nx) * kNodes * kNodes);
    for (int k = 0; k < kNodes; ++k)
      for (int j = 0; j < kNodes; ++j)
        for (int i = 0; i < nx; ++i)
          v[static_cast<std::size_t>(i + nx * (j + kNodes * k))] = static_cast<float>(f((first + i) * h, j * h, k * h));
    out.storage.push_back(std::move(v));
    out.sets.push_back({vismo::FieldView<float>(out.storage.back().data(), {nx, kNodes, kNodes}, {first * h, 0, 0},
                                                {h, h, h}, {}, "f")});
  }
  return out;
}

// The distance from the cube's centre over kRadius.
FieldBlocks sphere_blocks(int pieces) {
  return field_blocks(pieces, [](double x, double y, double z) {
    x -= 0.5, y -= 0.5, z -= 0.5;
    return std::sqrt(x * x + y * y + z * z) / kRadius;
  });
}

// Not a distance field: 1 + sin 2 pi x sin 2 pi y sin 2 pi z / 2, whose
// gradient varies from 0 (where two of the sines vanish, the value is 1,
// the bump's peak, along whole lines) to pi per unit, with saddles.
FieldBlocks sine_blocks() {
  return field_blocks(1, [](double x, double y, double z) {
    const double w = 2.0 * 3.14159265358979323846;
    return 1.0 + 0.5 * std::sin(w * x) * std::sin(w * y) * std::sin(w * z);
  });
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

vismo::RenderResult render_at(const FieldBlocks& blocks, vismo::Scene scene, float volume_step) {
  scene.options.volume_step = volume_step;
  return vismo::render_blocks(blocks.sets, scene);
}

TEST(AutomaticVolumeStep, TranslucentBumpStepsFartherWithinTheBudget) {
  const FieldBlocks blocks = sphere_blocks(1);
  const vismo::Scene scene = bump_scene(0.1, 6.0);
  const vismo::RenderResult reference = render_at(blocks, scene, 1.0f / 16);
  const vismo::RenderResult automatic = render_at(blocks, scene, vismo::kAutomaticVolumeStep);
  EXPECT_GT(automatic.stats.step, 1.0f);
  EXPECT_LT(automatic.stats.samples, render_at(blocks, scene, 1.0f).stats.samples);
  const Difference d = difference(automatic.image, reference.image);
  EXPECT_LE(d.largest, 2.0) << "step " << automatic.stats.step;
  EXPECT_LE(d.rms, 0.3) << "step " << automatic.stats.step;
}

// Scenes that leave volume_step alone get the automatic step, the same
// image as asking for it.
TEST(AutomaticVolumeStep, IsTheDefaultStep) {
  const FieldBlocks blocks = sphere_blocks(1);
  const vismo::Scene scene = bump_scene(0.1, 6.0);
  const vismo::RenderResult by_default = vismo::render_blocks(blocks.sets, scene);
  const vismo::RenderResult automatic = render_at(blocks, scene, vismo::kAutomaticVolumeStep);
  EXPECT_GT(by_default.stats.step, 1.0f);
  EXPECT_EQ(by_default.stats.step, automatic.stats.step);
  const std::size_t bytes = 4 * automatic.image.pixel_count() * sizeof(float);
  EXPECT_EQ(std::memcmp(by_default.image.rgba(), automatic.image.rgba(), bytes), 0);
}

TEST(AutomaticVolumeStep, OpaqueBumpStepsCloserWithinTheBudgetStepOneMisses) {
  const FieldBlocks blocks = sphere_blocks(1);
  const vismo::Scene scene = bump_scene(0.05, 550.0);
  const vismo::RenderResult reference = render_at(blocks, scene, 1.0f / 16);
  const Difference at_step_one = difference(render_at(blocks, scene, 1.0f).image, reference.image);
  EXPECT_GT(std::max(at_step_one.largest / 2.0, at_step_one.rms / 0.3), 1.0) << "step 1 keeps the budget here";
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

// The rule was fitted on distance fields, whose gradient is the same
// everywhere. Unshaded, a bump over a field whose gradient varies and
// vanishes where it takes the bump's peak value keeps within the budget
// too, translucent, narrow or opaque, with either integration.
TEST(AutomaticVolumeStep, KeepsTheBudgetUnshadedOnAFieldThatIsNotADistance) {
  const FieldBlocks blocks = sine_blocks();
  struct Bump {
    double width, peak;
  };
  for (const Bump bump : {Bump{0.1, 6.0}, Bump{0.02, 6.0}, Bump{0.02, 550.0}}) {
    vismo::Scene scene = bump_scene(bump.width, bump.peak);
    const vismo::RenderResult reference = render_at(blocks, scene, 1.0f / 16);
    for (const auto integration : {vismo::VolumeIntegration::trapezoid, vismo::VolumeIntegration::preintegrated}) {
      scene.options.volume_integration = integration;
      const vismo::RenderResult automatic = render_at(blocks, scene, vismo::kAutomaticVolumeStep);
      const Difference d = difference(automatic.image, reference.image);
      const std::string what = "width " + std::to_string(bump.width) + ", peak " + std::to_string(bump.peak) +
                               ", integration " + std::to_string(static_cast<int>(integration)) + ", step " +
                               std::to_string(automatic.stats.step);
      EXPECT_LE(d.largest, 2.0) << what;
      EXPECT_LE(d.rms, 0.3) << what;
    }
  }
}

// Where step 1 keeps within the budget on that field, the
// automatic step keeps within it too, with either integration (the
// extinction term alone misses each of these by more than step 1 does:
// 2.52/255 shaded at step 1.96, 7.36/255 under the narrow colormap at
// 3.38, RMS 0.318/255 past depth 1 at 3.38).
void expect_within_the_budget_where_step_one_keeps_it(const FieldBlocks& blocks, vismo::Scene scene) {
  const vismo::RenderResult reference = render_at(blocks, scene, 1.0f / 16);
  const Difference at_step_one = difference(render_at(blocks, scene, 1.0f).image, reference.image);
  ASSERT_LE(at_step_one.largest, 2.0);
  ASSERT_LE(at_step_one.rms, 0.3);
  for (const auto integration : {vismo::VolumeIntegration::trapezoid, vismo::VolumeIntegration::preintegrated}) {
    scene.options.volume_integration = integration;
    const vismo::RenderResult automatic = render_at(blocks, scene, vismo::kAutomaticVolumeStep);
    const Difference d = difference(automatic.image, reference.image);
    const std::string what =
        "integration " + std::to_string(static_cast<int>(integration)) + ", step " + std::to_string(automatic.stats.step);
    EXPECT_LE(d.largest, 2.0) << what;
    EXPECT_LE(d.rms, 0.3) << what;
  }
}

// The shade follows the normal, which on this field turns faster than the
// extinction changes: the normals' turn shortens the step below 1.
TEST(AutomaticVolumeStep, KeepsTheBudgetShadedOnACurvedField) {
  vismo::Scene shaded = bump_scene(0.1, 6.0);
  shaded.volume->shading = true;
  expect_within_the_budget_where_step_one_keeps_it(sine_blocks(), shaded);
}

// Colours over 0.8 .. 1.2, one standard deviation of the bump: the colour
// changes over a smaller range of values than the extinction, and where the
// ray ends inside the bump its colour is that of the samples there.
TEST(AutomaticVolumeStep, KeepsTheBudgetUnderAColormapNarrowerThanTheBump) {
  expect_within_the_budget_where_step_one_keeps_it(sine_blocks(), bump_scene(0.4, 60.0));
}

// Colours across the bump's +-4 widths, optical depth 12 across its span:
// the step's own optical depth bounds the step, not the span's.
TEST(AutomaticVolumeStep, KeepsTheBudgetWithAnOpticalDepthPastOne) {
  vismo::Scene scene = bump_scene(0.4, 60.0);
  scene.volume->transfer.range_lo = 1.0 - 4 * 0.4;
  scene.volume->transfer.range_hi = 1.0 + 4 * 0.4;
  expect_within_the_budget_where_step_one_keeps_it(sine_blocks(), scene);
}

// Shaded or opaque, where step 1 misses the budget on that field the
// automatic step is no farther from the converged image than step 1.
TEST(AutomaticVolumeStep, IsNoWorseThanStepOneWhereStepOneMisses) {
  const FieldBlocks blocks = sine_blocks();
  vismo::Scene shaded = bump_scene(0.4, 60.0);
  shaded.volume->shading = true;
  for (const vismo::Scene& scene : {shaded, bump_scene(0.05, 550.0)}) {
    const vismo::RenderResult reference = render_at(blocks, scene, 1.0f / 16);
    const Difference at_step_one = difference(render_at(blocks, scene, 1.0f).image, reference.image);
    const vismo::RenderResult automatic = render_at(blocks, scene, vismo::kAutomaticVolumeStep);
    const Difference d = difference(automatic.image, reference.image);
    EXPECT_GT(at_step_one.largest, 2.0);
    EXPECT_LE(d.largest, at_step_one.largest) << "step " << automatic.stats.step;
    EXPECT_LE(d.rms, at_step_one.rms) << "step " << automatic.stats.step;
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
  FieldBlocks blocks = sphere_blocks(1);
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
    FieldBlocks blocks = sphere_blocks(1);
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
