// Cost of the block survey of one subdomain of the paper's scene (n = 240,
// macro cells of 8 cells, the default, or 4) on 1 and 2 threads, with the
// portable row fold and the backend's SIMD one (detail::rows_survey()). The
// bytes/s counter compares it with reading the field once.
// BM_SurveyStep times the steps after the range fold, and the whole one-pass
// survey of prepare_block, on Table 1 scenes (K spheres per axis, radius
// R / radius_div), whose active cells differ.
#include <benchmark/benchmark.h>

#include <vector>

#include "backends.hpp"
#include "spheres.hpp"
#include "vismo/detail/block_table.hpp"

namespace {

void BM_BlockSurvey(benchmark::State& state) {
  vismo::spheres::Params params;
  const std::vector<float> values = vismo::spheres::make_subdomain(params);
  const vismo::FieldView<float> view = vismo::spheres::subdomain_view(values, params, 0);
  const int threads = static_cast<int>(state.range(0));
  const vismo::detail::SurveyRowsFloat rows = state.range(1) != 0 ? vismo::detail::rows_survey() : nullptr;
  const int block = static_cast<int>(state.range(2));
  for (auto _ : state) {
    vismo::detail::BlockTable table = vismo::detail::build_block_table(view, block, threads, rows);
    benchmark::DoNotOptimize(table.min.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(values.size() * sizeof(float)));
}

enum SurveyStep { kActiveMarks, kSkipDistances, kMaxDifference, kMaxAndSecondDifference, kOnePassSurvey };

void BM_SurveyStep(benchmark::State& state) {
  vismo::spheres::Params params;
  params.K = static_cast<int>(state.range(0));
  params.s = 1.0 / static_cast<double>(state.range(1));
  const auto step = static_cast<SurveyStep>(state.range(2));
  const int block = static_cast<int>(state.range(3));
  const int threads = 2;
  const std::vector<float> values = vismo::spheres::make_subdomain(params);
  const vismo::FieldView<float> view = vismo::spheres::subdomain_view(values, params, 0);
  const vismo::detail::BlockTable table = vismo::detail::build_block_table(view, block, threads, vismo::detail::rows_survey());
  const float level = 1.0f;
  const std::vector<std::uint8_t> active = vismo::detail::active_blocks(table, &level, 1);
  std::int64_t active_count = 0;
  for (std::uint8_t a : active) active_count += a;
  const vismo::detail::BoxDifferencesFloat boxes = vismo::detail::box_differences();
  for (auto _ : state) {
    float difference[3], second[3];
    std::vector<std::uint8_t> marks;
    switch (step) {
      case kActiveMarks: benchmark::DoNotOptimize(vismo::detail::active_blocks(table, &level, 1).data()); break;
      case kSkipDistances: benchmark::DoNotOptimize(vismo::detail::skip_distances(active, table.cells, 16).data()); break;
      case kMaxDifference: vismo::detail::active_max_difference(view, table, active, difference, threads, nullptr, boxes); break;
      case kMaxAndSecondDifference:
        vismo::detail::active_max_difference(view, table, active, difference, threads, second, boxes);
        break;
      case kOnePassSurvey:
        benchmark::DoNotOptimize(vismo::detail::survey_active_cells(view, block, &level, 1, marks, difference, nullptr, threads,
                                                            vismo::detail::rows_survey(), boxes)
                                     .min.data());
        break;
    }
    benchmark::ClobberMemory();
  }
  state.counters["active_cells"] = static_cast<double>(active_count);
}

}  // namespace

BENCHMARK(BM_BlockSurvey)
    ->ArgNames({"threads", "simd", "block"})
    ->ArgsProduct({{1, 2}, {0, 1}, {8, 4}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_SurveyStep)
    ->ArgNames({"K", "radius_div", "step", "block"})
    ->ArgsProduct({{1, 4},
                   {1, 4},
                   {kActiveMarks, kSkipDistances, kMaxDifference, kMaxAndSecondDifference, kOnePassSurvey},
                   {8, 4}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
