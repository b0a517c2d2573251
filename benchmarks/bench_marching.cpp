// Samples per second of the marching kernels per backend and batch size N
// (the isosurface step, BM_March, and the volume step alone, BM_MarchVolume:
// the default translucent bump of `synthetic_spheres --volume`, with the
// trapezoidal rule, BM_MarchVolume, and pre-integrated, the default for
// volumes, BM_MarchVolumePreintegrated; steps of one voxel), and what
// compaction costs per ray, on the rays of the paper's front view through one
// block of the 2-sphere dataset (one thread).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "backends.hpp"
#include "mixed_scene.hpp"
#include "spheres.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/marcher.hpp"
#include "vismo/detail/block_table.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "vismo/render.hpp"
#include "vismo/scene.hpp"
#include "vismo/detail/ticks.hpp"

namespace {

// 1024x512 keeps one iteration of the scalar backend near a second; the
// rays and their per-ray work are those of the 2048x1024 paper scene.
constexpr int kWidth = 2048;
constexpr int kHeight = 1024;

struct Workload {
  vismo::spheres::Params params;
  std::vector<float> values;
  vismo::FieldView<float> block;
  vismo::detail::SceneGrids<float> grids;
  vismo::detail::IsoParams iso;
  vismo::detail::SceneParams params_of_march;
  // The volume of `synthetic_spheres --volume` (Gaussian extinction bump at
  // 1.0, width 0.1, peak 6 per world unit), planned as the renderer plans it.
  vismo::detail::ScenePlan volume_plan;
  vismo::detail::ScenePlan preintegrated_plan;
  std::vector<vismo::detail::RayQueue> tiles;  // the renderer's 64x16 tiles, in its order
  std::size_t rays = 0;
  // No block skipping: one active macro cell spanning the block, so every
  // ray marches its whole chord (the kernel's raw sampling rate).
  std::uint8_t one_cell_active = 1;
  vismo::detail::ActiveGrid active;

  Workload() {
    values = vismo::spheres::make_subdomain(params);
    block = vismo::spheres::subdomain_view(values, params, 0);
    grids.field[0] = vismo::detail::make_grid_access(block);
    grids.count = 1;
    const vismo::Camera camera = vismo::spheres::view_camera("front", params);
    iso.count = 1;
    iso.level[0] = 1.0f;
    iso.red[0] = iso.green[0] = iso.blue[0] = iso.opacity[0] = 1.0f;
    iso.light = vismo::vec_cast<float>(camera.forward());
    params_of_march.iso = iso;
    vismo::Scene volume_scene;
    const vismo::Colormap glow({{0.0, {0.35f, 0.02f, 0.02f}}, {0.5, {1.0f, 0.45f, 0.05f}}, {1.0, {1.0f, 0.95f, 0.6f}}});
    volume_scene.volume = vismo::Volume{"", vismo::TransferFunction::gaussian(1.0, 0.1, 6.0, glow, 0.6, 1.4), false};
    vismo::detail::IsoParams no_isosurfaces = iso;
    no_isosurfaces.count = 0;
    volume_scene.options.volume_integration = vismo::VolumeIntegration::trapezoid;
    volume_plan = vismo::detail::plan_scene(volume_scene, {vismo::FieldSet{vismo::AnyField(block)}}, no_isosurfaces);
    volume_scene.options.volume_integration = vismo::VolumeIntegration::preintegrated;
    preintegrated_plan =
        vismo::detail::plan_scene(volume_scene, {vismo::FieldSet{vismo::AnyField(block)}}, no_isosurfaces);
    const vismo::detail::BlockFrame frame{block.bounds(), block.origin(), block.spacing()};
    active = vismo::detail::ActiveGrid{&one_cell_active, nullptr, {1, 1, 1}, static_cast<float>(params.n)};
    for (int y = 0; y < kHeight; y += 16)
      for (int x = 0; x < kWidth; x += 64) {
        vismo::detail::RayQueue q;
        vismo::detail::build_ray_queue(camera, kWidth, kHeight, vismo::PixelRect{x, y, x + 64, y + 16}, frame, active,
                               1.0f, nullptr, nullptr, iso.opaque_threshold, q);
        rays += q.size();
        if (q.size() > 0) tiles.push_back(std::move(q));
      }
  }
};

const Workload& workload() {
  static const Workload w;
  return w;
}

// The marcher of `kind` over every tile of the workload, per backend and N.
void march_tiles(benchmark::State& state, vismo::Backend id, vismo::detail::MarchKind kind,
                 const vismo::detail::SceneParams& params) {
  const auto* entry = vismo::detail::find_backend(id);
  if (entry == nullptr) {
    state.SkipWithError("backend not compiled into this build");
    return;
  }
  const Workload& w = workload();
  const int batch = static_cast<int>(state.range(0));
  std::unique_ptr<vismo::detail::Marcher> marcher = entry->make_marcher(batch, kind);
  const vismo::detail::BlockMarch<float> block{&w.grids, &w.active, &params};
  std::vector<float> rgba(4 * static_cast<std::size_t>(kWidth) * kHeight);
  std::vector<float> depth(static_cast<std::size_t>(kWidth) * kHeight);
  const vismo::detail::PixelSink sink{rgba.data(), depth.data(), nullptr};
  vismo::detail::MarchCounters total;
  std::uint64_t ticks = 0;
  for (auto _ : state) {
    std::fill(rgba.begin(), rgba.end(), 0.0f);
    std::fill(depth.begin(), depth.end(), std::numeric_limits<float>::infinity());
    const std::uint64_t k0 = vismo::detail::ticks();
    vismo::detail::MarchCounters c;
    for (const vismo::detail::RayQueue& q : w.tiles) {
      std::size_t next = 0;
      marcher->march(block, q, next, sink, false, c);
    }
    const vismo::detail::RayQueue none;
    std::size_t next = 0;
    marcher->march(block, none, next, sink, true, c);
    ticks += vismo::detail::ticks() - k0;
    total.add(c);
    benchmark::DoNotOptimize(rgba.data());
  }
  // Rates per CPU second (the default): the machine is shared, and one
  // marching thread's CPU time is what the kernel costs.
  using benchmark::Counter;
  const double share = ticks == 0 ? 0.0 : static_cast<double>(total.compaction_ticks) / static_cast<double>(ticks);
  const double iterations = static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(total.samples));
  state.counters["s_per_sample"] = Counter(static_cast<double>(total.samples), Counter::kIsRate | Counter::kInvert);
  state.counters["avg_live_lanes"] =
      static_cast<double>(total.lane_steps) / static_cast<double>(std::max<std::uint64_t>(1, total.batch_steps));
  state.counters["compaction_share"] = share;
  // Compaction (removal + refill) time per ray queued, its share of the CPU time.
  state.counters["compaction_s_per_ray"] =
      Counter(static_cast<double>(w.rays) * iterations / share, Counter::kIsRate | Counter::kInvert);
  state.SetLabel(std::string(entry->name) + " " + entry->simd_target());
}

void BM_March(benchmark::State& state, vismo::Backend id) {
  march_tiles(state, id, vismo::detail::MarchKind::isosurfaces, workload().params_of_march);
}

void BM_MarchVolume(benchmark::State& state, vismo::Backend id) {
  march_tiles(state, id, vismo::detail::MarchKind::mixed_scene, workload().volume_plan.params);
}

void BM_MarchVolumePreintegrated(benchmark::State& state, vismo::Backend id) {
  march_tiles(state, id, vismo::detail::MarchKind::mixed_scene, workload().preintegrated_plan.params);
}

void batch_sizes(benchmark::internal::Benchmark* b) {
  for (int n : {1, 16, 64, 256, 1024}) b->Arg(n);
  b->ArgName("N")->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK_CAPTURE(BM_March, scalar, vismo::Backend::scalar)->Apply(batch_sizes);
BENCHMARK_CAPTURE(BM_March, ve, vismo::Backend::ve)->Apply(batch_sizes);
BENCHMARK_CAPTURE(BM_March, highway, vismo::Backend::highway)->Apply(batch_sizes);
BENCHMARK_CAPTURE(BM_MarchVolume, scalar, vismo::Backend::scalar)->Apply(batch_sizes);
BENCHMARK_CAPTURE(BM_MarchVolume, ve, vismo::Backend::ve)->Apply(batch_sizes);
BENCHMARK_CAPTURE(BM_MarchVolume, highway, vismo::Backend::highway)->Apply(batch_sizes);
BENCHMARK_CAPTURE(BM_MarchVolumePreintegrated, scalar, vismo::Backend::scalar)->Apply(batch_sizes);
BENCHMARK_CAPTURE(BM_MarchVolumePreintegrated, ve, vismo::Backend::ve)->Apply(batch_sizes);
BENCHMARK_CAPTURE(BM_MarchVolumePreintegrated, highway, vismo::Backend::highway)->Apply(batch_sizes);

BENCHMARK_MAIN();
