// The Highway backend once per SIMD target this machine can run (compiled
// with HWY_IS_TEST, one CTest case per target): compaction equals
// RayBatch::remove_finished, and the library's dispatched marcher, ray
// set-up and run search match the scalar backend. (The trilinear lanes:
// test_highway_trilinear.cc.)
#include <fenv.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include "march_cases.hpp"
#include "sphere_renders.hpp"
#include "vismo/detail/active_run_search.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"
#include "vismo/detail/normal_turn_row.hpp"
#include "vismo/detail/visible_gradient_row.hpp"
#include "vismo/field.hpp"
#include "vismo/detail/ray_batch.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tests/backends/test_highway_targets.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "backends/highway/kernel_toggle.h"

#include "backends/highway/lane_ops-inl.h"
#include "hwy/tests/hwy_gtest.h"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {
namespace {

// Every lane of every field, padding included, gets a random bit pattern
// that is a finite float; states are live with probability `live`.
template <std::size_t N>
void randomise(RayBatch<N>& b, double live, std::mt19937& rng) {
  std::uniform_real_distribution<float> any(-100.0f, 100.0f);
  b.for_each_field([&](auto* field) {
    for (std::size_t i = 0; i < RayBatch<N>::kPadded; ++i)
      field[i] = static_cast<std::remove_pointer_t<decltype(field)>>(any(rng));
  });
  std::bernoulli_distribution is_live(live);
  for (std::size_t i = 0; i < RayBatch<N>::kPadded; ++i) b.state[i] = is_live(rng) ? kLaneLive : kLaneFinished;
  b.size = std::uniform_int_distribution<std::size_t>(0, N)(rng);
}

template <std::size_t N>
void expect_same_compaction(std::mt19937& rng) {
  for (double live : {0.0, 0.1, 0.5, 0.94, 1.0}) {
    for (int round = 0; round < 20; ++round) {
      RayBatch<N> expected;
      randomise(expected, live, rng);
      RayBatch<N> got = expected;
      const std::size_t removed_expected = expected.remove_finished();
      const std::size_t removed = HighwayLaneOps::remove_finished(got);
      ASSERT_EQ(removed, removed_expected) << "N = " << N;
      ASSERT_EQ(got.size, expected.size);
      std::vector<const void*> want_fields;
      expected.for_each_field([&](auto* field) { want_fields.push_back(field); });
      std::size_t f = 0;
      got.for_each_field([&](auto* field) {
        EXPECT_EQ(std::memcmp(field, want_fields[f], got.size * sizeof(*field)), 0)
            << "field " << f << " differs, N = " << N << ", size " << got.size;
        ++f;
      });
    }
  }
}

void RemoveFinishedEqualsScalar() {
  std::mt19937 rng(3);
  expect_same_compaction<1>(rng);
  expect_same_compaction<3>(rng);
  expect_same_compaction<16>(rng);
  expect_same_compaction<255>(rng);
  expect_same_compaction<256>(rng);
}

// The lane list that the block-skipping kernel builds with the same policy op.
void StoreLaneIndicesListsSetLanes() {
  using O = HighwayLaneOps;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> any(-1.0f, 1.0f);
  alignas(64) float a[O::kLanes], b[O::kLanes];
  for (int round = 0; round < 200; ++round) {
    for (std::size_t l = 0; l < O::kLanes; ++l) {
      a[l] = any(rng);
      b[l] = round % 3 == 0 ? -2.0f : any(rng);  // also masks with no lane set
    }
    const std::int32_t first = static_cast<std::int32_t>(round * O::kLanes);
    std::int32_t got[O::kLanes];
    const std::size_t count = O::store_lane_indices(O::lt(O::load(b), O::load(a)), first, got);
    std::vector<std::int32_t> want;
    for (std::size_t l = 0; l < O::kLanes; ++l)
      if (b[l] < a[l]) want.push_back(first + static_cast<std::int32_t>(l));
    ASSERT_EQ(count, want.size());
    for (std::size_t k = 0; k < count; ++k) EXPECT_EQ(got[k], want[k]);
  }
}

// The transfer function's row fetch: every lane its own row's 4 pairs,
// rows repeated and in any order, as the scalar reference reads them.
void GatherRowPairsMatchesScalar() {
  using O = HighwayLaneOps;
  constexpr int kRows = 37;
  std::vector<float> rows(kRows * 8);
  for (std::size_t k = 0; k < rows.size(); ++k) rows[k] = static_cast<float>(k) + 0.25f;
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::int32_t> any_row(0, kRows - 1);
  for (int round = 0; round < 100; ++round) {
    alignas(64) std::int32_t row[O::kLanes];
    for (std::size_t l = 0; l < O::kLanes; ++l) row[l] = round == 0 ? kRows - 1 : any_row(rng);
    O::F even[4], odd[4];
    O::gather_row_pairs(rows.data(), O::load(row), even, odd);
    for (int p = 0; p < 4; ++p) {
      alignas(64) float got_even[O::kLanes], got_odd[O::kLanes];
      O::store(even[p], got_even);
      O::store(odd[p], got_odd);
      for (std::size_t l = 0; l < O::kLanes; ++l) {
        ::vismo::detail::ScalarLaneOps::F want_even[4], want_odd[4];
        ::vismo::detail::ScalarLaneOps::gather_row_pairs(rows.data(), row[l], want_even, want_odd);
        ASSERT_EQ(got_even[l], want_even[p]) << "pair " << p << ", lane " << l << ", row " << row[l];
        ASSERT_EQ(got_odd[l], want_odd[p]) << "pair " << p << ", lane " << l << ", row " << row[l];
      }
    }
  }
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
HWY_EXPORT_AND_TEST_P(HighwayTargets, RemoveFinishedEqualsScalar);
HWY_EXPORT_AND_TEST_P(HighwayTargets, StoreLaneIndicesListsSetLanes);
HWY_EXPORT_AND_TEST_P(HighwayTargets, GatherRowPairsMatchesScalar);

// Targets whose MulAdd is a fused multiply-add; the others must reproduce
// the scalar backend bit for bit.
bool fused(std::int64_t target) { return (target & (HWY_AVX2 | HWY_AVX3 | HWY_AVX3_DL)) != 0; }

const detail::BackendOps& highway() { return *detail::find_backend(Backend::highway); }

// The library's own dispatch follows the target under test
// (SetSupportedTargetsForTest), so this runs the shipped code per target.
TEST_P(HighwayTargets, LibraryDispatchesToTargetUnderTest) {
  EXPECT_EQ(highway().simd_target(), hwy::TargetName(GetParam()));
}

TEST_P(HighwayTargets, MarchMatchesScalarAtEveryBatchSize) {
  const detail::BackendOps& scalar = *detail::find_backend(Backend::scalar);
  for (const vismo_test::CaseSpec& spec : vismo_test::all_case_specs()) {
    SCOPED_TRACE(vismo_test::case_name(spec));
    const vismo_test::MarchCase problem = vismo_test::make_case(spec);
    const vismo_test::MarchResult ref = vismo_test::march(scalar, 1, problem);
    for (int batch : vismo_test::kTestBatchSizes) {
      SCOPED_TRACE("N = " + std::to_string(batch));
      const vismo_test::MarchResult got = vismo_test::march(highway(), batch, problem);
      if (fused(GetParam())) {
        vismo_test::expect_close_to_reference(problem, ref, got);
      } else {
        EXPECT_EQ(got.depth, ref.depth);
        EXPECT_EQ(got.rgba, ref.rgba);
        EXPECT_EQ(got.normals, ref.normals);
      }
      vismo_test::expect_consistent_counters(got.counters, batch, problem.rays);
    }
  }
}

// Hits resolve O::kLanes at a time: every refinement and normal mode, on
// fields whose samples land exactly on the level or whose gradients vanish
// where the target rounds as the scalar backend does.
TEST_P(HighwayTargets, EveryModeMatchesScalar) {
  const detail::BackendOps& scalar = *detail::find_backend(Backend::scalar);
  const bool exact = !fused(GetParam());
  for (int batch : vismo_test::kTestBatchSizes) {
    SCOPED_TRACE("N = " + std::to_string(batch));
    vismo_test::expect_modes_match(scalar, highway(), batch, exact, vismo_test::mode_case_specs(exact));
  }
}

// Camera views for the ray set-up tests: axis-aligned views (odd sizes put
// a pixel centre on the axis, so direction components are exactly zero), a
// camera inside the box, boxes far from the origin, orthographic rays; the
// images reach past the boxes, so some rays miss.
struct SetupView {
  Camera camera;
  Box3 box;
  int width, height;
};

std::vector<SetupView> setup_views() {
  const Box3 unit{{0, 0, 0}, {1, 1, 1}};
  const Box3 far_box{{1e6, -3e5, 2e4}, {1e6 + 2, -3e5 + 1, 2e4 + 1}};
  return {
      {Camera::perspective({1, 0.5, 2.9}, {1, 0.5, 0.5}, {0, 1, 0}, 30.0), Box3{{0, 0, 0}, {2, 1, 1}}, 2048, 1024},
      {Camera::perspective({0.5, 0.5, 3}, {0.5, 0.5, 0.5}, {0, 1, 0}, 40.0), unit, 65, 33},
      {Camera::perspective({2.1, 1.7, 2.3}, {0.5, 0.5, 0.5}, {0, 1, 0}, 30.0), unit, 97, 61},
      {Camera::perspective({0.37, 0.41, 0.52}, {0.5, 0.5, 0.5}, {0, 1, 0}, 60.0), unit, 80, 40},
      {Camera::perspective({1e6 + 1, -3e5 + 0.5, 2e4 + 5}, {1e6 + 1, -3e5 + 0.5, 2e4}, {0, 1, 0}, 30.0), far_box, 129, 65},
      {Camera::perspective({-40.0, 31.0, 57.0}, {0.5, 0.5, 0.5}, {0, 1, 0}, 2.0), unit, 101, 51},
      {Camera::orthographic({0.5, 0.5, 3}, {0.5, 0.5, 0.5}, {0, 1, 0}, 1.5), unit, 33, 17},
  };
}

// Every output of the rays that hit, bit for bit (the others are unset).
void expect_same_rows(const RowRays& ref, const RowRays& got, std::size_t count, int y) {
  for (std::size_t k = 0; k < count; ++k) {
    ASSERT_EQ(got.hit[k], ref.hit[k]) << "pixel " << ref.x[k] << ", " << y;
    if (ref.hit[k] == 0) continue;
    const float got_f[] = {got.ox[k], got.oy[k], got.oz[k], got.dx[k], got.dy[k], got.dz[k], got.t_exit[k], got.dt[k]};
    const float ref_f[] = {ref.ox[k], ref.oy[k], ref.oz[k], ref.dx[k], ref.dy[k], ref.dz[k], ref.t_exit[k], ref.dt[k]};
    ASSERT_EQ(std::memcmp(got_f, ref_f, sizeof(ref_f)), 0) << "pixel " << ref.x[k] << ", " << y;
    ASSERT_EQ(std::memcmp(&got.t_enter[k], &ref.t_enter[k], sizeof(double)), 0) << "pixel " << ref.x[k] << ", " << y;
  }
}

// Runs `check(y, x0, count)` over the rows of `view` (every `row_step`-th)
// in chunks of at most RowRays::kMax pixels.
template <class Check>
void for_each_row_chunk(const SetupView& view, int row_step, const Check& check) {
  for (int y = 0; y < view.height; y += row_step)
    for (int x0 = 0; x0 < view.width; x0 += static_cast<int>(RowRays::kMax))
      check(y, x0, std::min<std::size_t>(RowRays::kMax, static_cast<std::size_t>(view.width - x0)));
}

// The library's SIMD ray-queue set-up gives the reference's bits on every
// target, for every view of setup_views().
TEST_P(HighwayTargets, RowRaySetupEqualsReferenceBitForBit) {
  const RowRaySetup simd = highway().row_ray_setup;
  for (const SetupView& view : setup_views()) {
    const BlockFrame frame{view.box, view.box.lo, {(view.box.hi.x - view.box.lo.x) / 239, 1.0 / 239, 1.0 / 239}};
    for_each_row_chunk(view, 1, [&](int y, int x0, std::size_t count) {
      RowRays ref{}, got{};
      for (std::size_t k = 0; k < count; ++k) ref.x[k] = got.x[k] = x0 + static_cast<int>(k);
      setup_row_rays(view.camera, view.width, view.height, frame, 1.0f, y, count, ref);
      simd(view.camera, view.width, view.height, frame, 1.0f, y, count, got);
      expect_same_rows(ref, got, count, y);
    });
  }
}

// The frames of the blocks of a global grid of 240 cells a side over `domain`
// (the view's box), cut in two per axis, each block with 2 ghost nodes: on a
// periodic axis the ghosts reach past the domain (the domain ends at the
// wrap copy of node 0), elsewhere they stop at its faces.
std::vector<BlockFrame> lattice_frames(const Box3& domain, const bool periodic[3]) {
  constexpr std::int64_t kCells = 240, kGhost = 2;
  std::vector<BlockFrame> frames;
  for (int corner = 0; corner < 8; ++corner) {
    BlockFrame f;
    f.lattice = true;
    f.lattice_steps = true;
    f.domain = domain;
    for (int a = 0; a < 3; ++a) {
      const double h = (domain.hi[a] - domain.lo[a]) / kCells;
      const std::int64_t last = periodic[a] ? kCells : kCells - 1;  // the grid's last node
      const bool high = ((corner >> a) & 1) != 0;
      std::int64_t first = high ? kCells / 2 - kGhost : -kGhost, end = high ? last + kGhost : kCells / 2 + kGhost;
      if (!periodic[a]) {
        first = std::max<std::int64_t>(first, 0);
        end = std::min(end, last);
      }
      f.spacing[a] = h;
      f.origin[a] = domain.lo[a] + static_cast<double>(first) * h;
      f.node_offset[a] = static_cast<double>(first);
      f.box.lo[a] = f.origin[a];
      f.box.hi[a] = domain.lo[a] + static_cast<double>(end) * h;
    }
    frames.push_back(f);
  }
  return frames;
}

// The lattice set-up likewise, for every block of a decomposition of each
// view's box (domain), periodic on no axis, one, or all: blocks whose box
// reaches past the domain, rays entering the block before or after the
// domain, rays that meet one and miss the other.
TEST_P(HighwayTargets, LatticeRowSetupEqualsReferenceBitForBit) {
  const LatticeRowSetup simd = highway().lattice_row_setup;
  const bool periodic_choices[3][3] = {{false, false, false}, {true, false, false}, {true, true, true}};
  int view_index = 0;
  std::size_t misses = 0, late_entries = 0, domain_entries = 0;  // the cases the rows cover
  for (const SetupView& view : setup_views()) {
    const bool* periodic = periodic_choices[view_index++ % 3];
    for (const BlockFrame& frame : lattice_frames(view.box, periodic)) {
      // Every row of the small views, every 16th of the large one.
      for_each_row_chunk(view, view.height > 256 ? 16 : 1, [&](int y, int x0, std::size_t count) {
        RowRays ref{}, got{};
        LatticeRows ref_lattice{}, got_lattice{};
        for (std::size_t k = 0; k < count; ++k) ref.x[k] = got.x[k] = x0 + static_cast<int>(k);
        setup_lattice_rows(view.camera, view.width, view.height, frame, 0.5f, y, count, ref, ref_lattice);
        simd(view.camera, view.width, view.height, frame, 0.5f, y, count, got, got_lattice);
        expect_same_rows(ref, got, count, y);
        for (std::size_t k = 0; k < count; ++k) {
          if (ref.hit[k] == 0) {
            ++misses;
            continue;
          }
          ++(ref_lattice.t_in[k] > 0.0f ? late_entries : domain_entries);
          const float got_f[] = {got_lattice.ox[k], got_lattice.oy[k], got_lattice.oz[k], got_lattice.t_in[k],
                                 got_lattice.t_stop[k]};
          const float ref_f[] = {ref_lattice.ox[k], ref_lattice.oy[k], ref_lattice.oz[k], ref_lattice.t_in[k],
                                 ref_lattice.t_stop[k]};
          ASSERT_EQ(std::memcmp(got_f, ref_f, sizeof(ref_f)), 0) << "pixel " << ref.x[k] << ", " << y;
        }
      });
    }
  }
  EXPECT_GT(misses, 0u);
  EXPECT_GT(late_entries, 0u);    // entering the block after the domain
  EXPECT_GT(domain_entries, 0u);  // at the domain's entry (or a camera inside)
}

// The library's SIMD slice-row set-up gives the reference's bits on every
// target, for every view of setup_views(): planes along an axis (one on a
// face the boxes share, one on the domain's face) and oblique, the view's
// box cut in four boxes (shared faces: the first box owns them), rays that
// meet no slice, slices met outside the boxes behind nearer ones.
TEST_P(HighwayTargets, SliceRowSetupEqualsReferenceBitForBit) {
  const SliceRowSetup simd = highway().slice_row_setup;
  std::size_t misses = 0, later_boxes = 0, per_slice[4] = {};
  for (const SetupView& view : setup_views()) {
    const Box3& b = view.box;
    const Vec3d mid = (b.lo + b.hi) * 0.5;
    const std::vector<SlicePlane> planes = {
        {mid, {0, 0, 1}, 2},
        {Vec3d{mid.x, b.lo.y, mid.z}, {0, 1, 0}, 1},
        {Vec3d{b.hi.x, mid.y, mid.z}, {1, 0, 0}, 0},
        {mid, normalize(Vec3d{0.3, -0.5, 0.8}), -1},
    };
    std::vector<Box3> boxes;
    for (int corner = 0; corner < 4; ++corner) {
      Box3 q = b;
      ((corner & 1) ? q.lo.x : q.hi.x) = mid.x;
      ((corner & 2) ? q.lo.y : q.hi.y) = mid.y;
      boxes.push_back(q);
    }
    const SliceRowScene scene{&view.camera, view.width, view.height, planes.data(), planes.size(), boxes.data(),
                              boxes.size()};
    SliceRowPoints ref, got;
    ref.resize(view.width);
    got.resize(view.width);
    for (int y = 0; y < view.height; y += view.height > 256 ? 16 : 1) {
      setup_slice_row(scene, y, ref);
      simd(scene, y, got);
      for (std::size_t x = 0; x < static_cast<std::size_t>(view.width); ++x) {
        ASSERT_EQ(std::memcmp(&got.t[x], &ref.t[x], sizeof(double)), 0) << "pixel " << x << ", " << y;
        if (ref.t[x] == std::numeric_limits<double>::infinity()) {
          ++misses;
          continue;
        }
        ASSERT_EQ(got.slice[x], ref.slice[x]) << "pixel " << x << ", " << y;
        ASSERT_EQ(got.box[x], ref.box[x]) << "pixel " << x << ", " << y;
        const double got_p[] = {got.x[x], got.y[x], got.z[x]}, ref_p[] = {ref.x[x], ref.y[x], ref.z[x]};
        ASSERT_EQ(std::memcmp(got_p, ref_p, sizeof(ref_p)), 0) << "pixel " << x << ", " << y;
        ++per_slice[ref.slice[x]];
        later_boxes += ref.box[x] > 0 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(misses, 0u);
  EXPECT_GT(later_boxes, 0u);
  for (std::size_t n : per_slice) EXPECT_GT(n, 0u);
}

// The library's SIMD survey rows fold gives the reference's bits on every
// target: row lengths around the vector widths (tails, rows shorter than a
// vector), 1 to 10 rows, random values with signed zeros and ties; an
// infinity and a NaN poison their columns alike.
TEST_P(HighwayTargets, RowsSurveyEqualsReferenceBitForBit) {
  const SurveyRowsFloat simd = highway().survey_rows;
  std::mt19937 rng(29);
  std::uniform_int_distribution<int> pick(-4, 4);
  for (std::size_t nx : {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{16}, std::size_t{17},
                         std::size_t{33}, std::size_t{240}, std::size_t{241}})
    for (std::size_t rows = 1; rows <= 10; ++rows) {
      SCOPED_TRACE("nx " + std::to_string(nx) + " rows " + std::to_string(rows));
      const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(nx) + 3;
      std::vector<float> plane(static_cast<std::size_t>(stride) * rows);
      std::vector<float> ref[3], got[3];
      for (int c = 0; c < 3; ++c) {
        ref[c].assign(nx, c == 0 ? 1.0f : (c == 1 ? -1.0f : 0.0f));
        got[c] = ref[c];
      }
      for (int pass = 0; pass < 2; ++pass) {  // the second folds into what the first left
        // Few distinct values (ties, -0 and +0) so selection order shows.
        for (float& v : plane) v = pick(rng) == 0 ? -0.0f : 0.25f * static_cast<float>(pick(rng));
        if (nx > 5 && pass == 1) {
          plane[static_cast<std::size_t>(stride) * (rows - 1) + 5] = std::numeric_limits<float>::infinity();
          plane[nx - 1] = std::numeric_limits<float>::quiet_NaN();
        }
        for (std::size_t r = 0; r < rows; ++r)
          survey_row_float(plane.data() + static_cast<std::ptrdiff_t>(r) * stride, nx,
                           SurveyColumns{ref[0].data(), ref[1].data(), ref[2].data()});
        simd(plane.data(), stride, rows, nx, SurveyColumns{got[0].data(), got[1].data(), got[2].data()});
      }
      for (int c = 0; c < 2; ++c)
        ASSERT_EQ(std::memcmp(got[c].data(), ref[c].data(), nx * sizeof(float)), 0) << "column array " << c;
      for (std::size_t i = 0; i < nx; ++i) {
        const bool bad = nx > 5 && (i == 5 || i == nx - 1);
        ASSERT_EQ(ref[2][i] != 0.0f, bad) << "reference poison " << i;
        ASSERT_EQ(got[2][i] != 0.0f, bad) << "poison " << i;
      }
      // The same rows bottom up, through a negative stride (a flipped axis).
      const float* last_row = plane.data() + static_cast<std::ptrdiff_t>(rows - 1) * stride;
      for (std::size_t r = 0; r < rows; ++r)
        survey_row_float(last_row - static_cast<std::ptrdiff_t>(r) * stride, nx,
                         SurveyColumns{ref[0].data(), ref[1].data(), ref[2].data()});
      simd(last_row, -stride, rows, nx, SurveyColumns{got[0].data(), got[1].data(), got[2].data()});
      for (int c = 0; c < 2; ++c)
        ASSERT_EQ(std::memcmp(got[c].data(), ref[c].data(), nx * sizeof(float)), 0) << "bottom up, column array " << c;
      // No rows: the columns stay as they are.
      simd(plane.data(), stride, 0, nx, SurveyColumns{got[0].data(), got[1].data(), got[2].data()});
      for (int c = 0; c < 2; ++c)
        ASSERT_EQ(std::memcmp(got[c].data(), ref[c].data(), nx * sizeof(float)), 0) << "no rows, column array " << c;
    }
}

// The library's SIMD neighbour-difference fold gives the reference's
// maxima on every target: boxes from one node wide to wider than a vector,
// at the field's faces (where second differences lose a neighbour) and
// inside, with and without second differences, folding into earlier maxima.
TEST_P(HighwayTargets, BoxDifferencesEqualReferenceBitForBit) {
  const BoxDifferencesFloat simd = highway().box_differences;
  const Dims3 n{41, 7, 6};
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> value(-3.0f, 3.0f);
  std::vector<float> field(static_cast<std::size_t>(n.x * n.y * n.z));
  for (float& v : field) v = value(rng);
  const std::int64_t last[3] = {n.x - 1, n.y - 1, n.z - 1};
  for (int trial = 0; trial < 300; ++trial) {
    DifferenceBox box{};
    for (int axis = 0; axis < 3; ++axis) {
      std::uniform_int_distribution<std::int64_t> pick(0, last[axis]);
      const std::int64_t a = pick(rng), b = pick(rng);
      box.lo[axis] = std::min(a, b);
      box.hi[axis] = std::max(a, b);
      box.last[axis] = last[axis];
    }
    const bool seconds = trial % 2 == 0;
    float ref[6], got[6];
    for (int q = 0; q < 6; ++q) ref[q] = got[q] = trial % 3 == 0 ? 0.5f : 0.0f;
    box_differences_float(field.data(), n.x, n.x * n.y, box, seconds, ref);
    simd(field.data(), n.x, n.x * n.y, box, seconds, got);
    ASSERT_EQ(std::memcmp(got, ref, sizeof(ref)), 0)
        << "box x " << box.lo[0] << ".." << box.hi[0] << " y " << box.lo[1] << ".." << box.hi[1] << " z "
        << box.lo[2] << ".." << box.hi[2];
  }
}

// The rows the SIMD row folds of the automatic step's passes are held to
// their references on: random values with a NaN, infinities, magnitudes
// whose squares overflow float, a -0 and a stretch of equal nodes (where
// gradients vanish); rows around the vector widths (tails, rows shorter
// than a vector) from two starts, neighbours along y and z near, far and
// none (a flat axis), and bounds that take few cells, most, all or none,
// given in double (float_bounds). Every row runs with FE_INVALID,
// FE_DIVBYZERO and FE_OVERFLOW trapping: no fold may raise one.
class RowFoldCases {
 public:
  explicit RowFoldCases(unsigned seed) : field_(static_cast<std::size_t>(3 * kRow * 3)) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> value(-2.0f, 2.0f);
    for (float& v : field_) v = value(rng);
    for (std::ptrdiff_t row = 0; row < 9; ++row)
      for (std::ptrdiff_t x = 120; x < 160; ++x) field_[static_cast<std::size_t>(row * kRow + x)] = 0.5f;
    const float inf = std::numeric_limits<float>::infinity();
    field_[7] = std::numeric_limits<float>::quiet_NaN();
    field_[kRow + 40] = inf;
    field_[3 * kRow + 100] = -inf;
    field_[200] = 3e38f;
    field_[201] = -3e38f;
    field_[kRow + 230] = -0.0f;
  }

  /// check(row, count, sy, sz, lo, hi) for every case, its description
  /// traced.
  template <class Check>
  void for_each(Check check) const {
    const double bounds[][2] = {{-0.1, 0.1}, {-2.0, 2.0}, {0.5, 0.5}, {1.9, 1.95},
                                {5.0, 6.0},  {-3.4e38, 3.4e38}, {0.3, 0.3}};
    const std::ptrdiff_t steps[][2] = {{kRow, 3 * kRow}, {0, 3 * kRow}, {kRow, 0}, {1, kRow}};
    struct ArmedTraps {
      int before = feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
      ~ArmedTraps() { fedisableexcept(FE_ALL_EXCEPT & ~before); }
    } armed;
    for (const auto& [lo, hi] : bounds)
      for (const auto& [sy, sz] : steps)
        for (std::size_t count : {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{8}, std::size_t{15},
                                  std::size_t{16}, std::size_t{17}, std::size_t{33}, std::size_t{239},
                                  std::size_t{290}})
          for (std::size_t first : {std::size_t{0}, std::size_t{3}}) {
            SCOPED_TRACE("bounds " + std::to_string(lo) + ".." + std::to_string(hi) + " steps " +
                         std::to_string(sy) + ", " + std::to_string(sz) + " count " + std::to_string(count) +
                         " from " + std::to_string(first));
            check(field_.data() + first, count, sy, sz, lo, hi);
          }
  }

 private:
  static constexpr std::ptrdiff_t kRow = 300;
  std::vector<float> field_;
};

// The library's SIMD gradient rows give the reference's bits on every
// target (RowFoldCases).
TEST_P(HighwayTargets, VisibleGradientRowEqualsReferenceBitForBit) {
  const VisibleGradientRowFloat simd = highway().visible_gradient_row;
  RowFoldCases(41).for_each([&](const float* row, std::size_t count, std::ptrdiff_t sy, std::ptrdiff_t sz, double lo,
                                double hi) {
    const std::ptrdiff_t step[3] = {1, sy, sz};
    const double want = row_largest_gradient(row, static_cast<std::int64_t>(count), 1, step, lo, hi);
    float lo_f = 0.0f, hi_f = 0.0f;
    const double got = float_bounds(lo, hi, lo_f, hi_f) ? simd(row, count, sy, sz, lo_f, hi_f) : 0.0;
    ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << got << " for " << want;
  });
}

// The library's SIMD rows of the normals' turn give the reference's bits on
// every target (RowFoldCases; the quotient is taken only where defined),
// and most rows' least cosine is one of a cell, not the empty fold's 1.
TEST_P(HighwayTargets, VisibleNormalTurnRowEqualsReferenceBitForBit) {
  const VisibleNormalTurnRowFloat simd = highway().visible_normal_turn_row;
  int turning_rows = 0, rows = 0;
  RowFoldCases(43).for_each([&](const float* row, std::size_t count, std::ptrdiff_t sy, std::ptrdiff_t sz, double lo,
                                double hi) {
    const CellCorners corners(sy, sz);
    const double want = row_least_cosine(row, static_cast<std::int64_t>(count), 1, corners.offset, lo, hi, 1.0);
    float lo_f = 0.0f, hi_f = 0.0f;
    const double got = float_bounds(lo, hi, lo_f, hi_f) ? simd(row, count, sy, sz, lo_f, hi_f) : 1.0;
    ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << got << " for " << want;
    turning_rows += want < 1.0 ? 1 : 0;
    ++rows;
  });
  EXPECT_GT(turning_rows, rows / 3);
}

// The library's SIMD traversal of the active macro cells gives
// next_active_run's bits on every target: random marks (sparse and dense,
// so that searches leap, walk and run on, and runs leap by cubes and
// along active columns), rays from inside and from the
// faces, along axes and grid planes (zero direction components), starting
// exactly on cell faces, empty and reversed intervals, and every query
// count up to a full batch (padding lanes).
TEST_P(HighwayTargets, ActiveRunSearchEqualsNextActiveRunBitForBit) {
  const ActiveRunSearch simd = highway().active_run_search;
  std::mt19937 rng(37);
  const int dims[][3] = {{30, 30, 30}, {1, 1, 1}, {5, 3, 7}, {17, 2, 9}};
  for (const auto& cells : dims)
    for (double density : {0.02, 0.2, 0.7, 0.995}) {
      SCOPED_TRACE("grid " + std::to_string(cells[0]) + "x" + std::to_string(cells[1]) + "x" +
                   std::to_string(cells[2]) + ", density " + std::to_string(density));
      std::bernoulli_distribution mark(density);
      std::vector<std::uint8_t> active(static_cast<std::size_t>(cells[0] * cells[1] * cells[2]));
      for (std::uint8_t& a : active) a = mark(rng) ? 1 : 0;
      const std::vector<std::uint8_t> skip = skip_distances(active, cells, 16);
      const std::vector<std::uint8_t> full = full_distances(active, cells, 16);
      // Column runs along an axis and way that change with the grid.
      const int run_axis = static_cast<int>(active.size() % 3), run_sign = density < 0.1 ? 1 : -1;
      const std::vector<std::uint8_t> columns = column_runs(active, cells, run_axis, run_sign);
      const std::vector<std::uint8_t> wide = wide_column_runs(active, cells, run_axis, run_sign);
      const std::vector<std::uint8_t> active_run = active_column_runs(active, cells, run_axis, run_sign, false);
      const std::vector<std::uint8_t> active_wide = active_column_runs(active, cells, run_axis, run_sign, true);
      std::vector<std::int32_t> words(skip.size());
      pack_skip_words(skip.data(), columns.data(), wide.data(), skip.size(), words.data(), full.data(),
                      active_run.data(), active_wide.data());
      ActiveGrid grid;
      grid.active = active.data();
      grid.skip = skip.data();
      grid.full = full.data();
      grid.column_run = columns.data();
      grid.wide_run = wide.data();
      grid.run_axis = run_axis;
      grid.run_sign = run_sign;
      grid.skip_words = words.data();
      for (int a = 0; a < 3; ++a) grid.cells[a] = cells[a];
      grid.block_size = 8;
      std::uniform_real_distribution<float> unit(0.0f, 1.0f), signed_unit(-1.0f, 1.0f);
      std::uniform_int_distribution<int> pick(0, 7);
      for (int round = 0; round < 60; ++round) {
        const std::size_t count = 1 + static_cast<std::size_t>(round) % RunQueries::kMax;
        RunQueries ref, got;
        for (std::size_t k = 0; k < count; ++k) {
          float o[3], d[3];
          for (int a = 0; a < 3; ++a) {
            const float extent = static_cast<float>(cells[a]) * grid.block_size;
            // On a cell face, on the box's faces, or anywhere inside.
            const int kind = pick(rng);
            o[a] = kind == 0 ? grid.block_size * static_cast<float>(pick(rng) % (cells[a] + 1))
                             : (kind == 1 ? 0.0f : extent * unit(rng));
            d[a] = pick(rng) == 0 ? 0.0f : 40.0f * signed_unit(rng);
          }
          if (pick(rng) == 0) d[0] = d[1] = d[2] = 0.0f;
          float t_exit = pick(rng) == 0 ? 0.0f : 10.0f * unit(rng);
          float t_from = pick(rng) == 0 ? t_exit + 1.0f : (pick(rng) < 2 ? 0.0f : t_exit * unit(rng));
          if (round % 3 == 0) {
            // Along x from a face at a power-of-two speed: face times are
            // exact, and the interval ends on them (ties of t with faces).
            const int a = pick(rng) % 3;
            d[0] = d[1] = d[2] = 0.0f;
            d[a] = (pick(rng) < 4 ? 1.0f : -1.0f) * (pick(rng) < 4 ? 32.0f : 0.5f);
            o[a] = grid.block_size * static_cast<float>(pick(rng) % (cells[a] + 1));
            const auto face_time = [&] {
              return (grid.block_size * static_cast<float>(pick(rng) % (cells[a] + 1)) - o[a]) / d[a];
            };
            t_exit = std::max(0.0f, face_time());
            t_from = pick(rng) < 4 ? 0.0f : std::max(0.0f, face_time());
          }
          ref.set(k, {o[0], o[1], o[2]}, {d[0], d[1], d[2]}, t_from, t_exit);
          got.set(k, {o[0], o[1], o[2]}, {d[0], d[1], d[2]}, t_from, t_exit);
        }
        next_active_runs(grid, count, ref);
        simd(grid, count, got);
        for (std::size_t k = 0; k < count; ++k) {
          ASSERT_EQ(got.found[k], ref.found[k]) << "query " << k << " of round " << round;
          if (ref.found[k] == 0) continue;
          ASSERT_EQ(std::memcmp(&got.t_start[k], &ref.t_start[k], sizeof(float)), 0)
              << "query " << k << ": " << got.t_start[k] << " vs " << ref.t_start[k];
          ASSERT_EQ(std::memcmp(&got.t_end[k], &ref.t_end[k], sizeof(float)), 0)
              << "query " << k << ": " << got.t_end[k] << " vs " << ref.t_end[k];
        }
      }
    }
}

TEST_P(HighwayTargets, SpheresAccurateAndThreadCountInvariant) {
  const vismo_test::SphereScene data;
  for (const char* view : {"front", "oblique"}) {
    SCOPED_TRACE(view);
    const Scene one = data.scene(view, Backend::highway, 1, 256);
    const RenderResult r1 = render_blocks(data.blocks, one);
    const RenderResult r2 = render_blocks(data.blocks, data.scene(view, Backend::highway, 2, 256));
    EXPECT_EQ(r1.stats.simd_target, hwy::TargetName(GetParam()));
    vismo_test::expect_identical(r1.image, r2.image);
    vismo_test::expect_accurate(r1, data, one);
  }
}

}  // namespace
}  // namespace vismo::detail
#endif  // HWY_ONCE
