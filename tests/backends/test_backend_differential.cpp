// Every compiled backend at every test batch size against the scalar backend
// at one lane, on seeded random and analytic fields: pixels and counters;
// the slice kernel's samples, lane by lane; and the kernel's hit resolution
// across lanes against its one-lane-at-a-time path.
#include <gtest/gtest.h>

#include <cfenv>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <tuple>
#include <type_traits>
#include <vector>

#include "march_cases.hpp"
#include "vismo/detail/kernels/isosurface.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"
#include "vismo/detail/marcher.hpp"
#include "vismo/render.hpp"
#include "vismo/scene.hpp"

namespace {

using vismo::Backend;
using vismo_test::CaseSpec;
using vismo_test::MarchCase;
using vismo_test::MarchResult;

const vismo::detail::BackendOps& scalar() { return *vismo::detail::find_backend(Backend::scalar); }

struct Reference {
  MarchCase problem;
  MarchResult result;
};

// The scalar one-lane result of each case, computed once.
const Reference& reference(const CaseSpec& spec) {
  static std::map<std::uint32_t, Reference> cache;
  auto it = cache.find(spec.seed);
  if (it == cache.end()) {
    Reference r{vismo_test::make_case(spec), {}};
    r.result = vismo_test::march(scalar(), 1, r.problem);
    it = cache.emplace(spec.seed, std::move(r)).first;
  }
  return it->second;
}

class BackendDifferential : public ::testing::TestWithParam<std::tuple<Backend, int>> {};

TEST_P(BackendDifferential, SameHitsAsScalarOneLane) {
  const auto [id, batch] = GetParam();
  const vismo::detail::BackendOps* backend = vismo::detail::find_backend(id);
  if (backend == nullptr) GTEST_SKIP() << vismo::backend_name(id) << " is not compiled into this build";
  // Highway with FMA rounds differently from scalar code; the others run the
  // scalar arithmetic in the same order, so they must agree bit for bit.
  const bool exact = id != Backend::highway;
  for (const CaseSpec& spec : vismo_test::all_case_specs()) {
    SCOPED_TRACE(vismo_test::case_name(spec));
    const Reference& ref = reference(spec);
    ASSERT_GT(ref.problem.rays, 100u);
    ASSERT_GT(ref.result.counters.hits, 10u);
    const MarchResult got = vismo_test::march(*backend, batch, ref.problem);
    if (exact) {
      EXPECT_EQ(got.depth, ref.result.depth);
      EXPECT_EQ(got.rgba, ref.result.rgba);
      EXPECT_EQ(got.normals, ref.result.normals);
      EXPECT_EQ(got.counters.lane_steps, ref.result.counters.lane_steps);
      EXPECT_EQ(got.counters.samples, ref.result.counters.samples);
      EXPECT_EQ(got.counters.hits, ref.result.counters.hits);
    } else {
      vismo_test::expect_close_to_reference(ref.problem, ref.result, got);
    }
    vismo_test::expect_consistent_counters(got.counters, batch, ref.problem.rays);
  }
}

// The cases above run the default modes only. Highway is checked bit for
// bit per target in test_highway_targets.cc; here its dispatched target may
// fuse multiply-adds, so it runs the smooth fields within tolerances.
TEST_P(BackendDifferential, SameHitsAsScalarOneLaneInEveryMode) {
  const auto [id, batch] = GetParam();
  const vismo::detail::BackendOps* backend = vismo::detail::find_backend(id);
  if (backend == nullptr) GTEST_SKIP() << vismo::backend_name(id) << " is not compiled into this build";
  const bool exact = id != Backend::highway;
  vismo_test::expect_modes_match(scalar(), *backend, batch, exact, vismo_test::mode_case_specs(exact));
}

// Marches every chunk of `problem` step by step with batches of `capacity`
// rays (in the default storage, as the marchers hold them) and
// resolves each step's events twice: with resolve_events (single crossings
// as vectors) and lane by lane with the scalar path (refine and shade each
// crossing, then finish or advance). Batches, pixels and counters must
// agree bit for bit, so the vector path is the scalar algorithm, not only
// the same results on every backend.
template <class T>
void expect_list_resolution_equals_lane_by_lane(const MarchCase& problem,
                                                const vismo::detail::GridAccess<T>& grid,
                                                std::size_t capacity) {
  constexpr std::size_t N = vismo::detail::kDefaultBatchSize;
  using S = vismo::detail::ScalarLaneOps;
  const std::size_t pixels =
      static_cast<std::size_t>(problem.width) * static_cast<std::size_t>(problem.height);
  std::vector<float> rgba[2], depth[2], normals[2];
  vismo::detail::PixelSink sink[2];
  for (int k = 0; k < 2; ++k) {
    rgba[k].assign(4 * pixels, 0.0f);
    depth[k].assign(pixels, std::numeric_limits<float>::infinity());
    normals[k].assign(3 * pixels, 0.0f);
    sink[k] = {rgba[k].data(), depth[k].data(), normals[k].data()};
  }
  vismo::detail::MarchCounters listed, lane_by_lane;
  auto batch = std::make_unique<vismo::detail::RayBatch<N>>();
  auto copy = std::make_unique<vismo::detail::RayBatch<N>>();
  auto single = std::make_unique<vismo::detail::kernels::HitList<N>>();  // zeroed, as IsoSteps keeps it
  batch->capacity = capacity;
  for (const vismo::detail::RayQueue& queue : problem.chunks) {
    std::size_t next = 0;
    batch->refill(queue, next);
    while (batch->size > 0) {
      vismo::detail::kernels::iso_step<S, false, false>(grid, problem.iso, problem.active.max_difference, 0.0f, *batch);
      *copy = *batch;
      vismo::detail::kernels::resolve_events<S>(grid, problem.active, problem.iso, *batch, *single, sink[0], listed);
      for (std::size_t e = 0; e < copy->event_count; ++e) {
        const std::size_t i = static_cast<std::size_t>(copy->event_lane[e]);
        if (copy->state[i] != vismo::detail::kLaneLive) continue;
        vismo::detail::kernels::resolve_lane_crossings<S>(grid, problem.iso, *copy, i, lane_by_lane);
        vismo::detail::kernels::finish_or_advance(problem.active, problem.iso, *copy, i, copy->dt[i], sink[1]);
      }
      std::vector<const void*> want;
      copy->for_each_field([&](auto* field) { want.push_back(field); });
      std::size_t f = 0;
      batch->for_each_field([&](auto* field) {
        ASSERT_EQ(std::memcmp(field, want[f], batch->size * sizeof(*field)), 0) << "batch field " << f;
        ++f;
      });
      batch->remove_finished();
      batch->refill(queue, next);
    }
  }
  EXPECT_EQ(rgba[0], rgba[1]);
  EXPECT_EQ(depth[0], depth[1]);
  EXPECT_EQ(normals[0], normals[1]);
  EXPECT_EQ(listed.samples, lane_by_lane.samples);
  EXPECT_EQ(listed.hits, lane_by_lane.hits);
}

TEST(HitResolution, ListedHitsResolveAsLaneByLaneInEveryMode) {
  for (const CaseSpec& spec : vismo_test::mode_case_specs(true)) {
    MarchCase problem = vismo_test::make_case(spec);
    for (int refinement = 0; refinement < vismo::detail::kExactRefinement; ++refinement)
      for (int normals = 0; normals < 3; ++normals) {
        SCOPED_TRACE(vismo_test::case_name(spec) + " refinement " + std::to_string(refinement) + " normals " +
                     std::to_string(normals));
        problem.iso.refinement = refinement;
        problem.iso.normals = normals;
        problem.iso.refine_iterations = 4;
        std::visit(
            [&](const auto& view) {
              const auto grid = vismo::detail::make_grid_access(view);
              expect_list_resolution_equals_lane_by_lane(problem, grid, 3);
              expect_list_resolution_equals_lane_by_lane(problem, grid, 256);
            },
            problem.field);
      }
  }
}

// Points inside the grid, on its faces and outside it (samples clamp to the
// nearest cell), for a float and a double copy of one random field; lists of
// several lengths so that partial vectors at the end are covered.
// A backend's samples of a grid of T: the double kernel, or the float one
// with its check (which these values pass).
template <class T>
void sample_points(const vismo::detail::BackendOps& backend, const vismo::detail::GridAccess<T>& grid,
                   const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z,
                   std::vector<float>& out) {
  if constexpr (std::is_same_v<T, float>)
    ASSERT_TRUE(backend.sample_points_float(grid, x.data(), y.data(), z.data(), x.size(), 1e30f, out.data()));
  else
    backend.sample_points_double(grid, x.data(), y.data(), z.data(), x.size(), out.data());
}

template <class T>
void expect_samples_match_scalar(const vismo::detail::BackendOps& backend) {
  const vismo::Dims3 dims{13, 9, 7};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-2.0, 3.0);
  std::vector<T> data(static_cast<std::size_t>(dims.x * dims.y * dims.z));
  for (T& v : data) v = static_cast<T>(value(rng));
  const vismo::FieldView<T> view(data.data(), dims, {0, 0, 0}, {0.1, 0.2, 0.3}, {}, "random");
  const vismo::detail::GridAccess<T> grid = vismo::detail::make_grid_access(view);
  for (std::size_t count : {std::size_t{16}, std::size_t{48}, std::size_t{272}}) {
    std::uniform_real_distribution<float> coord(-1.5f, 14.0f);
    std::vector<float> x(count), y(count), z(count), want(count), got(count);
    for (std::size_t i = 0; i < count; ++i) {
      x[i] = coord(rng);
      y[i] = coord(rng) * 0.6f;
      z[i] = i % 5 == 0 ? 6.0f : coord(rng) * 0.45f;  // some on the last face
    }
    sample_points(scalar(), grid, x, y, z, want);
    sample_points(backend, grid, x, y, z, got);
    for (std::size_t i = 0; i < count; ++i) {
      ASSERT_TRUE(std::isfinite(want[i])) << i;
      // FMA (Highway on AVX2 and up) rounds each of the 7 lerps once.
      EXPECT_NEAR(got[i], want[i], 4e-6f * (1.0f + std::fabs(want[i]))) << "point " << i << " of " << count;
    }
  }
}

class SliceKernelDifferential : public ::testing::TestWithParam<Backend> {};

TEST_P(SliceKernelDifferential, SamplesMatchScalarLaneByLane) {
  const vismo::detail::BackendOps* backend = vismo::detail::find_backend(GetParam());
  if (backend == nullptr) GTEST_SKIP() << vismo::backend_name(GetParam()) << " is not compiled into this build";
  expect_samples_match_scalar<float>(*backend);
  expect_samples_match_scalar<double>(*backend);
}

// The float kernel's check: a NaN, an infinity or a value beyond the bound
// at one corner of one point's cell fails the list, whichever lane holds
// it, a value at the bound passes, and nothing raises a floating-point
// exception either way.
TEST_P(SliceKernelDifferential, FloatSamplesRefuseCellsBeyondTheBoundRaisingNothing) {
  const vismo::detail::BackendOps* backend = vismo::detail::find_backend(GetParam());
  if (backend == nullptr) GTEST_SKIP() << vismo::backend_name(GetParam()) << " is not compiled into this build";
  const vismo::Dims3 dims{9, 5, 4};
  constexpr float kBound = 1e30f;
  constexpr std::size_t kCount = 48;
  const float bad_values[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity(), std::nextafter(kBound, 2 * kBound), -3e38f};
  for (float bad : bad_values)
    for (std::size_t lane : {std::size_t{0}, std::size_t{5}, std::size_t{47}}) {
      std::vector<float> data(static_cast<std::size_t>(dims.x * dims.y * dims.z), 1.0f);
      data[static_cast<std::size_t>(3 + dims.x * (2 + dims.y * 1))] = bad;  // node (3, 2, 1)
      const vismo::FieldView<float> view(data.data(), dims, {0, 0, 0}, {1, 1, 1}, {}, "f");
      const auto grid = vismo::detail::make_grid_access(view);
      std::vector<float> x(kCount, 0.5f), y(kCount, 0.5f), z(kCount, 0.5f), out(kCount);
      // Lane `lane` in cell (2, 1, 1), whose corner (1, 1, 0) is the node.
      x[lane] = 2.5f;
      y[lane] = 1.5f;
      z[lane] = 1.5f;
      std::feclearexcept(FE_ALL_EXCEPT);
      EXPECT_FALSE(backend->sample_points_float(grid, x.data(), y.data(), z.data(), kCount, kBound, out.data()))
          << bad << " at lane " << lane;
      EXPECT_EQ(std::fetestexcept(FE_INVALID | FE_OVERFLOW | FE_DIVBYZERO), 0) << bad << " at lane " << lane;
      data[static_cast<std::size_t>(3 + dims.x * (2 + dims.y * 1))] = -kBound;
      EXPECT_TRUE(backend->sample_points_float(grid, x.data(), y.data(), z.data(), kCount, kBound, out.data()));
      x[lane] = 0.5f;  // the cell no longer holds the node
      data[static_cast<std::size_t>(3 + dims.x * (2 + dims.y * 1))] = bad;
      EXPECT_TRUE(backend->sample_points_float(grid, x.data(), y.data(), z.data(), kCount, kBound, out.data()));
    }
}

std::string backend_param_name(const ::testing::TestParamInfo<Backend>& info) {
  return vismo::backend_name(info.param);
}

INSTANTIATE_TEST_SUITE_P(AllBackends, SliceKernelDifferential,
                         ::testing::Values(Backend::scalar, Backend::ve, Backend::highway), backend_param_name);

std::string param_name(const ::testing::TestParamInfo<std::tuple<Backend, int>>& info) {
  return std::string(vismo::backend_name(std::get<0>(info.param))) + "_N" + std::to_string(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(AllBackends, BackendDifferential,
                         ::testing::Combine(::testing::Values(Backend::scalar, Backend::ve, Backend::highway),
                                            ::testing::ValuesIn(vismo_test::kTestBatchSizes)),
                         param_name);

}  // namespace
