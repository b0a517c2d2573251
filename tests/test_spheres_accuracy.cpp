// End-to-end accuracy against the analytic spheres (../shared/specs/synthetic-spheres.md): coverage,
// depth, normals and PSNR per view, sphere count and radius, and how step and refinement change them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "spheres.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/kernels/isosurface.hpp"
#include "vismo/detail/ray_batch.hpp"
#include "vismo/vismo.hpp"

namespace {

using vismo::spheres::Accuracy;
using vismo::spheres::Params;

struct SpheresData {
  Params params;
  std::vector<float> values;
  std::vector<vismo::AnyField> blocks;
};

SpheresData make_setup(int n, int K, double s) {
  SpheresData st;
  st.params.P = 2;
  st.params.n = n;
  st.params.K = K;
  st.params.s = s;
  st.values = vismo::spheres::make_subdomain(st.params);
  st.blocks = vismo::spheres::subdomain_views(st.values, st.params);
  return st;
}

vismo::Scene spheres_scene(const SpheresData& st, const std::string& view, int width, int height,
                           float step = 1.0f, int refine = 3) {
  vismo::Scene scene = vismo::spheres::surface_scene(st.params, view, width, height);
  scene.options.store_normals = true;
  scene.options.step = step;
  scene.options.refine_iterations = refine;
  scene.options.threads = 2;
  return scene;
}

// --- the accuracy table ---
//
// Baselines are what the scalar backend measured at step 1 voxel, 3 refinement iterations. Where the
// errors come from:
// - Trilinear interpolation of the convex f = |q - c| / rho overestimates f between nodes, so the
//   sampled surface lies inside the sphere by about h^2 / (8 rho): depth errors of 0.01-0.02 h on
//   head-on rays (the inside view, where every ray meets a sphere from within), growing as 1/cos of
//   the incidence angle towards silhouettes (front, oblique: p99 0.06-0.25 h).
// - Rays that graze the true sphere within that thin shell miss the sampled one: the coverage
//   mismatch (0-1% of hit pixels, more for smaller spheres, which have more silhouette per area).
//   With K = 2 such a ray goes on to hit the sphere behind, tens of h farther: these few pixels
//   dominate the RMS depth (0.45-1.4 h) and RMS normal (1.5-4.4 degrees) while p99 stays small.
// - PSNR is dominated by flipped silhouette pixels (one costs ~0.5 in a channel), hence 36-50 dB
//   with mismatches and 74-89 dB without.
// Margin: errors may grow by 50% and PSNR may drop by 3 dB (MSE x2) before a case fails. That absorbs
// reordered float arithmetic (e.g. a SIMD backend's fused multiply-add) but not a change in sampling,
// refinement or normals, which moves these numbers by integer factors.
constexpr double kErrorMargin = 1.5;
constexpr double kPsnrMarginDb = 3.0;

struct Baseline {
  double coverage, depth_rms_h, depth_p99_h, normal_rms_deg, normal_p99_deg, psnr_db;
};

struct AccuracyCase {
  const char* view;
  int K;
  double s;
  int n, width, height;
  Baseline measured;
};

std::string case_name(const AccuracyCase& c) {
  std::string s = c.s == 1.0 ? "1" : "0_5";
  return std::string(c.view) + "_K" + std::to_string(c.K) + "_s" + s + "_n" + std::to_string(c.n) + "_" +
         std::to_string(c.width) + "x" + std::to_string(c.height);
}

// Names the case in failure messages instead of dumping its bytes.
void PrintTo(const AccuracyCase& c, std::ostream* os) { *os << case_name(c); }

// clang-format off
const AccuracyCase kCases[] = {
  //  view      K  s    n   image     coverage  depth rms  p99    normal rms  p99     PSNR
  {"front",    1, 1.0, 64, 256, 128, {0.00000,  0.0180, 0.0605,  0.0395, 0.1389,  73.61}},
  {"front",    1, 0.5, 64, 256, 128, {0.00467,  0.0344, 0.1210,  0.1529, 0.5743,  45.75}},
  {"front",    2, 1.0, 64, 256, 128, {0.00243,  0.4521, 0.1290,  1.5518, 0.6074,  38.38}},
  {"front",    2, 0.5, 64, 256, 128, {0.00628,  1.3633, 0.2548,  4.3158, 2.3674,  38.34}},
  {"oblique",  1, 1.0, 64, 256, 128, {0.00098,  0.0192, 0.0666,  0.0416, 0.1440,  46.84}},
  {"oblique",  1, 0.5, 64, 256, 128, {0.00222,  0.0370, 0.1294,  0.1583, 0.5750,  49.70}},
  {"oblique",  2, 1.0, 64, 256, 128, {0.00131,  0.9316, 0.1308,  2.6918, 0.5736,  41.30}},
  {"oblique",  2, 0.5, 64, 256, 128, {0.01076,  1.0616, 0.2325,  2.6718, 2.0677,  39.51}},
  {"inside",   1, 1.0, 64, 256, 128, {0.00000,  0.0071, 0.0100,  0.0093, 0.0173,  88.74}},
  {"inside",   1, 0.5, 64, 256, 128, {0.00000,  0.0152, 0.0221,  0.0337, 0.0694,  74.85}},
  {"inside",   2, 1.0, 64, 256, 128, {0.00231,  1.0190, 0.1799,  3.2108, 0.8132,  36.13}},
  {"inside",   2, 0.5, 64, 256, 128, {0.00953,  1.0800, 0.2374,  4.3728, 2.1750,  37.64}},
  // Finer grid and a larger image: errors in units of h stay alike.
  {"front",    1, 1.0, 96, 512, 256, {0.00029,  0.0146, 0.0477,  0.0216, 0.0740,  54.69}},
  {"oblique",  2, 0.5, 96, 512, 256, {0.00432,  1.2872, 0.1635,  2.2531, 0.9609,  43.67}},
  {"inside",   2, 1.0, 48, 256, 128, {0.00377,  1.0034, 0.2344,  4.5683, 1.4469,  33.16}},
};
// clang-format on

class SpheresAccuracy : public ::testing::TestWithParam<AccuracyCase> {};

TEST_P(SpheresAccuracy, ErrorsStayWithinMeasuredBaseline) {
  const AccuracyCase& c = GetParam();
  const SpheresData st = make_setup(c.n, c.K, c.s);
  const vismo::Scene scene = spheres_scene(st, c.view, c.width, c.height);
  const vismo::RenderResult r = vismo::render_blocks(st.blocks, scene);
  const Accuracy a = vismo::spheres::measure_accuracy(r.image, *scene.camera, st.params, scene);
  std::printf(
      "%s: coverage %.5f (%lld of %lld), depth rms %.4f p99 %.4f h, normal rms %.4f p99 %.4f deg, "
      "PSNR %.2f dB\n",
      case_name(c).c_str(), a.coverage_mismatch, static_cast<long long>(a.mismatched_pixels),
      static_cast<long long>(a.true_hit_pixels), a.depth_rms_h, a.depth_p99_h, a.normal_rms_deg,
      a.normal_p99_deg, a.psnr_db);
  const Baseline& m = c.measured;
  ASSERT_GT(a.true_hit_pixels, 1000) << "the view must show the spheres";
  ASSERT_GT(a.both_hit_pixels, a.true_hit_pixels * 9 / 10);
  // Coverage: three pixels of slack where none were measured.
  EXPECT_LE(a.coverage_mismatch,
            std::max(m.coverage * kErrorMargin, 3.0 / static_cast<double>(a.true_hit_pixels)));
  EXPECT_LE(a.depth_rms_h, m.depth_rms_h * kErrorMargin);
  EXPECT_LE(a.depth_p99_h, m.depth_p99_h * kErrorMargin);
  EXPECT_LE(a.normal_rms_deg, m.normal_rms_deg * kErrorMargin);
  EXPECT_LE(a.normal_p99_deg, m.normal_p99_deg * kErrorMargin);
  EXPECT_GE(a.psnr_db, m.psnr_db - kPsnrMarginDb);
  // Whatever the view, p99 depth stays a fraction of a voxel: the sampled surface is the sphere up
  // to interpolation error.
  EXPECT_LT(a.depth_p99_h, 0.5);
}

INSTANTIATE_TEST_SUITE_P(Views, SpheresAccuracy, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<AccuracyCase>& test) {
                           return case_name(test.param);
                         });

// --- depth converges with the grid ---

TEST(SpheresConvergence, DepthErrorShrinksQuadraticallyWithSpacing) {
  // The inside view meets the spheres head-on, so its depth error is the interpolation error
  // h^2 / (8 rho) alone: about halving h (n = 48 -> 96 nodes, h = 1/47 -> 1/95) divides the world-space
  // error by ~4. Measured: 4.9e-5 / 2.0e-4 = 0.245. Require at least order 1.5 (ratio < 0.35).
  double world_rms[2];
  const int ns[2] = {48, 96};
  for (int i = 0; i < 2; ++i) {
    const SpheresData st = make_setup(ns[i], 1, 1.0);
    vismo::Scene scene = spheres_scene(st, "inside", 128, 64);
    // The trilinear interpolant's own order (the hit correction adds one).
    scene.options.hit_correction = vismo::HitCorrection::none;
    const vismo::RenderResult r = vismo::render_blocks(st.blocks, scene);
    const Accuracy a = vismo::spheres::measure_accuracy(r.image, *scene.camera, st.params, scene);
    world_rms[i] = a.depth_rms_h * st.params.spacing();
  }
  const double ratio = world_rms[1] / world_rms[0];
  std::printf("world depth rms n=48 %.3e, n=96 %.3e, ratio %.3f\n", world_rms[0], world_rms[1], ratio);
  EXPECT_LT(ratio, 0.35);
  EXPECT_GT(ratio, 0.15);  // faster than second order would mean the error measure is broken
}

// --- smaller steps ---

// Per-pixel errors over a fixed set of pixels, so that renders can be compared on equal terms
// (measure_accuracy's "both hit" set grows as finer steps find more grazing hits, which are the
// hardest pixels, and would make a better render look worse).
struct PixelErrors {
  double depth_rms_h = 0, normal_rms_deg = 0;
};

PixelErrors errors_over(const vismo::Image& image, const vismo::Scene& scene, const Params& p,
                        const std::vector<std::size_t>& pixels) {
  double depth_sq = 0, normal_sq = 0;
  for (std::size_t px : pixels) {
    const int x = static_cast<int>(px % static_cast<std::size_t>(image.width()));
    const int y = static_cast<int>(px / static_cast<std::size_t>(image.width()));
    const vismo::spheres::Hit truth =
        vismo::spheres::first_hit(scene.camera->ray(x + 0.5, y + 0.5, image.width(), image.height()), p);
    const double dd = (image.depth()[px] - truth.t) / p.spacing();
    const vismo::Vec3d n{image.normals()[3 * px], image.normals()[3 * px + 1], image.normals()[3 * px + 2]};
    const double c = std::clamp(vismo::dot(vismo::normalize(n), truth.normal), -1.0, 1.0);
    const double angle = std::acos(c) * 180.0 / 3.14159265358979323846;
    depth_sq += dd * dd;
    normal_sq += angle * angle;
  }
  const double count = static_cast<double>(std::max<std::size_t>(pixels.size(), 1));
  return {std::sqrt(depth_sq / count), std::sqrt(normal_sq / count)};
}

struct StepCase {
  const char* view;
  int K;
  double s;
};

void PrintTo(const StepCase& c, std::ostream* os) { *os << c.view << " K=" << c.K << " s=" << c.s; }

class SmallerStep : public ::testing::TestWithParam<StepCase> {};

TEST_P(SmallerStep, ImprovesOrHoldsTheErrors) {
  // Halving the step samples (up to float rounding of t) a superset of the points, so every crossing
  // the coarse step found is still found: mismatches cannot grow (one pixel of slack for rounding).
  // On the pixels that all renders and the truth hit, errors must not grow by more than 3%: finer
  // steps find near caps that coarse steps stepped over (K = 2: a far sphere's depth replaced by the
  // right one, -14% RMS for the inside view at step 0.25), and a shorter bracket brings the refined hit
  // closer to the sampled surface. Against the sphere that can cost up to 2% (front K = 1 s = 0.5 at 256x128,
  // step 1 -> 0.5), as for more refinement iterations (see Refinement below): the sampled surface's offset
  // from the sphere grows as 1/cos of the incidence angle on grazing rays, and a partly converged hit may sit
  // nearer.
  const StepCase& c = GetParam();
  constexpr int kWidth = 192, kHeight = 96;  // step 0.25 costs four renders: keep the image small
  const SpheresData st = make_setup(64, c.K, c.s);
  const float steps[] = {1.0f, 0.5f, 0.25f};
  std::vector<vismo::Image> images;
  std::vector<Accuracy> accuracy;
  vismo::Scene scene;
  for (const float step : steps) {
    scene = spheres_scene(st, c.view, kWidth, kHeight, step);
    // The search's error, not the corrected surface's (below the step's effect).
    scene.options.hit_correction = vismo::HitCorrection::none;
    images.push_back(vismo::render_blocks(st.blocks, scene).image);
    accuracy.push_back(vismo::spheres::measure_accuracy(images.back(), *scene.camera, st.params, scene));
  }
  std::vector<std::size_t> common;
  for (std::size_t px = 0; px < images[0].pixel_count(); ++px) {
    bool all_hit = true;
    for (const vismo::Image& im : images) all_hit = all_hit && std::isfinite(im.depth()[px]);
    if (!all_hit) continue;
    const int x = static_cast<int>(px % kWidth), y = static_cast<int>(px / kWidth);
    if (vismo::spheres::first_hit(scene.camera->ray(x + 0.5, y + 0.5, kWidth, kHeight), st.params).hit)
      common.push_back(px);
  }
  ASSERT_GT(common.size(), 800u);
  PixelErrors previous{};
  for (std::size_t i = 0; i < images.size(); ++i) {
    const PixelErrors e = errors_over(images[i], scene, st.params, common);
    std::printf(
        "%s K=%d s=%.1f step %.2f: mismatched %lld, common-pixel depth rms %.4f h, normal rms %.4f deg\n",
        c.view, c.K, c.s, steps[i], static_cast<long long>(accuracy[i].mismatched_pixels), e.depth_rms_h,
        e.normal_rms_deg);
    if (i > 0) {
      SCOPED_TRACE("step " + std::to_string(steps[i]) + " against " + std::to_string(steps[i - 1]));
      EXPECT_LE(accuracy[i].mismatched_pixels, accuracy[i - 1].mismatched_pixels + 1);
      EXPECT_LE(e.depth_rms_h, previous.depth_rms_h * 1.03);
      EXPECT_LE(e.normal_rms_deg, previous.normal_rms_deg * 1.03);
    }
    previous = e;
  }
}

INSTANTIATE_TEST_SUITE_P(Views, SmallerStep,
                         ::testing::Values(StepCase{"front", 1, 0.5}, StepCase{"oblique", 2, 0.5},
                                           StepCase{"inside", 2, 1.0}, StepCase{"front", 2, 1.0}),
                         [](const ::testing::TestParamInfo<StepCase>& test) {
                           return std::string(test.param.view) + "_K" + std::to_string(test.param.K) +
                                  (test.param.s == 1.0 ? "_s1" : "_s0_5");
                         });

// --- more refinement ---

TEST(Refinement, MoreIterationsDoNotMakeDepthWorseEndToEnd) {
  // Refinement only moves hits within their bracket; it never changes which pixels hit. Against the
  // analytic spheres the RMS depth must not grow with more iterations by more than 3% (measured: -35%
  // from 0 to 3 iterations, within +2% from 3 to 8, where grazing silhouette rays converge onto the
  // sampled surface, whose offset from the sphere grows as 1/cos of the incidence angle; p99, made of
  // exactly those rays, is therefore not required to fall).
  for (const StepCase c :
       {StepCase{"front", 1, 1.0}, StepCase{"front", 1, 0.5}, StepCase{"oblique", 2, 0.5}}) {
    const SpheresData st = make_setup(64, c.K, c.s);
    double previous = 0;
    std::int64_t hit_pixels = -1;
    for (const int refine : {0, 1, 3, 8}) {
      SCOPED_TRACE(std::string(c.view) + " K=" + std::to_string(c.K) + " refine " + std::to_string(refine));
      vismo::Scene scene = spheres_scene(st, c.view, 256, 128, 1.0f, refine);
      // Refinement converges onto the trilinear crossing, which the hit
      // correction then leaves.
      scene.options.hit_correction = vismo::HitCorrection::none;
      const vismo::Image image = vismo::render_blocks(st.blocks, scene).image;
      const Accuracy a = vismo::spheres::measure_accuracy(image, *scene.camera, st.params, scene);
      if (hit_pixels >= 0) {
        EXPECT_EQ(a.both_hit_pixels, hit_pixels);
        EXPECT_LE(a.depth_rms_h, previous * 1.03);
      }
      hit_pixels = a.both_hit_pixels;
      previous = a.depth_rms_h;
    }
  }
}

TEST(Refinement, ConvergesToTheCrossingOfTheSampledField) {
  // The kernel's refine_crossing against the exact crossing of the same trilinear field along the same
  // ray (float bisection until the bracket collapses): the RMS error must fall with every iteration
  // until it reaches float resolution of t (~1e-5 h here). Measured RMS in h: 1.5e-2 (0 iterations),
  // 3.2e-3, 1.6e-3, 1.0e-4 (3), 2.5e-6 (4), then ~1.6e-6.
  Params p;
  p.P = 1;
  p.n = 64;
  p.s = 0.5;
  const std::vector<float> values = vismo::spheres::make_subdomain(p);
  const vismo::FieldView<float> view = vismo::spheres::subdomain_view(values, p, 0);
  const vismo::detail::GridAccess<float> grid = vismo::detail::make_grid_access(view);
  const double h = p.spacing();
  auto batch = std::make_unique<vismo::detail::RayBatch<1>>();
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  constexpr int kMaxIterations = 10;
  std::vector<double> sq_error(kMaxIterations + 1, 0.0);
  int crossings = 0;
  for (int r = 0; r < 600; ++r) {
    const vismo::Vec3d origin{0.5 + 0.05 * normal(rng), 0.5 + 0.05 * normal(rng), -0.5};
    const vismo::Vec3d target{0.5 + 0.12 * normal(rng), 0.5 + 0.12 * normal(rng), 0.5};
    const vismo::Ray ray{origin, vismo::normalize(target - origin)};
    vismo::detail::RayQueue queue;
    double t0, t1;
    if (!vismo::detail::intersect_box(ray, view.bounds(), t0, t1)) continue;
    const vismo::Vec3d entry = (ray.origin + ray.direction * t0 - view.origin()) * (1.0 / h);
    const vismo::Vec3d d = ray.direction * (1.0 / h);
    const vismo::Vec3f of = vismo::vec_cast<float>(entry), df = vismo::vec_cast<float>(d);
    const float t_len = static_cast<float>(t1 - t0);
    queue.push_back(0, of, df, 0.0f, t_len, t_len, static_cast<float>(1.0 / vismo::length(d)), static_cast<float>(t0));
    batch->clear();
    std::size_t next = 0;
    batch->refill(queue, next);
    const auto sample = [&](float t) { return vismo::detail::kernels::sample_lane(grid, *batch, 0, t); };
    const auto below = [](float value) { return value < 1.0f; };  // which side of the level
    // March one voxel at a time to the first sign change, as the kernel does.
    const float dt = batch->dt[0], t_end = batch->t_end[0];
    float ta = 0.0f, fa = sample(0.0f);
    for (int k = 1; ta < t_end; ++k) {
      const float tb = std::min(static_cast<float>(k) * dt, t_end), fb = sample(tb);
      if (below(fa) != below(fb)) {
        float lo = ta, hi = tb;
        const bool lo_below = below(fa);
        for (int i = 0; i < 200; ++i) {
          const float mid = 0.5f * (lo + hi);
          if (!(mid > lo && mid < hi)) break;
          (below(sample(mid)) == lo_below ? lo : hi) = mid;
        }
        const double root = 0.5 * (static_cast<double>(lo) + hi);
        for (int it = 0; it <= kMaxIterations; ++it) {
          std::uint64_t samples = 0;
          vismo::detail::IsoParams iso;
          iso.refinement = static_cast<int>(vismo::HitRefinement::illinois);
          iso.refine_iterations = it;
          const float t = vismo::detail::kernels::refine_crossing(grid, *batch, 0, iso, 1.0f, ta, fa, tb, fb, samples);
          EXPECT_GE(t, ta);
          EXPECT_LE(t, tb);
          sq_error[static_cast<std::size_t>(it)] += ((t - root) / h) * ((t - root) / h);
        }
        ++crossings;
        break;
      }
      ta = tb;
      fa = fb;
    }
  }
  ASSERT_GT(crossings, 400);
  constexpr double kFloatResolutionH = 2e-5;
  double previous = 1e300;
  for (int it = 0; it <= kMaxIterations; ++it) {
    const double rms = std::sqrt(sq_error[static_cast<std::size_t>(it)] / crossings);
    std::printf("refine %2d: rms error %.3e h against the exact crossing\n", it, rms);
    EXPECT_TRUE(rms <= previous || rms < kFloatResolutionH) << "iteration " << it;
    previous = rms;
  }
  EXPECT_LT(std::sqrt(sq_error[3] / crossings), 1e-3);  // the default (3) is converged to 0.1% of a voxel
  EXPECT_LT(std::sqrt(sq_error[kMaxIterations] / crossings), kFloatResolutionH);
}

}  // namespace
