// The quadratic correction of the trilinear interpolant: exact for
// quadratic fields, continuous across cell faces, third-order on spheres.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "spheres.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/vismo.hpp"
#include "vismo/detail/kernels/quadratic_correction.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"
#include "vismo/detail/kernels/trilinear.hpp"

namespace {

using Scalar = vismo::detail::ScalarLaneOps;

template <class F>
std::vector<float> sample_nodes(vismo::Dims3 d, F f) {
  std::vector<float> v(static_cast<std::size_t>(d.x * d.y * d.z));
  for (std::int64_t k = 0; k < d.z; ++k)
    for (std::int64_t j = 0; j < d.y; ++j)
      for (std::int64_t i = 0; i < d.x; ++i)
        v[static_cast<std::size_t>(i + d.x * (j + d.y * k))] =
            static_cast<float>(f(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)));
  return v;
}

float corrected(const vismo::detail::GridAccess<float>& g, float x, float y, float z) {
  return vismo::detail::kernels::trilinear<Scalar>(g, x, y, z) +
         vismo::detail::kernels::quadratic_correction<Scalar>(g, x, y, z);
}

}  // namespace

TEST(QuadraticCorrection, ExactForQuadraticFieldsEverywhereInTheGrid) {
  const auto quadratic = [](double x, double y, double z) {
    return 0.3 * x * x - 0.7 * y * y + 0.2 * z * z + 0.5 * x * y - 0.25 * y * z + x - 2 * z + 3;
  };
  const vismo::Dims3 d{7, 5, 6};
  const std::vector<float> v = sample_nodes(d, quadratic);
  const vismo::detail::GridAccess<float> g = vismo::detail::make_grid_access(vismo::FieldView<float>(v.data(), d));
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int trial = 0; trial < 2000; ++trial) {
    // Boundary cells included: the inward second difference is exact here.
    const float x = u(rng) * 6, y = u(rng) * 4, z = u(rng) * 5;
    const double want = quadratic(x, y, z);
    EXPECT_NEAR(corrected(g, x, y, z), want, 2e-5 * (1 + std::fabs(want))) << x << " " << y << " " << z;
  }
}

// The central differences the normals take from the correction's 32 nodes
// are trilinear(p + e_a) - trilinear(p - e_a), six samples' worth, at points
// of the grid (where hits are): in its edge cells (where the samples one
// voxel out extrapolate), on node planes, on its faces, along an axis of
// two nodes; and the correction that comes with them is
// quadratic_correction's, bit for bit.
TEST(QuadraticCorrection, CentralDifferencesEqualSixTrilinearSamples) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> value(-2.0f, 2.0f), u(0.0f, 1.0f);
  for (const vismo::Dims3 d : {vismo::Dims3{7, 5, 6}, vismo::Dims3{2, 6, 4}, vismo::Dims3{5, 2, 2}}) {
    std::vector<float> v(static_cast<std::size_t>(d.x * d.y * d.z));
    for (float& x : v) x = value(rng);
    const vismo::detail::GridAccess<float> g = vismo::detail::make_grid_access(vismo::FieldView<float>(v.data(), d));
    for (int trial = 0; trial < 3000; ++trial) {
      float p[3];
      const std::int64_t n[3] = {d.x, d.y, d.z};
      for (int a = 0; a < 3; ++a) {
        const float last = static_cast<float>(n[a] - 1);
        // A quarter on node planes, the faces included.
        p[a] = trial % 4 == 0 ? std::min(last, std::floor(u(rng) * (last + 1))) : u(rng) * last;
      }
      float difference[3];
      const float c = vismo::detail::kernels::correction_and_differences<Scalar, true>(g, p[0], p[1], p[2], difference);
      ASSERT_EQ(c, vismo::detail::kernels::quadratic_correction<Scalar>(g, p[0], p[1], p[2]));
      for (int a = 0; a < 3; ++a) {
        float ahead[3] = {p[0], p[1], p[2]}, behind[3] = {p[0], p[1], p[2]};
        ahead[a] += 1.0f;
        behind[a] -= 1.0f;
        const float want = vismo::detail::kernels::trilinear<Scalar>(g, ahead[0], ahead[1], ahead[2]) -
                           vismo::detail::kernels::trilinear<Scalar>(g, behind[0], behind[1], behind[2]);
        ASSERT_NEAR(difference[a], want, 1e-5f * 8.0f) << "axis " << a << " at " << p[0] << " " << p[1] << " " << p[2]
                                                       << " in " << d.x << "x" << d.y << "x" << d.z;
      }
    }
  }
}

TEST(QuadraticCorrection, ContinuousAcrossCellFacesAndZeroAtNodes) {
  const vismo::Dims3 d{9, 9, 9};
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(static_cast<std::size_t>(d.x * d.y * d.z));
  for (float& x : v) x = u(rng);
  const vismo::detail::GridAccess<float> g = vismo::detail::make_grid_access(vismo::FieldView<float>(v.data(), d));
  EXPECT_EQ(vismo::detail::kernels::quadratic_correction<Scalar>(g, 3.0f, 4.0f, 5.0f), 0.0f);
  for (int trial = 0; trial < 500; ++trial) {
    const float y = 4 + 3 * u(rng), z = 4 + 3 * u(rng);
    const float face = static_cast<float>(2 + trial % 5);
    const float below = std::nextafter(face, 0.0f), above = face;
    // The face x = const: the cells either side give the same corrected value.
    EXPECT_NEAR(corrected(g, below, y, z), corrected(g, above, y, z), 1e-5f);
    EXPECT_NEAR(corrected(g, y, below, z), corrected(g, y, above, z), 1e-5f);
    EXPECT_NEAR(corrected(g, y, z, below), corrected(g, y, z, above), 1e-5f);
  }
}

TEST(QuadraticCorrection, ShrinksTheSphereErrorOfTrilinearInterpolation) {
  // f = |p - c| / rho with rho = 6 voxels (the 128-sphere R/4 scene's size):
  // on the true surface, trilinear reads about h^2 / (4 rho) too high.
  const double rho = 6.0;
  const vismo::Dims3 d{24, 24, 24};
  const auto sphere = [&](double x, double y, double z) {
    return std::sqrt((x - 11.3) * (x - 11.3) + (y - 12.1) * (y - 12.1) + (z - 11.7) * (z - 11.7)) / rho;
  };
  const std::vector<float> v = sample_nodes(d, sphere);
  const vismo::detail::GridAccess<float> g = vismo::detail::make_grid_access(vismo::FieldView<float>(v.data(), d));
  std::mt19937 rng(15);
  std::normal_distribution<double> n(0.0, 1.0);
  double worst_linear = 0, worst_corrected = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    double a = n(rng), b = n(rng), c = n(rng);
    const double len = std::sqrt(a * a + b * b + c * c);
    const float x = static_cast<float>(11.3 + rho * a / len), y = static_cast<float>(12.1 + rho * b / len),
                z = static_cast<float>(11.7 + rho * c / len);
    // Distance error in voxels: value error times rho (|grad f| = 1 / rho).
    worst_linear = std::max(worst_linear, std::fabs(vismo::detail::kernels::trilinear<Scalar>(g, x, y, z) - 1.0) * rho);
    worst_corrected = std::max(worst_corrected, std::fabs(corrected(g, x, y, z) - 1.0) * rho);
  }
  std::printf("sphere rho = 6 voxels, largest distance error: trilinear %.4f, corrected %.4f voxels\n", worst_linear,
              worst_corrected);
  EXPECT_GT(worst_linear, 0.03);
  EXPECT_LT(worst_corrected, worst_linear / 5);
}

TEST(QuadraticCorrection, SmallSpheresKeepTheirDepthWithHitCorrection) {
  // 2 spheres of radius 6.35 voxels (n = 128, s = 1/8): trilinear hits sit
  // behind the true surface by the interpolant's shrinkage; one Newton step
  // onto the corrected interpolant removes most of it.
  const vismo::spheres::Dataset data(vismo::spheres::with_size(128, 1, 0.125));
  const vismo::spheres::Params& p = data.params;
  const std::vector<vismo::AnyField>& blocks = data.blocks;
  vismo::Scene scene = vismo::spheres::surface_scene(p, "front", 800, 400);
  scene.options.store_normals = true;
  scene.options.hit_correction = vismo::HitCorrection::none;
  const vismo::spheres::Accuracy plain =
      vismo::spheres::measure_accuracy(vismo::render_blocks(blocks, scene).image, *scene.camera, p, scene);
  scene.options.hit_correction = vismo::HitCorrection::quadratic;
  const vismo::spheres::Accuracy corrected =
      vismo::spheres::measure_accuracy(vismo::render_blocks(blocks, scene).image, *scene.camera, p, scene);
  std::printf("depth p99: %.4f h plain, %.4f h corrected\n", plain.depth_p99_h, corrected.depth_p99_h);
  EXPECT_GT(plain.depth_p99_h, 0.04);
  EXPECT_LT(corrected.depth_p99_h, plain.depth_p99_h / 4);
  // Grazing rays that pass the trilinear spheres but meet the corrected
  // ones are found by the near-miss checks: coverage improves too.
  std::printf("mismatched pixels: %lld plain, %lld corrected\n", static_cast<long long>(plain.mismatched_pixels),
              static_cast<long long>(corrected.mismatched_pixels));
  EXPECT_LT(corrected.mismatched_pixels, plain.mismatched_pixels / 2);
  EXPECT_LE(corrected.normal_p99_deg, plain.normal_p99_deg * 1.05);
}
