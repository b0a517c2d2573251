// Every lane of a trilinear sample equals the scalar one, once per SIMD
// target this machine can run (compiled with HWY_IS_TEST, one CTest case per
// target). A file of its own, small, because it is compiled twice: with each
// target's default corner fetch (test_highway_trilinear) and with 64-bit
// pair gathers, the fetch those defaults do not pick on x86
// (test_highway_pair_gathers, VISMO_HWY_CORNER_FETCH=2; lane_ops-inl.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <type_traits>
#include <vector>

#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"
#include "vismo/field.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tests/backends/test_highway_trilinear.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "backends/highway/kernel_toggle.h"

#include "backends/highway/lane_ops-inl.h"
#include "hwy/tests/hwy_gtest.h"
#include "vismo/detail/kernels/trilinear.hpp"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {
namespace {

// ScalarLaneOps with one rounding per multiply-add, as a hardware FMA does.
struct FusedScalarLaneOps : ScalarLaneOps {
  static F mul_add(F a, F b, F c) { return std::fma(a, b, c); }
};

// The scalar code that must give the same bits as this target's vectors.
using ReferenceOps = std::conditional_t<HighwayLaneOps::kFusedMulAdd, FusedScalarLaneOps, ScalarLaneOps>;

template <class T>
void expect_every_lane_equal(const FieldView<T>& field, std::mt19937& rng) {
  using O = HighwayLaneOps;
  const GridAccess<T> grid = make_grid_access(field);
  const Dims3 n = field.dims();
  const double ghost = field.ghost();
  alignas(64) float p[3][O::kLanes];
  alignas(64) float got[O::kLanes];
  for (int round = 0; round < 400; ++round) {
    for (int axis = 0; axis < 3; ++axis) {
      // Beyond the grid too (clamped cells extrapolate), and on integer
      // positions, where floor() and the clamp decide the cell.
      std::uniform_real_distribution<float> coordinate(static_cast<float>(-ghost - 2.0),
                                                       static_cast<float>(n[axis] - 1 + ghost + 2.0));
      for (std::size_t l = 0; l < O::kLanes; ++l) {
        const float x = coordinate(rng);
        p[axis][l] = round % 4 == 0 ? std::round(x) : x;
      }
    }
    O::store(trilinear<O>(grid, O::load(p[0]), O::load(p[1]), O::load(p[2])), got);
    for (std::size_t l = 0; l < O::kLanes; ++l) {
      const float want = trilinear<ReferenceOps>(grid, p[0][l], p[1][l], p[2][l]);
      ASSERT_EQ(got[l], want) << "lane " << l << " of " << O::kLanes << " at (" << p[0][l] << ", " << p[1][l]
                              << ", " << p[2][l] << ") in " << field.name();
    }
  }
}

void TrilinearEqualsScalarOnEveryLane() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-3.0, 3.0);
  const Dims3 dims{9, 7, 6};
  constexpr int kGhost = 1;
  const std::int64_t ax = dims.x + 2, ay = dims.y + 2, az = dims.z + 2;
  std::vector<double> doubles(static_cast<std::size_t>(ax * ay * az));
  for (double& v : doubles) v = value(rng);
  const std::vector<float> floats(doubles.begin(), doubles.end());
  // x contiguous (pair gathers on AVX2/AVX-512), z fastest (one gather per
  // corner), and doubles (gathered in halves, rounded to float).
  expect_every_lane_equal(FieldView<float>(floats.data(), dims, {0, 0, 0}, {1, 1, 1}, {kGhost, {}}, "x-fastest"),
                          rng);
  expect_every_lane_equal(
      FieldView<float>(floats.data(), dims, {0, 0, 0}, {1, 1, 1}, {kGhost, {az * ay, az, 1}}, "z-fastest"), rng);
  expect_every_lane_equal(FieldView<double>(doubles.data(), dims, {0, 0, 0}, {1, 1, 1}, {kGhost, {}}, "double"),
                          rng);
}

}  // namespace
}  // namespace HWY_NAMESPACE
}  // namespace vismo::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vismo::detail {
namespace {

class HighwayTargets : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(HighwayTargets);
HWY_EXPORT_AND_TEST_P(HighwayTargets, TrilinearEqualsScalarOnEveryLane);

}  // namespace
}  // namespace vismo::detail
#endif  // HWY_ONCE
