// Every compiled backend at every test batch size against the scalar backend
// at one lane, on seeded random and analytic fields: pixels and counters;
// and the slice kernel's samples, lane by lane.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "march_cases.hpp"
#include "vismo/render.hpp"
#include "vismo/scene.hpp"

namespace {

using vismo::Backend;
using vismo_test::CaseSpec;
using vismo_test::MarchCase;
using vismo_test::MarchResult;

const vismo::detail::BackendEntry& scalar() { return *vismo::detail::find_backend(Backend::scalar); }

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
  const vismo::detail::BackendEntry* backend = vismo::detail::find_backend(id);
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

// Points inside the grid, on its faces and outside it (samples clamp to the
// nearest cell), for a float and a double copy of one random field; lists of
// several lengths so that partial vectors at the end are covered.
template <class T>
void expect_samples_match_scalar(const vismo::detail::BackendEntry& backend,
                                 vismo::detail::SamplePoints<T> (vismo::detail::BackendEntry::*kernel)) {
  const vismo::Dims3 dims{13, 9, 7};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-2.0, 3.0);
  std::vector<T> data(static_cast<std::size_t>(dims.x * dims.y * dims.z));
  for (T& v : data) v = static_cast<T>(value(rng));
  const vismo::FieldView<T> view(data.data(), dims, {0, 0, 0}, {0.1, 0.2, 0.3}, {}, "random");
  const vismo::GridAccess<T> grid = vismo::make_grid_access(view);
  for (std::size_t count : {std::size_t{16}, std::size_t{48}, std::size_t{272}}) {
    std::uniform_real_distribution<float> coord(-1.5f, 14.0f);
    std::vector<float> x(count), y(count), z(count), want(count), got(count);
    for (std::size_t i = 0; i < count; ++i) {
      x[i] = coord(rng);
      y[i] = coord(rng) * 0.6f;
      z[i] = i % 5 == 0 ? 6.0f : coord(rng) * 0.45f;  // some on the last face
    }
    (scalar().*kernel)(grid, x.data(), y.data(), z.data(), count, want.data());
    (backend.*kernel)(grid, x.data(), y.data(), z.data(), count, got.data());
    for (std::size_t i = 0; i < count; ++i) {
      ASSERT_TRUE(std::isfinite(want[i])) << i;
      // FMA (Highway on AVX2 and up) rounds each of the 7 lerps once.
      EXPECT_NEAR(got[i], want[i], 4e-6f * (1.0f + std::fabs(want[i]))) << "point " << i << " of " << count;
    }
  }
}

class SliceKernelDifferential : public ::testing::TestWithParam<Backend> {};

TEST_P(SliceKernelDifferential, SamplesMatchScalarLaneByLane) {
  const vismo::detail::BackendEntry* backend = vismo::detail::find_backend(GetParam());
  if (backend == nullptr) GTEST_SKIP() << vismo::backend_name(GetParam()) << " is not compiled into this build";
  expect_samples_match_scalar<float>(*backend, &vismo::detail::BackendEntry::sample_points_float);
  expect_samples_match_scalar<double>(*backend, &vismo::detail::BackendEntry::sample_points_double);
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
