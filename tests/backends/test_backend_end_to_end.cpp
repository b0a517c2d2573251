// Every compiled backend renders the sphere dataset through the public API:
// accurate against the analytic spheres, the same bits on 1 and 2 threads,
// close to the scalar image, with counters that add up.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "sphere_renders.hpp"
#include "vismo/detail/ray_batch.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace {

using vismo::Backend;

bool compiled(Backend b) {
  for (Backend a : vismo::available_backends())
    if (a == b) return true;
  return false;
}

class BackendEndToEnd : public ::testing::TestWithParam<std::tuple<Backend, std::string, int>> {
 protected:
  static const vismo_test::SphereScene& data() {
    static const vismo_test::SphereScene d;
    return d;
  }
};

TEST_P(BackendEndToEnd, AccurateAndThreadCountInvariant) {
  const auto [backend, view, batch] = GetParam();
  if (!compiled(backend)) GTEST_SKIP() << vismo::backend_name(backend) << " is not compiled into this build";
  const vismo::Scene one = data().scene(view, backend, 1, batch);
  const vismo::Scene two = data().scene(view, backend, 2, batch);
  const vismo::RenderResult r1 = vismo::render_blocks(data().blocks, one);
  const vismo::RenderResult r2 = vismo::render_blocks(data().blocks, two);
  EXPECT_EQ(r1.stats.backend, vismo::backend_name(backend));
  EXPECT_EQ(r2.stats.threads, 2);
  vismo_test::expect_identical(r1.image, r2.image);
  vismo_test::expect_accurate(r1, data(), one);

  // Counters: the same rays whatever the thread count; live lanes within the batch.
  EXPECT_EQ(r1.stats.rays_queued, r2.stats.rays_queued);
  EXPECT_EQ(r1.stats.hits, r2.stats.hits);
  EXPECT_EQ(r1.stats.lane_steps, r2.stats.lane_steps);
  EXPECT_GT(r1.stats.avg_live_lanes(), 0.0);
  EXPECT_LE(r1.stats.avg_live_lanes(), static_cast<double>(batch));
  EXPECT_GT(r1.stats.stages.compaction, 0.0);
  if (backend == Backend::highway) {
    EXPECT_NE(r1.stats.simd_target, "none");
  }

  // Against the scalar backend: the same rays queued and lanes stepped
  // (queues do not depend on the backend; each ray takes the same steps).
  const vismo::RenderResult ref = vismo::render_blocks(data().blocks, data().scene(view, Backend::scalar, 1, batch));
  EXPECT_EQ(r1.stats.rays_queued, ref.stats.rays_queued);
  std::size_t coverage_mismatches = 0;
  for (std::size_t p = 0; p < ref.image.pixel_count(); ++p)
    coverage_mismatches += std::isfinite(ref.image.depth()[p]) != std::isfinite(r1.image.depth()[p]) ? 1 : 0;
  EXPECT_LE(coverage_mismatches, 2u);

  // The searches for runs: the same work whatever the thread count, at
  // least one search per queued ray (its first run), and about the scalar
  // backend's (the queue's searches are the same; restarts follow the few
  // hits that differ). The SIMD search, which every backend uses where the
  // build has Highway, counts its walk's steps, with 1 to kMaxSimdLanes live
  // lanes each (how many steps depends on how the threads group the
  // searches, the lanes stepped do not).
  const vismo::WalkCounters& w1 = r1.stats.walk;
  EXPECT_EQ(w1.queries, r2.stats.walk.queries);
  EXPECT_EQ(w1.lane_steps, r2.stats.walk.lane_steps);
  EXPECT_GE(w1.queries, r1.stats.rays_queued);
  EXPECT_NEAR(static_cast<double>(w1.queries), static_cast<double>(ref.stats.walk.queries),
              2.0 + 1e-3 * static_cast<double>(ref.stats.walk.queries));
  if (compiled(Backend::highway)) {
    EXPECT_GT(w1.vector_steps, 0u);
    EXPECT_GE(w1.lane_steps, w1.vector_steps);
    EXPECT_LE(w1.lane_steps, vismo::detail::kMaxSimdLanes * w1.vector_steps);
  } else {
    EXPECT_EQ(w1.vector_steps, 0u);
    EXPECT_EQ(w1.lane_steps, 0u);
  }
}

std::string param_name(const ::testing::TestParamInfo<std::tuple<Backend, std::string, int>>& info) {
  return std::string(vismo::backend_name(std::get<0>(info.param))) + "_" + std::get<1>(info.param) + "_N" +
         std::to_string(std::get<2>(info.param));
}

INSTANTIATE_TEST_SUITE_P(AllBackends, BackendEndToEnd,
                         ::testing::Combine(::testing::Values(Backend::scalar, Backend::ve, Backend::highway),
                                            ::testing::Values("front", "oblique", "inside"),
                                            ::testing::Values(3, 256)),
                         param_name);

// The queue holds one ray per pixel whose ray meets a block, skipping pixels
// already opaque: at least the pixels that meet the first block's box.
TEST(BackendCounters, RaysQueuedCountsRaysThatMeetABlock) {
  const vismo_test::SphereScene d;
  vismo::Scene scene = d.scene("front", Backend::automatic, 1, 256);
  scene.options.block_size = 0;  // one macro cell per block: every ray that meets a box is queued
  const vismo::RenderResult r = vismo::render_blocks(d.blocks, scene);
  scene.options.block_size = 8;  // skipping queues only rays that meet an active macro cell
  const vismo::RenderResult skipping = vismo::render_blocks(d.blocks, scene);
  std::uint64_t meeting = 0;
  for (const vismo::AnyField& block : d.blocks)
    for (int y = 0; y < scene.height; ++y)
      for (int x = 0; x < scene.width; ++x) {
        double t0, t1;
        meeting += vismo::detail::intersect_box(scene.camera->ray(x + 0.5, y + 0.5, scene.width, scene.height),
                                        vismo::field_bounds(block), t0, t1)
                       ? 1
                       : 0;
      }
  // Side by side blocks in the front view: no ray meets both, nothing is skipped.
  EXPECT_EQ(r.stats.rays_queued, meeting);
  EXPECT_LT(skipping.stats.rays_queued, meeting);
  EXPECT_GT(skipping.stats.rays_queued, 0u);
}

}  // namespace
