// Cost of building the ray queue of one block of the paper's scene (front
// view, 2048x1024): slab tests, index-space set-up and the active-run DDA
// (the reference one ray at a time, or the library's batched SIMD one).
#include <benchmark/benchmark.h>

#include <vector>

#include "backends.hpp"
#include "spheres.hpp"
#include "vismo/detail/block_table.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace {

struct QueueCase {
  vismo::spheres::Params params;
  std::vector<float> values;
  vismo::detail::BlockTable table;
  std::vector<std::uint8_t> active, skip, columns, wide;
  std::vector<std::int32_t> skip_words;
  vismo::detail::ActiveGrid grid;
  vismo::detail::BlockFrame frame;
  vismo::Camera camera;

  QueueCase(int K, double s, int block_size, bool leap, bool batched) {
    params.K = K;
    params.s = s;
    values = vismo::spheres::make_subdomain(params);
    const vismo::FieldView<float> view = vismo::spheres::subdomain_view(values, params, 0);
    table = vismo::detail::build_block_table(view, block_size, 1);
    const float level = 1.0f;
    active = vismo::detail::active_blocks(table, &level, 1);
    skip = vismo::detail::skip_distances(active, table.cells, 16);
    grid = vismo::detail::ActiveGrid{active.data(), leap ? skip.data() : nullptr,
                             {table.cells[0], table.cells[1], table.cells[2]}, static_cast<float>(block_size)};
    camera = vismo::spheres::view_camera("front", params);
    frame = vismo::detail::BlockFrame{view.bounds(), view.origin(), view.spacing()};
    // Leaping as the renderer does: cubes of empty cells and column runs.
    const vismo::detail::ColumnDirection direction = vismo::detail::column_direction(camera.forward(), frame.spacing);
    columns = vismo::detail::column_runs(active, table.cells, direction.axis, direction.sign);
    wide = vismo::detail::wide_column_runs(active, table.cells, direction.axis, direction.sign);
    if (leap) {
      grid.column_run = columns.data();
      grid.wide_run = wide.data();
      grid.run_axis = direction.axis;
      grid.run_sign = direction.sign;
    }
    if (batched) {
      skip_words.resize(skip.size());
      vismo::detail::pack_skip_words(skip.data(), columns.data(), wide.data(), skip.size(), skip_words.data());
      grid.skip_words = skip_words.data();
      grid.search_runs = vismo::detail::active_run_search();
    }
  }
};

void BM_RayQueue(benchmark::State& state) {
  const QueueCase c(static_cast<int>(state.range(0)), 1.0 / state.range(1), static_cast<int>(state.range(2)),
                    state.range(3) != 0, state.range(4) != 0);
  const int w = 2048, h = 1024;
  const vismo::detail::PixelRect rect = vismo::detail::screen_footprint(c.camera, w, h, c.frame.box);
  vismo::detail::RayQueue queue;
  for (auto _ : state) {
    queue.clear();
    vismo::detail::build_ray_queue(c.camera, w, h, rect, c.frame, c.grid, 1.0f, nullptr, nullptr, 1.0f, queue);
    benchmark::DoNotOptimize(queue.pixel.data());
  }
  state.counters["pixels"] = static_cast<double>(rect.area());
  state.counters["queued"] = static_cast<double>(queue.size());
  state.counters["ns_per_pixel"] =
      benchmark::Counter(static_cast<double>(rect.area()) * state.iterations() * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

// Args: K, 1/s, block size, leap over empty cells (0/1: cubes and column
// runs), batched SIMD search (0/1; it leaps). Block size 1024 makes one macro cell: the cost of
// slab tests and set-up alone. The rows at macro cells of 4 (the default)
// are the large-sphere scenes whose queue and searches cost most; here
// each ray searches from its entry, without the footprint bounds that a
// render starts it from.
BENCHMARK(BM_RayQueue)
    ->ArgNames({"K", "inv_s", "block", "leap", "batched"})
    ->Args({1, 1, 1024, 0, 0})
    ->Args({2, 1, 4, 1, 1})
    ->Args({4, 1, 4, 1, 1})
    ->Args({4, 4, 4, 1, 1})
    ->Args({1, 1, 8, 0, 0})
    ->Args({1, 1, 8, 1, 0})
    ->Args({1, 1, 8, 1, 1})
    ->Args({1, 4, 8, 0, 0})
    ->Args({1, 4, 8, 1, 0})
    ->Args({1, 4, 8, 1, 1})
    ->Args({4, 4, 8, 0, 0})
    ->Args({4, 4, 8, 1, 0})
    ->Args({4, 4, 8, 1, 1})
    ->Args({4, 1, 8, 1, 0})
    ->Args({4, 1, 8, 1, 1})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
