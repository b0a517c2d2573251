// Volume rendering and mixed scenes against exact answers: closed-form
// transmittance for any step, convergence as the step shrinks, translucent
// surfaces in front of opaque ones, no seams across blocks, every backend
// against the scalar one, and errors that name the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "vismo/detail/block_table.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "volume_cells.hpp"
#include "vismo/render.hpp"

namespace {

using vismo::Vec3d;

// Fields sampled from functions on n^3 nodes over the unit cube, cut along
// x into `pieces` blocks that share their face nodes.
struct Blocks {
  std::vector<std::vector<float>> storage;
  std::vector<vismo::FieldSet> sets;
};

struct NamedFunction {
  std::string name;
  std::function<float(Vec3d)> f;
};

Blocks make_blocks(int n, int pieces, const std::vector<NamedFunction>& fields) {
  Blocks out;
  const double h = 1.0 / (n - 1);
  const int cells = (n - 1) / pieces;
  out.storage.reserve(static_cast<std::size_t>(pieces) * fields.size());
  for (int p = 0; p < pieces; ++p) {
    const int nx = cells + 1;
    vismo::FieldSet set;
    for (const NamedFunction& field : fields) {
      std::vector<float> v(static_cast<std::size_t>(nx) * n * n);
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < nx; ++i)
            v[static_cast<std::size_t>(i + nx * (j + n * k))] = field.f({(p * cells + i) * h, j * h, k * h});
      out.storage.push_back(std::move(v));
      set.push_back(vismo::FieldView<float>(out.storage.back().data(), {nx, n, n}, {p * cells * h, 0, 0},
                                            {h, h, h}, {}, field.name));
    }
    out.sets.push_back(std::move(set));
  }
  return out;
}

vismo::Colormap constant_colormap(vismo::Color c) { return vismo::Colormap({{0.0, c}, {1.0, c}}); }

vismo::TransferFunction constant_extinction(double lo, double hi, double sigma, vismo::Color color) {
  vismo::TransferFunction tf;
  tf.colormap = constant_colormap(color);
  tf.extinction = {{lo, sigma}, {hi, sigma}};
  return tf;
}

vismo::Scene volume_scene(vismo::TransferFunction tf, vismo::Backend backend) {
  vismo::Scene scene;
  scene.width = 24;
  scene.height = 14;
  scene.camera = vismo::Camera::perspective({1.7, 1.3, 2.4}, {0.5, 0.5, 0.5}, {0, 1, 0}, 40);
  scene.volume = vismo::Volume{"", std::move(tf), false};
  scene.options.backend = backend;
  scene.options.opaque_threshold = 1.0f;  // no early termination: every pixel is exact
  scene.options.threads = 1;
  return scene;
}

// World length of pixel p's ray inside the unit cube, or inside the slab
// z in [z0, z1] of it.
double length_inside(const vismo::Scene& scene, int x, int y, double z0 = 0.0, double z1 = 1.0) {
  const vismo::Ray ray = scene.camera->ray(x + 0.5, y + 0.5, scene.width, scene.height);
  double t0, t1;
  if (!vismo::detail::intersect_box(ray, vismo::Box3{{0, 0, z0}, {1, 1, z1}}, t0, t1)) return 0.0;
  return t1 - t0;
}

const float kSigma = 3.0f;
const vismo::Color kColor{0.9f, 0.5f, 0.2f};

const vismo::VolumeIntegration kIntegrations[] = {vismo::VolumeIntegration::trapezoid,
                                                  vismo::VolumeIntegration::preintegrated};

std::string integration_name(vismo::VolumeIntegration v) {
  return v == vismo::VolumeIntegration::preintegrated ? " preintegrated" : " trapezoid";
}

TEST(VolumeExact, ConstantFieldGivesClosedFormTransmittanceForAnyStep) {
  for (vismo::Backend backend : vismo::available_backends())
    for (int pieces : {1, 2, 4})
      for (float step : {0.3f, 0.77f, 1.0f, 2.5f, 7.9f})
        for (bool jitter : {false, true})
          for (double unit : {1.0, 0.25})
            for (vismo::VolumeIntegration integration : kIntegrations) {
            SCOPED_TRACE(std::string(vismo::backend_name(backend)) + " pieces " + std::to_string(pieces) +
                         " step " + std::to_string(step) + (jitter ? " jitter" : "") + " unit " +
                         std::to_string(unit) + integration_name(integration));
            const Blocks blocks = make_blocks(33, pieces, {{"c", [](Vec3d) { return 0.5f; }}});
            vismo::TransferFunction tf = constant_extinction(0.0, 1.0, kSigma, kColor);
            tf.unit_distance = unit;
            vismo::Scene scene = volume_scene(tf, backend);
            scene.options.step = scene.options.volume_step = step;
            scene.options.jitter = jitter;
            scene.options.volume_integration = integration;
            scene.options.block_size = 4;
            const vismo::Image image = vismo::render_local(blocks.sets, scene).image;
            int covered = 0;
            for (int y = 0; y < scene.height; ++y)
              for (int x = 0; x < scene.width; ++x) {
                const double expected = 1.0 - std::exp(-kSigma * length_inside(scene, x, y) / unit);
                const float* px = image.rgba() + 4 * (static_cast<std::size_t>(y) * scene.width + x);
                ASSERT_NEAR(px[3], expected, 5e-5) << "pixel " << x << "," << y;
                EXPECT_NEAR(px[0], expected * kColor.r, 5e-5);
                EXPECT_NEAR(px[2], expected * kColor.b, 5e-5);
                covered += expected > 0.1 ? 1 : 0;
              }
            EXPECT_GT(covered, scene.width * scene.height / 4);
          }
}

// A slab of the unit cube's kNodes^3 nodes where the field is 0.5 on the
// nodes of z in [8h, 24h] and 5 elsewhere: under extinction kSigma for
// values up to 1 it is visible over z in [z0, z1] = [8h - h/9, 24h + h/9]
// (the interpolant crosses 1 a ninth of a cell outside the slab's nodes),
// and cells holding only 5 are skipped.
struct Slab {
  static constexpr int kNodes = 33;
  double h = 1.0 / (kNodes - 1);
  float operator()(Vec3d p) const {
    const long k = std::lround(p.z / h);
    return k >= 8 && k <= 24 ? 0.5f : 5.0f;
  }
  double z0() const { return 8 * h - h / 9; }
  double z1() const { return 24 * h + h / 9; }
};

// Eyes inside the block, where the ray queue bins the active cell holding
// the eye and, of the others, those a ray can enter from an empty
// neighbour on the eye's side: in a constant visible field (every cell
// active; the eye's cell alone starts the rays) and in front of the slab
// below from its empty side (its face towards the eye starts them), at
// cell centres, on macro-cell faces and edges, looking towards and away,
// one block and two. Each pixel is the closed form along its ray from the
// eye (a cell left out of the queue would leave rays unqueued or starting
// late: too little opacity).
TEST(VolumeExact, EyesInsideTheBlockSeeTheClosedForm) {
  const Slab slab;
  const int n = Slab::kNodes;
  const double z0 = slab.z0(), z1 = slab.z1();
  const Vec3d inside_eyes[] = {{0.5, 0.5, 0.5}, {0.31, 0.62, 0.71}, {0.5, 0.25, 0.75}, {0.125, 0.375, 0.5}};
  const Vec3d empty_side_eyes[] = {{0.4, 0.55, 0.1}, {0.5, 0.5, 0.125}, {0.62, 0.3, 0.9}};
  const Vec3d looks[] = {{0.9, 0.2, 0.4}, {0.1, 0.8, 0.95}, {0.5, 0.5, 0.0}};
  int seen[2] = {0, 0};  // pixels of each field whose closed form is not near 0
  for (int pieces : {1, 2}) {
    const Blocks constant = make_blocks(n, pieces, {{"c", [](Vec3d) { return 0.5f; }}});
    const Blocks slabs = make_blocks(n, pieces, {{"slab", slab}});
    for (int field = 0; field < 2; ++field)
      for (const Vec3d& eye : field == 0 ? std::vector<Vec3d>(std::begin(inside_eyes), std::end(inside_eyes))
                                         : std::vector<Vec3d>(std::begin(empty_side_eyes), std::end(empty_side_eyes)))
        for (const Vec3d& look : looks) {
          SCOPED_TRACE((field == 0 ? "constant field, eye " : "slab, eye ") + std::to_string(eye.x) + "," +
                       std::to_string(eye.y) + "," + std::to_string(eye.z) + " towards " + std::to_string(look.x) +
                       "," + std::to_string(look.y) + "," + std::to_string(look.z) + ", pieces " +
                       std::to_string(pieces));
          vismo::Scene scene = volume_scene(constant_extinction(0.0, 1.0, kSigma, kColor), vismo::Backend::automatic);
          scene.camera = vismo::Camera::perspective(eye, look, {0, 1, 0}, 70);
          scene.options.block_size = 4;
          const float step = field == 0 ? 1.0f : 0.125f;
          scene.options.step = scene.options.volume_step = step;
          const vismo::RenderResult r = vismo::render_local(field == 0 ? constant.sets : slabs.sets, scene);
          double worst = 0.0;
          for (int y = 0; y < scene.height; ++y)
            for (int x = 0; x < scene.width; ++x) {
              const double length = field == 0 ? length_inside(scene, x, y) : length_inside(scene, x, y, z0, z1);
              const double expected = 1.0 - std::exp(-kSigma * length);
              const double alpha = r.image.rgba()[4 * (static_cast<std::size_t>(y) * scene.width + x) + 3];
              worst = std::max(worst, std::fabs(alpha - expected));
              seen[field] += expected > 0.05 ? 1 : 0;
            }
          // The constant field is exact; the slab's faces, where the
          // extinction jumps, are first order in the step (as above).
          EXPECT_LT(worst, field == 0 ? 5e-5 : 0.045 * step);
        }
  }
  // Most of the constant field's pixels, and a good share of the slab's
  // (some views look away from it), are seen.
  EXPECT_GT(seen[0], 2 * 4 * 3 * 24 * 14 * 9 / 10);
  EXPECT_GT(seen[1], 2 * 3 * 3 * 24 * 14 / 4);
}

// The slab's error against the closed form shrinks with the step.
TEST(VolumeExact, SlabConvergesToClosedFormAsTheStepShrinks) {
  const Slab slab;
  const int n = Slab::kNodes;
  const Blocks blocks = make_blocks(n, 2, {{"slab", slab}});
  const double z0 = slab.z0(), z1 = slab.z1();
  for (vismo::Backend backend : vismo::available_backends()) {
    SCOPED_TRACE(vismo::backend_name(backend));
    double previous = 1.0;
    for (float step : {2.0f, 1.0f, 0.5f, 0.25f, 0.125f}) {
      vismo::Scene scene = volume_scene(constant_extinction(0.0, 1.0, kSigma, kColor), backend);
      scene.options.step = scene.options.volume_step = step;
      const vismo::RenderResult r = vismo::render_local(blocks.sets, scene);
      double worst = 0.0;
      for (int y = 0; y < scene.height; ++y)
        for (int x = 0; x < scene.width; ++x) {
          const double expected = 1.0 - std::exp(-kSigma * length_inside(scene, x, y, z0, z1));
          worst = std::max(worst, std::fabs(r.image.rgba()[4 * (static_cast<std::size_t>(y) * scene.width + x) + 3] -
                                            expected));
        }
      // First order (the extinction jumps at the slab's faces): halving the
      // step about halves the error.
      if (step < 2.0f) {
        EXPECT_LT(worst, previous * 0.6) << "step " << step;
      }
      EXPECT_LT(worst, 0.045 * step) << "step " << step;
      previous = worst;
    }
  }
}

// A linear field f = z under a sharp transfer function (extinction 0 up
// to 0.49, kSigma from 0.51, a ramp between): along every ray the field is
// exactly linear, so pre-integration is exact at any step but for the
// table's resolution, while the trapezoidal rule misses where the ramp
// lies between two samples (first order in the step).
TEST(VolumeExact, PreintegratedSharpTransferFunctionOfALinearFieldIsExactAtAnyStep) {
  const Blocks blocks = make_blocks(33, 2, {{"z", [](Vec3d p) { return static_cast<float>(p.z); }}});
  vismo::TransferFunction tf = constant_extinction(0.0, 1.0, kSigma, kColor);
  tf.extinction = {{0.0, 0.0}, {0.49, 0.0}, {0.51, kSigma}, {1.0, kSigma}};
  const auto sigma_at = [](double v) { return v <= 0.49 ? 0.0 : v >= 0.51 ? kSigma : kSigma * (v - 0.49) / 0.02; };
  for (vismo::Backend backend : vismo::available_backends()) {
    SCOPED_TRACE(vismo::backend_name(backend));
    for (float step : {7.9f, 4.0f, 2.0f, 1.0f, 0.5f}) {
      double worst[2] = {};
      for (int k = 0; k < 2; ++k) {
        vismo::Scene scene = volume_scene(tf, backend);
        scene.options.step = scene.options.volume_step = step;
        scene.options.volume_integration = kIntegrations[k];
        const vismo::RenderResult r = vismo::render_local(blocks.sets, scene);
        for (int y = 0; y < scene.height; ++y)
          for (int x = 0; x < scene.width; ++x) {
            const vismo::Ray ray = scene.camera->ray(x + 0.5, y + 0.5, scene.width, scene.height);
            double t0 = 0.0, t1 = 0.0, tau = 0.0;
            if (vismo::detail::intersect_box(ray, vismo::Box3{{0, 0, 0}, {1, 1, 1}}, t0, t1)) {
              const int pieces = 20000;  // the midpoint rule in double, far below the bounds
              for (int m = 0; m < pieces; ++m)
                tau += sigma_at(ray.origin.z + (t0 + (t1 - t0) * (m + 0.5) / pieces) * ray.direction.z) *
                       (t1 - t0) / pieces;
            }
            const float* px = r.image.rgba() + 4 * (static_cast<std::size_t>(y) * scene.width + x);
            worst[k] = std::max({worst[k], std::fabs(px[3] - (1.0 - std::exp(-tau))),
                                 std::fabs(px[0] - (1.0 - std::exp(-tau)) * kColor.r)});
          }
      }
      EXPECT_LT(worst[1], 1e-3) << "step " << step;
      if (step >= 2.0f) {
        EXPECT_GT(worst[0], 10.0 * worst[1]) << "step " << step;
      }
    }
  }
}

// Two spheres on the view axis, each the level set of its own field: a
// translucent one (opacity 0.4) in front of an opaque one. The centre ray
// meets the front sphere twice and the back one once, every normal along
// the headlight, so the pixel is exactly
// a c1 + (1 - a) a c1 + (1 - a)^2 c2.
TEST(MixedScene, TranslucentSphereInFrontOfOpaqueBlendsAsTheClosedFormSays) {
  const Vec3d front{0.5, 0.5, 0.7}, back{0.5, 0.5, 0.3};
  const auto distance_to = [](Vec3d c) {
    return [c](Vec3d p) { return static_cast<float>(vismo::length(p - c)); };
  };
  const Blocks blocks = make_blocks(65, 2, {{"front", distance_to(front)}, {"back", distance_to(back)}});
  const float a = 0.4f;
  const vismo::Color c1{0.2f, 0.6f, 1.0f}, c2{1.0f, 0.8f, 0.3f};
  for (vismo::Backend backend : vismo::available_backends()) {
    SCOPED_TRACE(vismo::backend_name(backend));
    vismo::Scene scene;
    scene.width = 33;
    scene.height = 33;
    scene.camera = vismo::Camera::perspective({0.5, 0.5, 3.0}, {0.5, 0.5, 0.5}, {0, 1, 0}, 20);
    scene.isosurfaces = {vismo::Isosurface{0.15, c1, a, std::nullopt, "front"},
                         vismo::Isosurface{0.15, c2, 1.0f, std::nullopt, "back"}};
    scene.options.backend = backend;
    scene.options.step = 0.5f;
    const vismo::RenderResult r = vismo::render_local(blocks.sets, scene);
    const float* px = r.image.rgba() + 4 * (16 * 33 + 16);
    const double keep = 1.0 - a;
    EXPECT_NEAR(px[3], 1.0, 1e-6);
    EXPECT_NEAR(px[0], a * c1.r + keep * a * c1.r + keep * keep * c2.r, 2e-3);
    EXPECT_NEAR(px[1], a * c1.g + keep * a * c1.g + keep * keep * c2.g, 2e-3);
    EXPECT_NEAR(px[2], a * c1.b + keep * a * c1.b + keep * keep * c2.b, 2e-3);
    EXPECT_NEAR(r.image.depth()[16 * 33 + 16], 3.0 - 0.85, 1e-3);  // the front sphere's near side
  }
}

// A sphere field f = |p - c| / 0.4 with a Gaussian extinction bump around
// 1, a translucent isosurface inside it and a translucent slice.
vismo::Scene mixed_scene(vismo::Backend backend) {
  vismo::Scene scene;
  scene.width = 48;
  scene.height = 32;
  scene.camera = vismo::Camera::perspective({1.6, 1.2, 2.3}, {0.5, 0.5, 0.5}, {0, 1, 0}, 35);
  scene.volume = vismo::Volume{
      "", vismo::TransferFunction::gaussian(1.0, 0.1, 20.0, vismo::Colormap({{0.0, {0.1f, 0.0f, 0.4f}}, {0.5, {0.1f, 0.7f, 0.5f}}, {1.0, {1.0f, 0.9f, 0.1f}}}), 0.5, 1.5), true};
  scene.isosurfaces = {vismo::Isosurface{0.6, {1.0f, 0.8f, 0.3f}, 0.5f}};
  vismo::Slice slice;
  slice.plane = {{0.37, 0.5, 0.5}, {1, 0.2, 0}};
  slice.opacity = 0.3f;
  slice.range = vismo::ValueRange{0.0, 2.0};
  scene.slices = {slice};
  scene.options.backend = backend;
  scene.options.threads = 1;
  return scene;
}

float sphere_field(Vec3d p) { return static_cast<float>(vismo::length(p - Vec3d{0.5, 0.5, 0.5}) / 0.4); }

float max_difference(const vismo::Image& a, const vismo::Image& b) {
  float worst = 0.0f;
  for (std::size_t k = 0; k < 4 * a.pixel_count(); ++k) worst = std::max(worst, std::fabs(a.rgba()[k] - b.rgba()[k]));
  return worst;
}

TEST(MixedScene, SameImageForOneTwoFourAndEightBlocks) {
  for (vismo::Backend backend : vismo::available_backends())
    for (bool jitter : {false, true})
      for (vismo::VolumeIntegration integration : kIntegrations) {
      SCOPED_TRACE(std::string(vismo::backend_name(backend)) + (jitter ? " jitter" : "") + integration_name(integration));
      vismo::Scene scene = mixed_scene(backend);
      scene.options.jitter = jitter;
      scene.options.volume_integration = integration;
      const Blocks one = make_blocks(65, 1, {{"f", sphere_field}});
      const vismo::RenderResult reference = vismo::render_blocks(one.sets, scene);
      EXPECT_GT(reference.stats.hits, 100u);
      for (int pieces : {2, 4, 8}) {
        const Blocks split = make_blocks(65, pieces, {{"f", sphere_field}});
        EXPECT_LE(max_difference(vismo::render_blocks(split.sets, scene).image, reference.image), 1.0f / 255)
            << pieces << " blocks";
      }
    }
}

// The mixed scene (a shaded volume, a translucent isosurface and slice)
// and its volume alone, with each integration of the volume.
TEST(MixedScene, EveryBackendAgreesWithScalarAtEveryBatchSize) {
  const Blocks blocks = make_blocks(65, 2, {{"f", sphere_field}});
  for (bool volume_alone : {false, true})
    for (vismo::VolumeIntegration integration : kIntegrations) {
      vismo::Scene scene = mixed_scene(vismo::Backend::scalar);
      if (volume_alone) {
        scene.isosurfaces.clear();
        scene.slices.clear();
        scene.options.volume_step = 2.5f;
      }
      scene.options.volume_integration = integration;
      scene.options.batch_size = 1;
      const vismo::Image reference = vismo::render_blocks(blocks.sets, scene).image;
      for (vismo::Backend backend : vismo::available_backends())
        for (int batch : {1, 3, 16, 255, 256, 257}) {
          SCOPED_TRACE(std::string(vismo::backend_name(backend)) + " N " + std::to_string(batch) +
                       (volume_alone ? " volume alone" : " mixed") + integration_name(integration));
          scene.options.backend = backend;
          scene.options.batch_size = batch;
          EXPECT_LE(max_difference(vismo::render_blocks(blocks.sets, scene).image, reference), 1e-3f);
        }
    }
}

// Rays that graze a translucent isosurface of a mixed scene, entering and
// leaving it within one step: a row of pixels across the silhouette of a
// sphere of 19 voxels (f = |p - c| / 0.3, level 1, opacity 0.5) behind which
// nothing is drawn, the volume's bump (around 0.5) far inside it. Every
// pixel whose ray passes the true sphere by more than 3e-5 (a fiftieth of
// a voxel) shows what the analytic sphere gives: no layer outside it, the
// entry and the exit inside (alpha 0.75). The trilinear interpolant
// shrinks the sphere by about 1e-4 (its second-order error): the rays
// between lose both crossings unless the step checks grazing rays against
// the corrected interpolant, as the isosurface step does.
TEST(MixedScene, GrazingRaysOfATranslucentIsosurfaceMeetItAsTheAnalyticSphere) {
  const double h = 1.0 / 64, r = 0.3;
  const Vec3d c{0.5 + 0.37 * h, 0.5 + 0.41 * h, 0.5 + 0.45 * h};  // off the nodes, where the interpolant is exact
  const Blocks blocks = make_blocks(65, 2, {{"f", [&](Vec3d p) { return static_cast<float>(vismo::length(p - c) / r); }}});
  vismo::Scene scene;
  scene.width = 96;
  scene.height = 2;
  const Vec3d edge{c.x + r, c.y, c.z};
  // 1.5e-3 world across the row, seen from 2.5 away.
  const double fov = 2.0 * std::atan(0.75e-3 / 2.5 * scene.height / scene.width) * 180.0 / M_PI;
  scene.camera = vismo::Camera::perspective(edge + Vec3d{0, 0, 2.5}, edge, {0, 1, 0}, fov);
  scene.volume = vismo::Volume{"", vismo::TransferFunction::gaussian(0.5, 0.05, 20.0, constant_colormap(kColor), 0.3, 0.7),
                               false};
  scene.isosurfaces = {vismo::Isosurface{1.0, {1.0f, 0.8f, 0.3f}, 0.5f}};
  scene.options.threads = 1;
  for (vismo::Backend backend : vismo::available_backends())
    for (float step : {1.0f, 0.25f}) {
      SCOPED_TRACE(std::string(vismo::backend_name(backend)) + " step " + std::to_string(step));
      scene.options.backend = backend;
      scene.options.step = step;
      const vismo::Image image = vismo::render_local(blocks.sets, scene).image;
      int inside = 0, outside = 0, wrong = 0;
      for (int x = 0; x < scene.width; ++x) {
        const vismo::Ray ray = scene.camera->ray(x + 0.5, 1.0, scene.width, scene.height);
        const Vec3d d = vismo::normalize(ray.direction), q = c - ray.origin;
        const double passes = vismo::length(q - d * vismo::dot(q, d));  // the ray's distance from c
        if (std::fabs(passes - r) < 3e-5) continue;
        const bool hits = passes < r;
        (hits ? inside : outside) += 1;
        const float alpha = image.rgba()[4 * static_cast<std::size_t>(x) + 3];
        if (std::fabs(alpha - (hits ? 0.75f : 0.0f)) > 1e-5f) {
          ++wrong;
          ADD_FAILURE() << "pixel " << x << " passes " << (passes - r) << " from the sphere: alpha " << alpha;
        }
      }
      EXPECT_GT(inside, 20);
      EXPECT_GT(outside, 20);
      EXPECT_EQ(wrong, 0);
    }
}

// VolumeIntegration::automatic pre-integrates a volume without
// isosurfaces and takes the trapezoidal rule where an isosurface sets the
// step: bit for bit the image of the integration it stands for.
TEST(MixedScene, AutomaticIntegrationPreintegratesVolumesWithoutIsosurfaces) {
  const Blocks blocks = make_blocks(65, 2, {{"f", sphere_field}});
  for (bool volume_alone : {true, false}) {
    SCOPED_TRACE(volume_alone ? "volume alone" : "mixed");
    vismo::Scene scene = mixed_scene(vismo::available_backends().front());
    if (volume_alone) scene.isosurfaces.clear();
    const auto render = [&](vismo::VolumeIntegration v) {
      scene.options.volume_integration = v;
      return vismo::render_blocks(blocks.sets, scene).image;
    };
    const vismo::Image automatic = render(vismo::VolumeIntegration::automatic);
    const vismo::Image meant = render(volume_alone ? vismo::VolumeIntegration::preintegrated
                                                   : vismo::VolumeIntegration::trapezoid);
    const vismo::Image other = render(volume_alone ? vismo::VolumeIntegration::trapezoid
                                                   : vismo::VolumeIntegration::preintegrated);
    const std::size_t bytes = 4 * automatic.pixel_count() * sizeof(float);
    EXPECT_EQ(std::memcmp(automatic.rgba(), meant.rgba(), bytes), 0);
    EXPECT_NE(std::memcmp(automatic.rgba(), other.rgba(), bytes), 0);
  }
}

// Renders `scene` with fixed, then adaptive stepping, and expects the same
// image bit for bit (colour and depth); returns both renders' sample counts.
struct SampleCounts {
  std::uint64_t fixed = 0, adaptive = 0;
};
SampleCounts expect_adaptive_keeps_the_image(const Blocks& blocks, vismo::Scene scene) {
  scene.options.stepping = vismo::Stepping::fixed;
  const vismo::RenderResult fixed = vismo::render_blocks(blocks.sets, scene);
  scene.options.stepping = vismo::Stepping::adaptive;
  const vismo::RenderResult adaptive = vismo::render_blocks(blocks.sets, scene);
  const std::size_t pixels = fixed.image.pixel_count();
  EXPECT_EQ(std::memcmp(fixed.image.rgba(), adaptive.image.rgba(), 4 * pixels * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(fixed.image.depth(), adaptive.image.depth(), pixels * sizeof(float)), 0);
  EXPECT_GT(fixed.stats.hits, 100u);
  return {fixed.stats.samples, adaptive.stats.samples};
}

// A scene with a volume whose step is below two of its isosurfaces' steps
// keeps fixed steps under adaptive stepping (leaps over the volume's values
// of no extinction alone do not pay): the same image and the same samples.
TEST(MixedScene, AdaptiveSteppingWithAVolumeKeepsFixedSteps) {
  const Blocks blocks = make_blocks(65, 2, {{"f", sphere_field}});
  for (vismo::Backend backend : vismo::available_backends())
    for (bool jitter : {false, true}) {
      SCOPED_TRACE(std::string(vismo::backend_name(backend)) + (jitter ? " jitter" : ""));
      vismo::Scene scene = mixed_scene(backend);
      scene.options.jitter = jitter;
      scene.options.batch_size = 16;
      scene.options.volume_step = 1.9f;
      const SampleCounts samples = expect_adaptive_keeps_the_image(blocks, scene);
      EXPECT_EQ(samples.adaptive, samples.fixed);
    }
}

// Adaptive stepping in a mixed scene without a volume (isosurfaces of two
// fields, with and without a translucent slice) leaps only over samples
// that cannot change the image (no level or slice plane within reach) and
// keeps the others on the fixed-step lattice: the fixed-step image bit for
// bit, from fewer samples.
TEST(MixedScene, AdaptiveSteppingSkipsSamplesWithoutChangingTheImage) {
  const Blocks blocks =
      make_blocks(65, 1, {{"f", sphere_field}, {"g", [](Vec3d p) { return static_cast<float>(p.x + 0.5 * p.y); }}});
  for (bool slice : {true, false}) {
    SCOPED_TRACE(slice ? "with a slice" : "isosurfaces only");
    vismo::Scene scene = mixed_scene(vismo::available_backends().front());
    scene.volume.reset();
    if (!slice) scene.slices.clear();
    scene.isosurfaces.push_back(vismo::Isosurface{0.9, {0.2f, 0.6f, 1.0f}, 0.6f, std::nullopt, "g"});
    const SampleCounts samples = expect_adaptive_keeps_the_image(blocks, scene);
    EXPECT_LT(samples.adaptive, samples.fixed * 95 / 100) << "adaptive stepping should skip samples";
  }
}

// HitRefinement::exact in a scene the mixed-scene marcher draws without a
// volume (isosurfaces of two fields, a translucent slice) steps at `step`
// and takes each crossing's secant, as linear refinement does: the same
// image bit for bit, on every backend.
TEST(MixedScene, ExactRefinementTakesTheSecantOfTheSteppedCrossings) {
  const Blocks blocks =
      make_blocks(65, 1, {{"f", sphere_field}, {"g", [](Vec3d p) { return static_cast<float>(p.x + 0.5 * p.y); }}});
  for (vismo::Backend backend : vismo::available_backends()) {
    SCOPED_TRACE(vismo::backend_name(backend));
    vismo::Scene scene = mixed_scene(backend);
    scene.volume.reset();
    scene.isosurfaces.push_back(vismo::Isosurface{0.9, {0.2f, 0.6f, 1.0f}, 0.6f, std::nullopt, "g"});
    scene.options.refinement = vismo::HitRefinement::linear;
    const vismo::RenderResult linear = vismo::render_blocks(blocks.sets, scene);
    scene.options.refinement = vismo::HitRefinement::exact;
    const vismo::RenderResult exact = vismo::render_blocks(blocks.sets, scene);
    EXPECT_GT(linear.stats.hits, 100u);
    EXPECT_EQ(std::memcmp(linear.image.rgba(), exact.image.rgba(), 4 * linear.image.pixel_count() * sizeof(float)), 0);
    scene.options.refinement = vismo::HitRefinement::bisection;  // (which the refinement would take otherwise)
    EXPECT_NE(std::memcmp(linear.image.rgba(), vismo::render_blocks(blocks.sets, scene).image.rgba(),
                          4 * linear.image.pixel_count() * sizeof(float)),
              0);
  }
}

TEST(MixedScene, JitterIsTheSameOnEveryRunAndThreadCount) {
  const Blocks blocks = make_blocks(65, 2, {{"f", sphere_field}});
  vismo::Scene scene = mixed_scene(vismo::available_backends().front());
  scene.options.jitter = true;
  const vismo::Image a = vismo::render_blocks(blocks.sets, scene).image;
  scene.options.threads = 2;
  const vismo::Image b = vismo::render_blocks(blocks.sets, scene).image;
  scene.options.jitter = false;
  const vismo::Image c = vismo::render_blocks(blocks.sets, scene).image;
  EXPECT_EQ(max_difference(a, b), 0.0f);
  EXPECT_GT(max_difference(a, c), 0.0f);  // jitter moves the samples
}

TEST(MixedScene, EarlyTerminationStopsAtTheThreshold) {
  const Blocks blocks = make_blocks(33, 1, {{"c", [](Vec3d) { return 0.5f; }}});
  vismo::Scene scene = volume_scene(constant_extinction(0.0, 1.0, 40.0, kColor), vismo::available_backends().front());
  scene.options.opaque_threshold = 0.9f;
  const vismo::RenderResult r = vismo::render_local(blocks.sets, scene);
  float top = 0.0f;
  for (std::size_t p = 0; p < r.image.pixel_count(); ++p) top = std::max(top, r.image.rgba()[4 * p + 3]);
  EXPECT_GE(top, 0.9f);
  // One step past the threshold at most: 1 - 0.1 exp(-40 dt), dt the step marched (voxels of 1/32;
  // the automatic step of a constant field is the longest).
  EXPECT_LT(top, 1.0f - 0.1f * std::exp(-40.0f / 32.0f * r.stats.step * 1.01f));
}

// A volume without isosurfaces samples every options.volume_step voxels
// and ignores options.step; a scene with an isosurface takes options.step
// near its isosurfaces and slices, and volume_step where only the volume
// can change the image.
TEST(MixedScene, VolumeStepSetsTheStepOfVolumesWithoutIsosurfaces) {
  const Blocks blocks = make_blocks(65, 2, {{"f", sphere_field}});
  for (vismo::Backend backend : vismo::available_backends()) {
    SCOPED_TRACE(vismo::backend_name(backend));
    vismo::Scene volume = mixed_scene(backend);
    volume.isosurfaces.clear();
    volume.slices.clear();
    const auto render = [&](vismo::Scene scene, float step, float volume_step) {
      scene.options.step = step;
      scene.options.volume_step = volume_step;
      return vismo::render_blocks(blocks.sets, scene);
    };
    const vismo::RenderResult coarse = render(volume, 1.0f, 3.0f);
    const vismo::RenderResult same = render(volume, 0.5f, 3.0f);
    const vismo::RenderResult fine = render(volume, 3.0f, 1.0f);
    const std::size_t bytes = 4 * coarse.image.pixel_count() * sizeof(float);
    EXPECT_EQ(std::memcmp(coarse.image.rgba(), same.image.rgba(), bytes), 0);
    EXPECT_EQ(coarse.stats.samples, same.stats.samples);
    EXPECT_GT(fine.stats.samples, 2 * coarse.stats.samples);
    EXPECT_GT(max_difference(fine.image, coarse.image), 0.0f);
    EXPECT_LE(max_difference(fine.image, coarse.image), 0.05f);
    EXPECT_EQ(coarse.stats.volume_step, 3.0f);
    vismo::Scene mixed = mixed_scene(backend);
    const vismo::RenderResult at_step = render(mixed, 1.0f, 1.0f);
    const vismo::RenderResult strided = render(mixed, 1.0f, 3.0f);
    EXPECT_EQ(strided.stats.step, 1.0f);
    EXPECT_EQ(strided.stats.volume_step, 3.0f);
    EXPECT_EQ(at_step.stats.volume_step, 1.0f);
    // Every isosurface crossing and slice is met as at the scene's step
    // (hits counts both): the long steps lie where none is within reach.
    EXPECT_GT(at_step.stats.hits, 100u);
    EXPECT_EQ(strided.stats.hits, at_step.stats.hits);
    EXPECT_LT(static_cast<double>(strided.stats.samples), 0.8 * static_cast<double>(at_step.stats.samples));
    EXPECT_GT(max_difference(strided.image, at_step.image), 0.0f);
    EXPECT_LE(max_difference(strided.image, at_step.image), 0.05f);
    // Fixed stepping marches every stretch at the scene's step.
    mixed.options.stepping = vismo::Stepping::fixed;
    const vismo::RenderResult fixed = render(mixed, 1.0f, 3.0f);
    EXPECT_EQ(fixed.stats.volume_step, 1.0f);
    EXPECT_EQ(std::memcmp(fixed.image.rgba(), render(mixed, 1.0f, 1.0f).image.rgba(), bytes), 0);
  }
}

// A translucent sphere around a glowing core (the mixed scene's nesting):
// the macro cells between the isosurface's shell and the core's visible
// values are marched, not searched across (short_gaps.hpp). A ray through
// both then takes one run where it took three (3.6 searches per queued ray
// here with the gaps searched across, 1.7 marched, at fixed steps; 3.8 and
// 2.1 adaptive), and at fixed steps its samples are those of the block
// marched everywhere (with the gaps searched across, each restart's sample
// off the lattice left 4.8e-4 of a channel).
TEST(MixedScene, RaysMarchTheShortGapsBetweenASphereAndItsCore) {
  const Blocks blocks = make_blocks(97, 1, {{"f", sphere_field}});
  vismo::Scene scene;
  scene.width = 64;
  scene.height = 64;
  scene.camera = vismo::Camera::perspective({0.5, 0.5, 2.6}, {0.5, 0.5, 0.5}, {0, 1, 0}, 30);
  scene.volume = vismo::Volume{"", constant_extinction(0.0, 0.75, 4.0, kColor), false};
  scene.isosurfaces = {vismo::Isosurface{1.0, {1.0f, 0.8f, 0.3f}, 0.5f}};
  scene.options.threads = 1;
  for (vismo::Backend backend : vismo::available_backends())
    for (vismo::Stepping stepping : {vismo::Stepping::fixed, vismo::Stepping::adaptive}) {
      const bool fixed = stepping == vismo::Stepping::fixed;
      SCOPED_TRACE(std::string(vismo::backend_name(backend)) + (fixed ? " fixed" : " adaptive"));
      scene.options.backend = backend;
      scene.options.stepping = stepping;
      const vismo::RenderResult r = vismo::render_blocks(blocks.sets, scene);
      vismo::Scene everywhere = scene;
      everywhere.options.block_size = 0;  // one macro cell: no search, no gap
      const vismo::RenderResult all = vismo::render_blocks(blocks.sets, everywhere);
      EXPECT_GT(r.stats.rays_queued, 1000u);
      EXPECT_LT(static_cast<double>(r.stats.walk.queries), 2.5 * static_cast<double>(r.stats.rays_queued));
      EXPECT_GT(r.stats.hits, 1000u);
      EXPECT_EQ(r.stats.hits, all.stats.hits);
      if (fixed) {
        EXPECT_LE(max_difference(r.image, all.image), 1e-5f);
      }
    }
}

TEST(MixedScene, ErrorsNameTheKey) {
  const Blocks blocks = make_blocks(9, 1, {{"a", sphere_field}, {"b", sphere_field}, {"c", sphere_field},
                                           {"d", sphere_field}, {"e", sphere_field}});
  const auto message = [&](const vismo::Scene& scene) {
    try {
      vismo::render_local(blocks.sets, scene);
    } catch (const vismo::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  vismo::Scene scene = mixed_scene(vismo::Backend::scalar);
  scene.volume->transfer.unit_distance = 0.0;
  EXPECT_NE(message(scene).find("scene.volume.transfer.unit_distance"), std::string::npos) << message(scene);
  scene = mixed_scene(vismo::Backend::scalar);
  scene.options.volume_step = -1.0f;  // (0 is kAutomaticVolumeStep)
  EXPECT_NE(message(scene).find("options.volume_step must lie in [1/1024, 8]"), std::string::npos) << message(scene);
  scene = mixed_scene(vismo::Backend::scalar);
  scene.volume->transfer.extinction[3].extinction = -1.0;
  EXPECT_NE(message(scene).find("scene.volume.transfer.extinction[3].extinction"), std::string::npos);
  scene = mixed_scene(vismo::Backend::scalar);
  scene.volume->transfer.range_hi = scene.volume->transfer.range_lo;
  EXPECT_NE(message(scene).find("scene.volume.transfer.range_lo"), std::string::npos);
  scene = mixed_scene(vismo::Backend::scalar);
  scene.slices[0].plane.normal = {0, 0, 0};
  EXPECT_NE(message(scene).find("scene.slices[0].plane.normal"), std::string::npos);
  scene = mixed_scene(vismo::Backend::scalar);
  scene.volume->field = "a";
  scene.isosurfaces = {vismo::Isosurface{0.5, {1, 1, 1}, 1.0f, std::nullopt, "b"},
                       vismo::Isosurface{0.5, {1, 1, 1}, 1.0f, std::nullopt, "c"}};
  scene.slices[0].field = "d";
  EXPECT_NE(message(scene).find("no error"), std::string::npos) << message(scene);
  scene.isosurfaces.push_back(vismo::Isosurface{0.5, {1, 1, 1}, 1.0f, std::nullopt, "e"});
  // Slices take their fields after the isosurfaces: the fifth field is the slice's.
  EXPECT_NE(message(scene).find("scene.slices[0].field"), std::string::npos) << message(scene);
  scene.isosurfaces.pop_back();
  scene.isosurfaces.back().field = "nope";
  EXPECT_NE(message(scene).find("no field 'nope'"), std::string::npos) << message(scene);
}

// A coarser table made from the 4-cell survey holds what a survey at its
// edge makes, bit for bit, on grids whose node counts leave partial macro
// cells at every edge.
TEST(VolumeMacroCells, CoarserTablesAreTheSurveysAtTheirEdge) {
  const vismo::Dims3 n{37, 29, 23};
  std::vector<float> v(static_cast<std::size_t>(n.x * n.y * n.z));
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = static_cast<float>(std::sin(0.37 * static_cast<double>(k)));
  const vismo::FieldView<float> view(v.data(), n);
  const vismo::detail::BlockTable fine = vismo::detail::build_block_table(view, 4);
  vismo::detail::BlockTable coarse = fine;
  for (const int edge : {8, 16}) {
    coarse = vismo::detail::coarser_table(coarse, 2);
    const vismo::detail::BlockTable surveyed = vismo::detail::build_block_table(view, edge);
    ASSERT_EQ(coarse.block_size, edge);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(coarse.cells[a], surveyed.cells[a]) << "edge " << edge << " axis " << a;
    ASSERT_EQ(coarse.size(), surveyed.size());
    EXPECT_EQ(std::memcmp(coarse.min.data(), surveyed.min.data(), coarse.size() * sizeof(float)), 0) << edge;
    EXPECT_EQ(std::memcmp(coarse.max.data(), surveyed.max.data(), coarse.size() * sizeof(float)), 0) << edge;
  }
}

// RenderOptions::block_size automatic: a volume alone whose visible values
// fill a thick shell takes coarser macro cells at a step of two voxels or
// more, drawing what that block size drawn explicitly draws, bit for bit;
// a thin shell (coarser cells would march many more), a short step and an
// isosurface keep 4.
TEST(VolumeMacroCells, AutomaticSizeCoarsensThickVolumesAtLongSteps) {
  const Blocks blocks = make_blocks(65, 2, {{"f", sphere_field}});
  for (vismo::Backend backend : vismo::available_backends()) {
    SCOPED_TRACE(vismo::backend_name(backend));
    vismo::Scene thick = volume_scene(constant_extinction(0.5, 1.5, 2.0, {0.9f, 0.6f, 0.3f}), backend);
    thick.volume->field = "f";
    thick.options.volume_step = 3.0f;
    const vismo::RenderResult automatic = vismo::render_blocks(blocks.sets, thick);
    EXPECT_GT(automatic.stats.block_size, 4);
    vismo::Scene explicit_size = thick;
    explicit_size.options.block_size = automatic.stats.block_size;
    const vismo::RenderResult same = vismo::render_blocks(blocks.sets, explicit_size);
    EXPECT_EQ(same.stats.block_size, automatic.stats.block_size);
    EXPECT_EQ(same.stats.samples, automatic.stats.samples);
    EXPECT_EQ(std::memcmp(same.image.rgba(), automatic.image.rgba(), 4 * same.image.pixel_count() * sizeof(float)), 0);
    vismo::Scene short_step = thick;
    short_step.options.volume_step = 1.5f;
    EXPECT_EQ(vismo::render_blocks(blocks.sets, short_step).stats.block_size, 4);
    vismo::Scene thin = volume_scene(constant_extinction(0.99, 1.01, 50.0, {0.9f, 0.6f, 0.3f}), backend);
    thin.volume->field = "f";
    thin.options.volume_step = 3.0f;
    EXPECT_EQ(vismo::render_blocks(blocks.sets, thin).stats.block_size, 4);
    vismo::Scene iso = mixed_scene(backend);
    iso.volume.reset();
    iso.slices.clear();
    EXPECT_EQ(vismo::render_blocks(blocks.sets, iso).stats.block_size, 4);
  }
}

}  // namespace
