// Cost of the block survey of one subdomain of the paper's scene (n = 240,
// 8-cell macro cells) on 1 and 2 threads, with the portable row fold and
// the backend's SIMD one (detail::row_survey()). The
// bytes/s counter compares it with reading the field once.
#include <benchmark/benchmark.h>

#include <vector>

#include "backends.hpp"
#include "spheres.hpp"
#include "vismo/block_table.hpp"

namespace {

void BM_BlockSurvey(benchmark::State& state) {
  vismo::spheres::Params params;
  const std::vector<float> values = vismo::spheres::make_subdomain(params);
  const vismo::FieldView<float> view = vismo::spheres::subdomain_view(values, params, 0);
  const int threads = static_cast<int>(state.range(0));
  const vismo::SurveyRowFloat rows = state.range(1) != 0 ? vismo::detail::row_survey() : nullptr;
  for (auto _ : state) {
    vismo::BlockTable table = vismo::build_block_table(view, 8, threads, rows);
    benchmark::DoNotOptimize(table.min.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(values.size() * sizeof(float)));
}

}  // namespace

BENCHMARK(BM_BlockSurvey)
    ->ArgNames({"threads", "simd"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
