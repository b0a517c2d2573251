// Rendering the spheres through the in-situ Renderer and its configuration.
#include "config_run.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "vismo/renderer.hpp"

namespace vismo::spheres {
namespace {

std::unique_ptr<Renderer> make_renderer(ProcessGroup& group, const std::string& path) {
  const ConfigSource source = ConfigSource::file(path);
  return group.distributed() ? std::make_unique<Renderer>(group.comm(), source) : std::make_unique<Renderer>(source);
}

void print_step_json(const PublishReport& r, std::int64_t step, bool first) {
  std::printf("%s{\"step\": %lld, \"images\": %zu, \"blocking_seconds\": %.6f, \"queued_images\": %zu, "
              "\"queued_bytes\": %llu, \"held_bytes\": %llu, \"field_bytes\": %llu, \"dropped_images\": %llu, "
              "\"render_seconds\": [",
              first ? "" : ", ", static_cast<long long>(step), r.images.size(), r.blocking_seconds,
              r.queued_images, static_cast<unsigned long long>(r.queued_bytes),
              static_cast<unsigned long long>(r.held_bytes), static_cast<unsigned long long>(r.field_bytes),
              static_cast<unsigned long long>(r.dropped_images));
  for (std::size_t i = 0; i < r.images.size(); ++i) std::printf("%s%.6f", i ? ", " : "", r.images[i].stats.total);
  std::printf("]}");
}

}  // namespace

int run_config(ProcessGroup& group, const Params& data, const ConfigRunSettings& settings) {
  const std::vector<float> values = make_subdomain(data);
  const std::vector<AnyField> blocks = rank_blocks(group, values, data);
  std::unique_ptr<Renderer> renderer = make_renderer(group, settings.path);
  renderer->add_field(kSpheresFieldName, blocks);
  const bool report = group.rank() == 0;
  if (report && settings.json)
    std::printf("{\"config\": \"%s\", \"ranks\": %d, \"P\": %d, \"n\": %d, \"steps\": [", settings.path.c_str(),
                group.size(), data.P, data.n);
  for (int step = 0; step < settings.steps; ++step) {
    if (!renderer->due(step, step)) continue;
    const PublishReport r = renderer->publish(step, step);
    if (!report) continue;
    if (settings.json) {
      print_step_json(r, step, step == 0);
    } else {
      std::printf("step %d: %zu images, publish blocked %.1f ms, %zu queued, vismo holds %.1f MB (fields %.1f MB)\n",
                  step, r.images.size(), 1e3 * r.blocking_seconds, r.queued_images, 1e-6 * r.held_bytes,
                  1e-6 * r.field_bytes);
      for (const PublishedImage& image : r.images)
        std::printf("  %-12s %-12s %7.1f ms  %s\n", image.scene.c_str(), image.view.c_str(), 1e3 * image.stats.total,
                    image.path.c_str());
    }
  }
  const auto start = std::chrono::steady_clock::now();
  renderer->close();
  const double close_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report && settings.json) std::printf("], \"close_seconds\": %.6f}\n", close_s);
  else if (report) std::printf("close waited %.1f ms for the writers\n", 1e3 * close_s);
  return 0;
}

}  // namespace vismo::spheres
