#include "volume_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace vismo::spheres {
namespace {

struct Setting {
  float step;  // kAutomaticVolumeStep: the frame chooses it (`marched`)
  VolumeIntegration integration;
  std::vector<double> times;
  double ray_casting = 0.0;
  unsigned long long samples = 0;
  double worst = 0.0, rms = 0.0;  // of 255 levels
  float marched = 0.0f;           // the step the frame marched
  float volume_marched = 0.0f;    // its longest step through the volume
};

const char* integration_name(VolumeIntegration v) {
  return v == VolumeIntegration::preintegrated ? "preintegrated" : "trapezoid";
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Largest and RMS difference over the three colour channels of every pixel.
void difference(const Image& image, const Image& reference, double& worst, double& rms) {
  double largest = 0.0, sum = 0.0;
  const std::size_t n = reference.pixel_count();
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      const double d = std::fabs(image.rgba()[4 * p + c] - reference.rgba()[4 * p + c]);
      largest = std::max(largest, d);
      sum += d * d;
    }
  worst = 255.0 * largest;
  rms = 255.0 * std::sqrt(sum / (3.0 * static_cast<double>(n)));
}

// No other setting is at least as fast and as accurate, and better in one.
bool on_front(const Setting& s, const std::vector<Setting>& all) {
  const double t = median(s.times);
  for (const Setting& o : all) {
    const double u = median(o.times);
    if (&o != &s && u <= t && o.worst <= s.worst && (u < t || o.worst < s.worst)) return false;
  }
  return true;
}

}  // namespace

void run_volume_sweep(ProcessGroup& group, const std::vector<AnyField>& blocks, Scene scene,
                      const CompositeOptions& composite, int repeat, const std::vector<float>& steps) {
  scene.output.clear();
  const RenderOptions given = scene.options;
  const float reference_step = 0.0625f;
  scene.options.step = scene.options.volume_step = reference_step;
  scene.options.volume_integration = VolumeIntegration::trapezoid;
  const Image reference = render_frame(group, blocks, scene, composite).image;
  const std::vector<float> all_steps = {8.0f, 6.0f, 4.0f, 3.0f, 2.0f, 1.0f, 0.5f, kAutomaticVolumeStep};
  std::vector<Setting> settings;
  for (VolumeIntegration integration : {VolumeIntegration::trapezoid, VolumeIntegration::preintegrated})
    for (float step : steps.empty() ? all_steps : steps)
      settings.push_back({step, integration, {}});
  for (int round = 0; round <= repeat; ++round)  // round 0 warms up and measures the errors
    for (Setting& s : settings) {
      scene.options = given;
      scene.options.step = s.step == kAutomaticVolumeStep ? given.step : s.step;
      scene.options.volume_step = s.step;
      scene.options.volume_integration = s.integration;
      const Frame frame = render_frame(group, blocks, scene, composite);
      if (round == 0) {
        difference(frame.image, reference, s.worst, s.rms);
        s.samples = static_cast<unsigned long long>(frame.stats.samples);
        s.marched = frame.stats.step;
        s.volume_marched = frame.stats.volume_step;
        continue;
      }
      s.times.push_back(frame.stats.total);
      s.ray_casting += frame.stats.stages.ray_casting / repeat;
    }
  double base = 0.0;
  for (const Setting& s : settings)
    if (s.step == 1.0f && s.integration == VolumeIntegration::trapezoid) base = median(s.times);
  std::printf("| integration | step (voxels) | total s (median) | time / trapezoid step 1 | ray casting s (mean) | "
              "samples | max (1/255) | RMS (1/255) | Pareto front |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const Setting& s : settings) {
    char step[64];
    if (s.step == kAutomaticVolumeStep && s.volume_marched > s.marched)  // a mixed scene's volume stretches
      std::snprintf(step, sizeof step, "auto (%.3g; volume %.3g)", s.marched, s.volume_marched);
    else if (s.step == kAutomaticVolumeStep)
      std::snprintf(step, sizeof step, "auto (%.3g)", s.marched);
    else
      std::snprintf(step, sizeof step, "%g", s.step);
    // (Without the trapezoidal rule at step 1 among the steps: no ratio.)
    std::printf("| %s | %s | %.3f | %.2f | %.3f | %llu | %.2f | %.3f | %s |\n", integration_name(s.integration), step,
                median(s.times), base > 0.0 ? median(s.times) / base : 0.0, s.ray_casting, s.samples, s.worst, s.rms,
                on_front(s, settings) ? "yes" : "");
  }
  std::printf("\nreference: step %g voxels, trapezoid; medians of %d interleaved rounds\n", reference_step, repeat);
}

}  // namespace vismo::spheres
