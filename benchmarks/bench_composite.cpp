// Per-pixel costs of compositing without MPI (encode, split, composite,
// serialise, decode) on a 2048x1024 layer of the 2-sphere scene's shape:
// the inputs of the cost model in docs/performance.md.
#include <benchmark/benchmark.h>

#include "vismo/composite.hpp"
#include "vismo/detail/sparse_image.hpp"

namespace {

using namespace vismo;
using namespace vismo::detail;

constexpr int kWidth = 2048, kHeight = 1024;

// One rank's layer of the front view: a disc of ~334k opaque pixels in the
// left half (its subdomain's footprint), as render_local leaves it.
const Image& sphere_layer() {
  static const Image layer = [] {
    Image img(kWidth, kHeight);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const double dx = x - 512.0, dy = y - 512.0;
        if (dx * dx + dy * dy >= 326.0 * 326.0) continue;
        const std::size_t p = img.index(x, y);
        img.rgba()[4 * p] = 0.8f;
        img.rgba()[4 * p + 1] = 0.6f;
        img.rgba()[4 * p + 2] = 0.2f;
        img.rgba()[4 * p + 3] = 1.0f;
        img.depth()[p] = 2.0f + static_cast<float>(dx * dx + dy * dy) * 1e-6f;
      }
    return img;
  }();
  return layer;
}

constexpr PixelRect kFull{0, 0, kWidth, kHeight};
constexpr PixelRect kLeftHalf{0, 0, kWidth / 2, kHeight};

void BM_EncodeLayer(benchmark::State& state) {
  const Image& layer = sphere_layer();
  std::size_t active = 0;
  for (auto _ : state) {
    SparseImage s = encode_layer(layer, kFull, kLeftHalf);
    active = s.active_count();
    benchmark::DoNotOptimize(s);
  }
  state.counters["scanned_px"] = static_cast<double>(kLeftHalf.area());
  state.counters["active_px"] = static_cast<double>(active);
  state.counters["ns_per_scanned_px"] = benchmark::Counter(static_cast<double>(kLeftHalf.area()),
                                                           benchmark::Counter::kIsIterationInvariantRate |
                                                               benchmark::Counter::kInvert);
}
BENCHMARK(BM_EncodeLayer)->Unit(benchmark::kMillisecond);

void BM_SplitInHalves(benchmark::State& state) {
  const SparseImage s = encode_layer(sphere_layer(), kFull, kLeftHalf);
  for (auto _ : state) benchmark::DoNotOptimize(split_sparse_image(s, {s.size() / 2}));
  state.counters["ns_per_active_px"] = benchmark::Counter(static_cast<double>(s.active_count()),
                                                          benchmark::Counter::kIsIterationInvariantRate |
                                                              benchmark::Counter::kInvert);
}
BENCHMARK(BM_SplitInHalves)->Unit(benchmark::kMillisecond);

void BM_SerializeDeserialize(benchmark::State& state) {
  const SparseImage s = encode_layer(sphere_layer(), kFull, kLeftHalf);
  for (auto _ : state) benchmark::DoNotOptimize(deserialize_sparse_image(serialize_sparse_image(s)));
  state.counters["MB"] = static_cast<double>(s.message_bytes()) / 1e6;
  state.counters["ns_per_active_px"] = benchmark::Counter(static_cast<double>(s.active_count()),
                                                          benchmark::Counter::kIsIterationInvariantRate |
                                                              benchmark::Counter::kInvert);
}
BENCHMARK(BM_SerializeDeserialize)->Unit(benchmark::kMillisecond);

// Both layers active in the same pixels: every pixel meets the operator.
void BM_CompositeOverlapping(benchmark::State& state) {
  const CompositeOperator op = state.range(0) == 0 ? CompositeOperator::depth : CompositeOperator::over;
  const SparseImage s = encode_layer(sphere_layer(), kFull, kLeftHalf);
  for (auto _ : state) benchmark::DoNotOptimize(composite_sparse(s, s, op));
  state.SetLabel(composite_operator_name(op));
  state.counters["ns_per_active_px"] = benchmark::Counter(static_cast<double>(s.active_count()),
                                                          benchmark::Counter::kIsIterationInvariantRate |
                                                              benchmark::Counter::kInvert);
}
BENCHMARK(BM_CompositeOverlapping)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Disjoint layers (the two spheres of the front view): copies, no operator.
void BM_CompositeDisjoint(benchmark::State& state) {
  const SparseImage left = encode_layer(sphere_layer(), kFull, kLeftHalf);
  const SparseImage empty_right = encode_layer(sphere_layer(), kFull, PixelRect{});
  for (auto _ : state) benchmark::DoNotOptimize(composite_sparse(left, empty_right, CompositeOperator::depth));
  state.counters["ns_per_active_px"] = benchmark::Counter(static_cast<double>(left.active_count()),
                                                          benchmark::Counter::kIsIterationInvariantRate |
                                                              benchmark::Counter::kInvert);
}
BENCHMARK(BM_CompositeDisjoint)->Unit(benchmark::kMillisecond);

void BM_DecodeAndFlatten(benchmark::State& state) {
  const SparseImage s = encode_layer(sphere_layer(), kFull, kLeftHalf);
  Image out(kWidth, kHeight);
  for (auto _ : state) {
    decode_into(s, kFull, out, true);
    flatten_onto_background(out, Color{});
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_px"] = benchmark::Counter(static_cast<double>(kFull.area()),
                                                   benchmark::Counter::kIsIterationInvariantRate |
                                                       benchmark::Counter::kInvert);
}
BENCHMARK(BM_DecodeAndFlatten)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
