// Time per image of the paper's 2-sphere scene (P = 2, n = 240, 2048x1024,
// front view) per backend and thread count, with the stage times and the
// Highway target in the label. Data generation is outside the timing.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "spheres.hpp"
#include "vismo/render.hpp"
#include "vismo/scene.hpp"

namespace {

struct PaperScene {
  vismo::spheres::Params params;  // the defaults are the paper's: P = 2, n = 240, K = 1, s = 1
  std::vector<float> values;
  std::vector<vismo::AnyField> blocks;

  PaperScene() {
    values = vismo::spheres::make_subdomain(params);
    blocks = vismo::spheres::subdomain_views(values, params);
  }
};

const PaperScene& paper_scene() {
  static const PaperScene s;
  return s;
}

bool compiled(vismo::Backend b) {
  for (vismo::Backend a : vismo::available_backends())
    if (a == b) return true;
  return false;
}

void BM_Scene(benchmark::State& state, vismo::Backend backend) {
  if (!compiled(backend)) {
    state.SkipWithError("backend not compiled into this build");
    return;
  }
  const PaperScene& data = paper_scene();
  vismo::Scene scene = vismo::spheres::surface_scene(data.params, "front", 2048, 1024);
  scene.options.backend = backend;
  scene.options.threads = static_cast<int>(state.range(0));
  // Second argument: block-skipping macro cell size, 0 = march every voxel
  // (the kernel-bound case the backends' speed ratios are measured on).
  scene.options.block_size = static_cast<int>(state.range(1));
  vismo::StageTimes stages;
  vismo::RenderStats last;
  for (auto _ : state) {
    const vismo::RenderResult r = vismo::render_blocks(data.blocks, scene);
    stages.ray_queue += r.stats.stages.ray_queue;
    stages.ray_casting += r.stats.stages.ray_casting;
    stages.compaction += r.stats.stages.compaction;
    last = r.stats;
    benchmark::DoNotOptimize(r.image.rgba());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["ray_queue_s"] = stages.ray_queue / n;
  state.counters["ray_casting_s"] = stages.ray_casting / n;
  state.counters["compaction_s"] = stages.compaction / n;
  state.counters["avg_live_lanes"] = last.avg_live_lanes();
  state.counters["samples"] = static_cast<double>(last.samples);
  state.SetLabel(last.backend + " " + last.simd_target);
}

void thread_counts(benchmark::internal::Benchmark* b) {
  b->ArgNames({"threads", "block"})
      ->ArgsProduct({{1, 2}, {0, 8}})
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

}  // namespace

BENCHMARK_CAPTURE(BM_Scene, scalar, vismo::Backend::scalar)->Apply(thread_counts);
BENCHMARK_CAPTURE(BM_Scene, ve, vismo::Backend::ve)->Apply(thread_counts);
BENCHMARK_CAPTURE(BM_Scene, highway, vismo::Backend::highway)->Apply(thread_counts);

BENCHMARK_MAIN();
