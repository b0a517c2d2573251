// Every compiled backend at every test batch size against the scalar backend
// at one lane, on seeded random and analytic fields: pixels and counters.
#include <gtest/gtest.h>

#include <map>
#include <tuple>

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

std::string param_name(const ::testing::TestParamInfo<std::tuple<Backend, int>>& info) {
  return std::string(vismo::backend_name(std::get<0>(info.param))) + "_N" + std::to_string(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(AllBackends, BackendDifferential,
                         ::testing::Combine(::testing::Values(Backend::scalar, Backend::ve, Backend::highway),
                                            ::testing::ValuesIn(vismo_test::kTestBatchSizes)),
                         param_name);

}  // namespace
