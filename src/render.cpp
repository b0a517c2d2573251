// The per-rank pipeline: block set-up, visibility order, ray queues per
// screen tile, batched marching on worker threads, background, output.
#include "vismo/render.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <variant>

#include "backends.hpp"
#include "thread_count.hpp"
#include "vismo/grid_access.hpp"
#include "vismo/image_io.hpp"
#include "vismo/iso_marcher.hpp"
#include "vismo/ray_queue.hpp"
#include "vismo/statistics.hpp"
#include "vismo/ticks.hpp"
#include "vismo/visibility.hpp"

namespace vismo {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Screen tiles handed to worker threads. 64x16 pixels keeps a tile's queue
// (a few thousand rays) in cache while giving 2048 tiles for 2048x1024.
constexpr int kTileWidth = 64;
constexpr int kTileHeight = 16;

void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidArgument(message);
}

void validate_scene(const Scene& scene) {
  require(scene.width > 0 && scene.height > 0,
          "scene.width/height: image size must be positive, got " + std::to_string(scene.width) + "x" +
              std::to_string(scene.height));
  require(static_cast<int>(scene.isosurfaces.size()) <= kMaxIsosurfaces,
          "scene.isosurfaces: at most " + std::to_string(kMaxIsosurfaces) + " per scene");
  for (std::size_t k = 0; k < scene.isosurfaces.size(); ++k) {
    const Isosurface& s = scene.isosurfaces[k];
    const std::string key = "scene.isosurfaces[" + std::to_string(k) + "]";
    require(std::isfinite(s.level), key + ".level must be finite");
    require(s.opacity >= 0.0f && s.opacity <= 1.0f, key + ".opacity must lie in [0, 1]");
    for (float c : {s.color.r, s.color.g, s.color.b})
      require(std::isfinite(c) && c >= 0.0f, key + ".color must be finite and non-negative");
  }
  const RenderOptions& o = scene.options;
  require(o.step > 0.0f && o.step <= 8.0f, "options.step must lie in (0, 8] voxels");
  require(o.refine_iterations >= 0 && o.refine_iterations <= 16, "options.refine_iterations must lie in [0, 16]");
  require(o.opaque_threshold > 0.0f && o.opaque_threshold <= 1.0f, "options.opaque_threshold must lie in (0, 1]");
  require(o.threads >= 0, "options.threads must be >= 0");
  require(std::isfinite(scene.lighting.ambient) && std::isfinite(scene.lighting.diffuse),
          "scene.lighting must be finite");
}

Box3 union_bounds(const std::vector<AnyField>& blocks) {
  Box3 box = field_bounds(blocks.front());
  for (const AnyField& f : blocks) {
    const Box3 b = field_bounds(f);
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = std::min(box.lo[a], b.lo[a]);
      box.hi[a] = std::max(box.hi[a], b.hi[a]);
    }
  }
  return box;
}

IsoParams make_iso_params(const Scene& scene, const Camera& camera) {
  IsoParams p;
  p.count = static_cast<int>(scene.isosurfaces.size());
  for (int k = 0; k < p.count; ++k) {
    const Isosurface& s = scene.isosurfaces[static_cast<std::size_t>(k)];
    p.level[k] = static_cast<float>(s.level);
    p.red[k] = s.color.r;
    p.green[k] = s.color.g;
    p.blue[k] = s.color.b;
    p.opacity[k] = s.opacity;
  }
  p.ambient = scene.lighting.ambient;
  p.diffuse = scene.lighting.diffuse;
  p.light = vec_cast<float>(camera.forward());
  p.refine_iterations = scene.options.refine_iterations;
  p.opaque_threshold = scene.options.opaque_threshold;
  return p;
}

using AnyGrid = std::variant<GridAccess<float>, GridAccess<double>>;

struct PreparedBlock {
  AnyGrid grid;
  BlockFrame frame;
};

PreparedBlock prepare_block(const AnyField& field) {
  return std::visit(
      [](const auto& view) {
        return PreparedBlock{AnyGrid{make_grid_access(view)},
                             BlockFrame{view.bounds(), view.origin(), view.spacing()}};
      },
      field);
}

// What one worker thread spent, in seconds of its own time.
struct WorkerTimes {
  double ray_queue = 0;
  double marching = 0;  // includes compaction
  std::uint64_t marching_ticks = 0;
  std::uint64_t rays_queued = 0;
  MarchCounters counters;
};

}  // namespace

Camera default_camera(const Box3& box, int width, int height) {
  const Vec3d centre = (box.lo + box.hi) * 0.5;
  const Vec3d half = (box.hi - box.lo) * 0.5;
  const double aspect = static_cast<double>(width) / height;
  const double tan_half = std::tan(15.0 * 3.14159265358979323846 / 180.0);
  const double fit = std::max(half.y, half.x / aspect) / tan_half;
  return Camera::perspective(centre + Vec3d{0, 0, half.z + 1.05 * fit}, centre, {0, 1, 0}, 30.0);
}

Scene default_scene(const AnyField& field) {
  Scene scene;
  const auto [lo, hi] = std::visit(
      [](const auto& v) {
        double mn = std::numeric_limits<double>::infinity(), mx = -mn;
        const Dims3 d = v.dims();
        for (std::int64_t k = 0; k < d.z; ++k)
          for (std::int64_t j = 0; j < d.y; ++j)
            for (std::int64_t i = 0; i < d.x; ++i) {
              const double x = static_cast<double>(v(i, j, k));
              if (!std::isfinite(x))
                throw InvalidArgument("field '" + v.name() + "' has a non-finite value at node (" +
                                      std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) +
                                      ")");
              mn = std::min(mn, x);
              mx = std::max(mx, x);
            }
        return std::pair<double, double>{mn, mx};
      },
      field);
  scene.isosurfaces.push_back(Isosurface{0.5 * (lo + hi)});
  scene.camera = default_camera(field_bounds(field), scene.width, scene.height);
  return scene;
}

RenderResult render_local(const std::vector<AnyField>& blocks, const Scene& scene) {
  // Levels given as statistics: over these blocks (render_distributed resolves them over all ranks first).
  if (has_level_statistics(scene)) return render_local(blocks, resolve_level_statistics(scene, blocks));
  const Clock::time_point t_start = Clock::now();
  validate_scene(scene);
  require(!blocks.empty(), "render: no blocks to render");
  const detail::BackendEntry* backend = detail::find_backend(scene.options.backend);
  require(backend != nullptr, std::string("options.backend: '") + backend_name(scene.options.backend) +
                                  "' is not compiled into this build");
  const int batch_size = scene.options.batch_size == 0 ? kDefaultBatchSize : scene.options.batch_size;
  const int threads = detail::resolve_thread_count(scene.options.threads);
  const Camera camera = scene.camera ? *scene.camera : default_camera(union_bounds(blocks), scene.width, scene.height);

  RenderResult result{Image(scene.width, scene.height), RenderStats{}};
  Image& image = result.image;
  if (scene.options.store_normals) image.enable_normals();
  RenderStats& stats = result.stats;

  // Block set-up. The block tables of issue "block skipping" will be built here.
  const Clock::time_point t_survey = Clock::now();
  std::vector<PreparedBlock> prepared;
  std::vector<Box3> boxes;
  prepared.reserve(blocks.size());
  for (const AnyField& f : blocks) {
    prepared.push_back(prepare_block(f));
    boxes.push_back(prepared.back().frame.box);
  }
  const std::vector<std::size_t> order = visibility_order(boxes, camera);
  const IsoParams iso = make_iso_params(scene, camera);
  std::vector<std::unique_ptr<IsoMarcher>> marchers;
  for (int t = 0; t < threads; ++t) marchers.push_back(backend->make_iso_marcher(batch_size));
  stats.stages.block_survey = seconds_between(t_survey, Clock::now());

  std::vector<WorkerTimes> worker_times(static_cast<std::size_t>(threads));
  const PixelSink sink{image.rgba(), image.depth(), image.has_normals() ? image.normals() : nullptr};

  for (std::size_t block_index : order) {
    if (iso.count == 0) break;
    const PreparedBlock& block = prepared[block_index];
    const PixelRect footprint = screen_footprint(camera, scene.width, scene.height, block.frame.box);
    if (footprint.empty()) continue;
    // Tiles of the image grid that the footprint touches.
    const int tx0 = footprint.x0 / kTileWidth, tx1 = (footprint.x1 - 1) / kTileWidth + 1;
    const int ty0 = footprint.y0 / kTileHeight, ty1 = (footprint.y1 - 1) / kTileHeight + 1;
    const int tile_count = (tx1 - tx0) * (ty1 - ty0);
    std::atomic<int> next_tile{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;

    auto work = [&](int thread_index) {
      try {
        WorkerTimes& times = worker_times[static_cast<std::size_t>(thread_index)];
        IsoMarcher& marcher = *marchers[static_cast<std::size_t>(thread_index)];
        RayQueue queue;
        queue.reserve(static_cast<std::size_t>(kTileWidth) * kTileHeight);
        const auto march = [&](bool drain) {
          std::size_t next = 0;
          const Clock::time_point m0 = Clock::now();
          const std::uint64_t k0 = detail::ticks();
          std::visit([&](const auto& grid) { marcher.march(grid, iso, queue, next, sink, drain, times.counters); },
                     block.grid);
          times.marching_ticks += detail::ticks() - k0;
          times.marching += seconds_between(m0, Clock::now());
        };
        for (int tile = next_tile++; tile < tile_count; tile = next_tile++) {
          const int tx = tx0 + tile % (tx1 - tx0), ty = ty0 + tile / (tx1 - tx0);
          const PixelRect rect = intersect(
              footprint, PixelRect{tx * kTileWidth, ty * kTileHeight, (tx + 1) * kTileWidth, (ty + 1) * kTileHeight});
          const Clock::time_point q0 = Clock::now();
          queue.clear();
          build_ray_queue(camera, scene.width, scene.height, rect, block.frame, scene.options.step, image.rgba(),
                          scene.options.opaque_threshold, queue);
          times.ray_queue += seconds_between(q0, Clock::now());
          times.rays_queued += queue.size();
          march(false);
        }
        queue.clear();
        march(true);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);
  }


  for (const WorkerTimes& w : worker_times) {
    stats.stages.ray_queue += w.ray_queue / threads;
    const double compaction =
        w.marching_ticks == 0 ? 0.0
                              : w.marching * static_cast<double>(w.counters.compaction_ticks) /
                                    static_cast<double>(w.marching_ticks);
    stats.stages.compaction += compaction / threads;
    stats.stages.ray_casting += (w.marching - compaction) / threads;
    stats.batch_steps += w.counters.batch_steps;
    stats.lane_steps += w.counters.lane_steps;
    stats.samples += w.counters.samples;
    stats.hits += w.counters.hits;
    stats.rays_queued += w.rays_queued;
  }

  stats.pixels = image.pixel_count();
  stats.batch_size = batch_size;
  stats.threads = threads;
  stats.ranks = 1;
  stats.blocks = static_cast<int>(blocks.size());
  stats.backend = backend->name;
  stats.simd_target = backend->simd_target();
  stats.total = seconds_between(t_start, Clock::now());
  return result;
}

void flatten_onto_background(Image& image, Color background) {
  float* rgba = image.rgba();
  const float bg[3] = {background.r, background.g, background.b};
  const std::size_t n = image.pixel_count();
  for (std::size_t p = 0; p < n; ++p) {
    float* px = rgba + 4 * p;
    const float keep = 1.0f - px[3];
    px[0] += keep * bg[0];
    px[1] += keep * bg[1];
    px[2] += keep * bg[2];
    px[3] = 1.0f;
  }
}

RenderResult render_blocks(const std::vector<AnyField>& blocks, const Scene& scene) {
  const Clock::time_point t_start = Clock::now();
  RenderResult result = render_local(blocks, scene);
  RenderStats& stats = result.stats;
  // Blocks were blended front to back into the layer as their rays
  // finished; what remains is the background behind everything.
  const Clock::time_point t_comp = Clock::now();
  flatten_onto_background(result.image, scene.background);
  stats.stages.compositing += seconds_between(t_comp, Clock::now());
  if (!scene.output.empty()) {
    const Clock::time_point t_out = Clock::now();
    write_image(result.image, scene.output);
    stats.stages.output = seconds_between(t_out, Clock::now());
  }
  stats.total = seconds_between(t_start, Clock::now());
  return result;
}

}  // namespace vismo
