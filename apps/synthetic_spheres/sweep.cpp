// The speed/accuracy sweep over the ray caster's knobs.
#include "sweep.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

namespace vismo::spheres {

namespace {

struct Setting {
  std::string knob;
  std::string value;
  RenderOptions options;
};

const char* refinement_name(HitRefinement r) {
  switch (r) {
    case HitRefinement::linear: return "linear";
    case HitRefinement::illinois: return "illinois";
    case HitRefinement::bisection: return "bisection";
    case HitRefinement::exact: return "exact";
  }
  return "?";
}

const char* normals_name(NormalMode n) {
  switch (n) {
    case NormalMode::central: return "central";
    case NormalMode::forward: return "forward";
    case NormalMode::none: return "none";
  }
  return "?";
}

std::vector<Setting> settings_around(const RenderOptions& base) {
  std::vector<Setting> out;
  out.push_back({"default", "", base});
  for (float step : {0.25f, 0.5f, 0.75f, 1.5f, 2.0f, 3.0f}) {
    RenderOptions o = base;
    o.step = step;
    out.push_back({"step", std::to_string(step).substr(0, 4), o});
  }
  const std::pair<HitRefinement, int> refinements[] = {
      {HitRefinement::linear, 0},    {HitRefinement::illinois, 1},  {HitRefinement::illinois, 2},
      {HitRefinement::illinois, 5},  {HitRefinement::bisection, 4}, {HitRefinement::bisection, 8},
      {HitRefinement::exact, 0}};
  for (auto [mode, iterations] : refinements) {
    RenderOptions o = base;
    o.refinement = mode;
    o.refine_iterations = iterations;
    out.push_back({"refinement", std::string(refinement_name(mode)) + " " + std::to_string(iterations), o});
  }
  {
    RenderOptions o = base;
    o.stepping = base.stepping == Stepping::adaptive ? Stepping::fixed : Stepping::adaptive;
    out.push_back({"stepping", o.stepping == Stepping::adaptive ? "adaptive" : "fixed", o});
  }
  {
    RenderOptions o = base;
    o.hit_correction = base.hit_correction == HitCorrection::none ? HitCorrection::quadratic : HitCorrection::none;
    out.push_back({"hit correction", o.hit_correction == HitCorrection::quadratic ? "quadratic" : "none", o});
  }
  for (NormalMode n : {NormalMode::forward, NormalMode::none}) {
    RenderOptions o = base;
    o.normals = n;
    out.push_back({"normals", normals_name(n), o});
  }
  for (int block : {0, 4, 8, 16, 32}) {
    if (block == base.block_size) continue;  // the given setting has its own row
    RenderOptions o = base;
    o.block_size = block;
    out.push_back({"block size", block == 0 ? "off" : std::to_string(block), o});
  }
  // Both, one after the other: float against double measured in the same
  // minutes (one of the two repeats the given setting).
  for (HitArithmetic a : {HitArithmetic::float32, HitArithmetic::float64}) {
    RenderOptions o = base;
    o.hit_arithmetic = a;
    out.push_back({"arithmetic", a == HitArithmetic::float64 ? "double" : "float", o});
  }
  return out;
}

struct Row {
  Setting setting;
  double seconds;
  Accuracy accuracy;
};

}  // namespace

void run_sweep(const std::vector<AnyField>& blocks, const Scene& scene, const Params& params, int repeat) {
  std::vector<Row> rows;
  std::printf("| knob | value | step | refinement | normals | block | s/image | coverage mismatch %% | "
              "depth rms (h) | depth p99 (h) | depth max (h) | normal rms (deg) | normal p99 (deg) | PSNR (dB) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Setting& setting : settings_around(scene.options)) {
    Scene s = scene;
    s.options = setting.options;
    s.options.store_normals = true;
    s.output.clear();
    std::vector<double> times;
    RenderResult last;
    for (int r = 0; r <= repeat; ++r) {  // r == 0 is the warm-up
      last = render_blocks(blocks, s);
      if (r > 0) times.push_back(last.stats.total);
    }
    std::sort(times.begin(), times.end());
    const Accuracy acc = measure_accuracy(last.image, *s.camera, params, s);
    rows.push_back({setting, times[times.size() / 2], acc});
    const RenderOptions& o = setting.options;
    std::printf("| %s | %s | %g | %s %d | %s | %d | %.4f | %.4f | %.4f | %.4f | %.3f | %.4f | %.4f | %.2f |\n",
                setting.knob.c_str(), setting.value.c_str(), o.step, refinement_name(o.refinement),
                o.refinement == HitRefinement::linear ? 0 : o.refine_iterations, normals_name(o.normals),
                o.block_size == kAutomaticBlockSize ? last.stats.block_size : o.block_size, rows.back().seconds, 100.0 * acc.coverage_mismatch, acc.depth_rms_h, acc.depth_p99_h,
                acc.depth_max_h, acc.normal_rms_deg, acc.normal_p99_deg, acc.psnr_db);
    std::fflush(stdout);
  }
  // Pareto front: settings that no other setting beats on time, coverage
  // mismatch and depth p99 at once (faster and at least as accurate in both).
  std::printf("\nPareto front (no other setting is faster with coverage and depth p99 as good):\n\n");
  std::printf("| setting | s/image | coverage mismatch %% | depth p99 (h) | normal p99 (deg) |\n|---|---|---|---|---|\n");
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.seconds < b.seconds; });
  for (const Row& r : rows) {
    bool dominated = false;
    for (const Row& o : rows)
      dominated |= o.seconds < r.seconds && o.accuracy.coverage_mismatch <= r.accuracy.coverage_mismatch &&
                   o.accuracy.depth_p99_h <= r.accuracy.depth_p99_h &&
                   o.accuracy.normal_p99_deg <= r.accuracy.normal_p99_deg;
    if (!dominated)
      std::printf("| %s %s | %.4f | %.4f | %.4f | %.4f |\n", r.setting.knob.c_str(), r.setting.value.c_str(),
                  r.seconds, 100.0 * r.accuracy.coverage_mismatch, r.accuracy.depth_p99_h, r.accuracy.normal_p99_deg);
  }
}

}  // namespace vismo::spheres
