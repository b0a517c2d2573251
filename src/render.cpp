// The per-rank pipeline: block set-up, visibility order, ray queues per
// screen tile, batched marching on worker threads, background, output.
#include "vismo/render.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <variant>

#include "backends.hpp"
#include "hit_polish.hpp"
#include "mixed_scene.hpp"
#include "require.hpp"
#include "slice_pass.hpp"
#include "thread_count.hpp"
#include "vismo/detail/block_table.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/image_io.hpp"
#include "vismo/detail/marcher.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "vismo/statistics.hpp"
#include "vismo/detail/ticks.hpp"
#include "vismo/detail/visibility.hpp"

namespace vismo {
// The pipeline is made of the internals (src/include/vismo/detail).
using namespace detail;
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Screen tiles handed to worker threads. 64x16 pixels keeps a tile's queue
// (a few thousand rays) in cache while giving 2048 tiles for 2048x1024.
constexpr int kTileWidth = 64;
constexpr int kTileHeight = 16;
constexpr float kSmallestStep = 1.0f / 1024.0f;

using detail::require;

bool same_grid(const AnyField& a, const AnyField& b) {
  const auto grid = [](const AnyField& f) {
    return std::visit(
        [](const auto& v) {
          const Dims3 d = v.dims();
          return std::array<double, 9>{static_cast<double>(d.x), static_cast<double>(d.y), static_cast<double>(d.z),
                                       v.origin().x, v.origin().y, v.origin().z,
                                       v.spacing().x, v.spacing().y, v.spacing().z};
        },
        f);
  };
  return grid(a) == grid(b);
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
    require(std::isfinite(s.opacity) && s.opacity >= 0.0f && s.opacity <= 1.0f, key + ".opacity must lie in [0, 1]");
    for (float c : {s.color.r, s.color.g, s.color.b})
      require(std::isfinite(c) && c >= 0.0f && c <= 1e15f, key + ".color: each channel must lie in [0, 1e15]");
  }
  const RenderOptions& o = scene.options;
  // A ray of a few thousand voxels takes a few million steps at the smallest
  // step, and stays far from steps that float positions cannot advance by.
  require(std::isfinite(o.step) && o.step >= kSmallestStep && o.step <= 8.0f,
          "options.step must lie in [1/1024, 8] voxels (the smallest step that works is 1/1024 = 0.0009765625)");
  require(o.refine_iterations >= 0 && o.refine_iterations <= 16, "options.refine_iterations must lie in [0, 16]");
  require(std::isfinite(o.opaque_threshold) && o.opaque_threshold > 0.0f && o.opaque_threshold <= 1.0f, "options.opaque_threshold must lie in (0, 1]");
  require(o.threads >= 0 && o.threads <= 4096, "options.threads must lie in [0, 4096]");
  require(o.block_size >= 0 && o.block_size <= 1024, "options.block_size must lie in [0, 1024] cells");
  // Colours and lighting multiply each other and sums of samples: bounded
  // far below float's maximum so no product or sum can overflow.
  constexpr float kLargestTerm = 1e15f;
  // isfinite first: comparing a NaN raises FE_INVALID in a host that traps it.
  const auto term = [&](float v) { return std::isfinite(v) && v >= 0.0f && v <= kLargestTerm; };
  require(term(scene.lighting.ambient) && term(scene.lighting.diffuse),
          "scene.lighting.ambient/diffuse must lie in [0, 1e15]");
  require(term(scene.background.r) && term(scene.background.g) && term(scene.background.b),
          "scene.background: each channel must lie in [0, 1e15]");
  detail::validate_slices(scene);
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
  p.refinement = static_cast<int>(scene.options.refinement);
  p.normals = static_cast<int>(scene.options.normals);
  p.quadratic_hits = scene.options.hit_correction == HitCorrection::quadratic;
  p.opaque_threshold = scene.options.opaque_threshold;
  return p;
}

struct PreparedBlock {
  /// The fields the marcher samples (an isosurface-only scene: its one
  /// field) and what it draws there.
  detail::AnySceneGrids grids;
  SceneParams params;
  BlockFrame frame;
  BlockTable table;
  CellMarks active_cells;
  CellMarks skip;
  CellMarks column_run, wide_run;
  std::vector<std::int32_t, detail::UninitializedCachedAllocator<std::int32_t>> skip_words;
  ActiveGrid active;
  std::int64_t active_count = 0;
};

template <class T>
BlockMarch<T> block_march(const PreparedBlock& b, const SceneGrids<T>& grids) {
  return {&grids, &b.active, &b.params};
}

// The skip distances, column runs, traversal marks and count of a block's
// active cells. The column runs go along the axis the view looks along most
// (in the block's index space), the way it looks: most rays move that way.
void finish_active_marks(PreparedBlock& b, const Camera& camera) {
  b.skip = skip_distances(b.active_cells, b.table.cells, 16);
  b.active.active = b.active_cells.data();
  b.active.skip = b.skip.data();
  const ColumnDirection columns = column_direction(camera.forward(), b.frame.spacing);
  b.active.run_axis = columns.axis;
  b.active.run_sign = columns.sign;
  b.column_run = column_runs(b.active_cells, b.table.cells, columns.axis, columns.sign);
  b.active.column_run = b.column_run.data();
  b.wide_run = wide_column_runs(b.active_cells, b.table.cells, columns.axis, columns.sign);
  b.active.wide_run = b.wide_run.data();
  b.skip_words.resize(b.skip.size());
  pack_skip_words(b.skip.data(), b.column_run.data(), b.wide_run.data(), b.skip.size(), b.skip_words.data());
  b.active.skip_words = b.skip_words.data();
  b.active.search_runs = detail::active_run_search();
  for (int a = 0; a < 3; ++a) b.active.cells[a] = b.table.cells[a];
  b.active.block_size = static_cast<float>(b.table.block_size);
  for (std::uint8_t m : b.active_cells) b.active_count += m;
}

// The block survey of one block (detail::survey_block: value ranges per
// macro cell, the cells the scene must march, and the bounds adaptive
// stepping and the near-miss checks need), then its traversal marks.
PreparedBlock prepare_block(const detail::ScenePlan& plan, const FieldSet& set,
                            const detail::SurveyOptions& options, const Camera& camera) {
  detail::SurveyedBlock m = detail::survey_block(plan, set, options);
  PreparedBlock b;
  b.frame = m.frame;
  b.table = std::move(m.table);
  b.active_cells = std::move(m.active_cells);
  b.grids = m.grids;
  b.params = m.params;
  finish_active_marks(b, camera);
  // The isosurface kernel reads its bounds from the traversal's grid.
  if (b.params.adaptive) std::copy(b.params.max_difference[0], b.params.max_difference[0] + 3, b.active.max_difference);
  b.active.correction_bound = m.correction_bound;
  return b;
}

// Where the active macro cells of a block can show on screen, binned by
// screen tile: each cell's conservative pixel rectangle with a lower bound
// of the distance along any ray to it. A tile fills its own small map of
// per-pixel bounds from its bin (in cache, on its worker thread), which both
// masks pixels no active cell covers and starts each ray's first-run search
// just before the nearest cell it can meet.
struct CellFootprints {
  struct Cell {
    PixelRect rect;
    float t_near;
  };
  // From the block cache: fresh, their pages were most of a frame's page
  // faults (about 500 on 128 spheres R).
  template <class T>
  using Cached = std::vector<T, detail::UninitializedCachedAllocator<T>>;
  Cached<Cell> cells;
  Cached<std::uint32_t> tile_begin;  // bin of tile t: tile_cells[tile_begin[t], tile_begin[t + 1])
  Cached<std::uint32_t> tile_cells;
};

void bin_active_footprints(const PreparedBlock& b, const Camera& camera, int width, int height, int tx0,
                           int ty0, int tiles_x, int tiles_y, int threads, CellFootprints& out) {
  const double B = b.table.block_size;
  const Vec3d lo = b.frame.box.lo, hi = b.frame.box.hi, h = b.frame.spacing;
  // A margin of a hundredth of a voxel absorbs the rounding of the distance
  // and of its conversion to the ray's float parameter.
  const double margin = 0.01 * std::min({h.x, h.y, h.z});
  // Projecting the cells is most of the work (tens of thousands at small
  // macro cells): macro layers go to the render's threads, and their cells
  // are written in layer order into one list (each layer from its own
  // offset, counted first; cells off screen keep an empty rectangle).
  const int layers = b.table.cells[2];
  const std::size_t layer_cells = static_cast<std::size_t>(b.table.cells[0]) * b.table.cells[1];
  std::vector<std::size_t> layer_start(static_cast<std::size_t>(layers) + 1, 0);
  for (std::size_t layer = 0; layer < static_cast<std::size_t>(layers); ++layer) {
    const std::uint8_t* marks = b.active_cells.data() + layer * layer_cells;
    layer_start[layer + 1] =
        layer_start[layer] + static_cast<std::size_t>(std::count_if(marks, marks + layer_cells,
                                                                    [](std::uint8_t m) { return m != 0; }));
  }
  out.cells.resize(layer_start.back());
  detail::run_in_bands(threads, static_cast<std::size_t>(layers), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t layer = begin; layer < end; ++layer) {
      const int c = static_cast<int>(layer);
      CellFootprints::Cell* next = out.cells.data() + layer_start[layer];
      for (int bb = 0; bb < b.table.cells[1]; ++bb)
        for (int a = 0; a < b.table.cells[0]; ++a) {
          if (b.active_cells[b.table.index(a, bb, c)] == 0) continue;
          Box3 cell;
          const int idx[3] = {a, bb, c};
          for (int axis = 0; axis < 3; ++axis) {
            cell.lo[axis] = std::max(lo[axis], b.frame.origin[axis] + idx[axis] * B * h[axis]);
            cell.hi[axis] = std::min(hi[axis], b.frame.origin[axis] + (idx[axis] + 1) * B * h[axis]);
          }
          const PixelRect r = screen_footprint(camera, width, height, cell);
          const double bound = r.empty() ? 0.0 : distance_lower_bound(camera, cell);
          *next++ = {r, static_cast<float>(std::max(0.0, bound * (1.0 - 1e-6) - margin))};
        }
    }
  });
  // Counting sort of the cells into the tiles their rectangles touch.
  const std::size_t tile_count = static_cast<std::size_t>(tiles_x) * static_cast<std::size_t>(tiles_y);
  out.tile_begin.assign(tile_count + 1, 0);
  const auto for_each_tile = [&](const PixelRect& r, auto&& visit) {
    if (r.empty()) return;
    const int x0 = std::max(r.x0 / kTileWidth - tx0, 0), x1 = std::min((r.x1 - 1) / kTileWidth - tx0, tiles_x - 1);
    const int y0 = std::max(r.y0 / kTileHeight - ty0, 0), y1 = std::min((r.y1 - 1) / kTileHeight - ty0, tiles_y - 1);
    for (int ty = y0; ty <= y1; ++ty)
      for (int tx = x0; tx <= x1; ++tx) visit(static_cast<std::size_t>(ty) * tiles_x + tx);
  };
  for (const CellFootprints::Cell& cell : out.cells)
    for_each_tile(cell.rect, [&](std::size_t t) { ++out.tile_begin[t + 1]; });
  for (std::size_t t = 0; t < tile_count; ++t) out.tile_begin[t + 1] += out.tile_begin[t];
  out.tile_cells.resize(out.tile_begin[tile_count]);
  CellFootprints::Cached<std::uint32_t> fill(out.tile_begin.begin(), out.tile_begin.end() - 1);
  for (std::size_t i = 0; i < out.cells.size(); ++i)
    for_each_tile(out.cells[i].rect, [&](std::size_t t) { out.tile_cells[fill[t]++] = static_cast<std::uint32_t>(i); });
}

// The per-pixel bounds of one tile from its bin; false when the bin is empty.
bool fill_tile_bounds(const CellFootprints& f, std::size_t tile, PixelRect rect, std::vector<float>& bounds,
                      NearBounds& near) {
  const std::uint32_t begin = f.tile_begin[tile], end = f.tile_begin[tile + 1];
  if (begin == end) return false;
  const int w = rect.x1 - rect.x0;
  bounds.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(rect.y1 - rect.y0),
                std::numeric_limits<float>::infinity());
  for (std::uint32_t k = begin; k < end; ++k) {
    const CellFootprints::Cell& cell = f.cells[f.tile_cells[k]];
    const PixelRect r = intersect(cell.rect, rect);
    for (int y = r.y0; y < r.y1; ++y) {
      float* row = bounds.data() + static_cast<std::size_t>(y - rect.y0) * w - rect.x0;
      for (int x = r.x0; x < r.x1; ++x) row[x] = std::min(row[x], cell.t_near);
    }
  }
  near = NearBounds{bounds.data(), rect, w};
  return true;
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

void require_common_grid(const FieldSet& set) {
  for (std::size_t k = 1; k < set.size(); ++k)
    require(same_grid(set.front(), set[k]), "field '" + field_name(set[k]) +
                                                "': every field of a block must share its dims, origin and "
                                                "spacing (those of '" + field_name(set.front()) + "')");
  // Rays march in index space at world-length t, in float: direction
  // components scale as 1 / spacing and steps as spacing. Within these
  // bounds every product stays inside float's normal range (the run search
  // treats components below 1e-30 as 1e-30).
  const Vec3d spacing = std::visit([](const auto& v) { return v.spacing(); }, set.front());
  for (int a = 0; a < 3; ++a) {
    if (std::isfinite(spacing[a]) && spacing[a] >= 1e-20 && spacing[a] <= 1e20) continue;
    char value[32];
    std::snprintf(value, sizeof value, "%g", spacing[a]);
    throw InvalidArgument("field '" + field_name(set.front()) + "': spacing " + value + " along " + "xyz"[a] +
                          " is outside [1e-20, 1e20]; rescale the coordinates (and the camera with them)");
  }
}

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
        if (v.first_node() == nullptr)
          throw InvalidArgument("field '" + v.name() + "' has no data (a default-constructed view)");
        double mn = std::numeric_limits<double>::infinity(), mx = -mn;
        const Dims3 d = v.dims();
        for (std::int64_t k = 0; k < d.z; ++k)
          for (std::int64_t j = 0; j < d.y; ++j)
            for (std::int64_t i = 0; i < d.x; ++i) {
              const double x = static_cast<double>(v(i, j, k));
              if (!std::isfinite(x)) throw_non_finite_node(v, i, j, k);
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
  return render_local(one_field_per_block(blocks), scene);
}

RenderResult render_local(const std::vector<FieldSet>& field_sets, const Scene& scene) {
  return detail::with_memory_errors_named(
      "render_local", [&] { return detail::render_local_in_domain(field_sets, scene, nullptr); });
}

RenderResult detail::render_local_in_domain(const std::vector<FieldSet>& field_sets, const Scene& scene,
                                            const SliceDomain* slice_domain) {
  // Levels given as statistics: over these blocks (render_distributed resolves them over all ranks first).
  if (has_level_statistics(scene))
    return render_local_in_domain(field_sets, resolve_level_statistics(scene, field_sets), slice_domain);
  const Clock::time_point t_start = Clock::now();
  validate_scene(scene);
  detail::validate_volume_and_slices(scene);
  detail::validate_hit_arithmetic(scene);
  require(!field_sets.empty(), "render: no blocks to render");
  for (const FieldSet& set : field_sets) require_common_grid(set);
  // Isosurfaces of one field only take the isosurface kernel; anything more
  // (a volume, translucent slices, several fields) the mixed-scene one.
  const bool mixed = detail::needs_scene_marcher(scene);
  const std::string iso_field = scene.isosurfaces.empty() ? std::string() : scene.isosurfaces.front().field;
  const std::vector<AnyField> blocks = select_fields(field_sets, iso_field, "scene.isosurfaces[0]");
  const detail::BackendEntry* backend = detail::find_backend(scene.options.backend);
  require(backend != nullptr, std::string("options.backend: '") + backend_name(scene.options.backend) +
                                  "' is not compiled into this build");
  const int batch_size = scene.options.batch_size == 0 ? kDefaultBatchSize : scene.options.batch_size;
  const int threads = detail::resolve_thread_count(scene.options.threads);
  const Camera camera = scene.camera ? *scene.camera : default_camera(union_bounds(blocks), scene.width, scene.height);

  RenderResult result{Image(scene.width, scene.height, threads), RenderStats{}};
  Image& image = result.image;
  if (scene.options.store_normals) image.enable_normals();
  RenderStats& stats = result.stats;
  const IsoParams iso = make_iso_params(scene, camera);
  const bool marches = iso.count > 0 || mixed;

  // Opaque slices first: no marching, and rays march only up to them.
  // Translucent ones are met while marching (the mixed-scene kernel).
  const Clock::time_point t_slices = Clock::now();
  const bool unresolved_range = std::any_of(scene.slices.begin(), scene.slices.end(),
                                            [](const Slice& s) { return !s.range; });
  const Scene ranged =
      unresolved_range ? detail::with_slice_ranges(scene, detail::slice_field_extrema(scene, field_sets, threads))
                       : scene;
  const detail::OpaqueSlices slices(ranged, camera, field_sets,
                                    slice_domain ? *slice_domain : detail::local_slice_domain(field_sets), *backend,
                                    threads, marches, image);
  const float* clip_depth = slices.clip_depth().empty() ? nullptr : slices.clip_depth().data();
  stats.stages.slices = seconds_between(t_slices, Clock::now());

  // The block survey: block tables and active cells of every block (none
  // when nothing marches).
  const Clock::time_point t_survey = Clock::now();
  std::vector<PreparedBlock> prepared;
  std::vector<Box3> boxes;
  std::vector<std::unique_ptr<Marcher>> marchers;
  std::optional<detail::ScenePlan> plan;
  if (marches) {
    plan = detail::plan_scene(ranged, field_sets, iso);
    prepared.resize(blocks.size());
    // With a block for every thread, each block is surveyed whole on one
    // thread: its serial steps (skip distances, marks) then overlap the
    // other blocks' instead of leaving cores idle. Fewer blocks share the
    // threads among a block's macro layers.
    const bool block_per_thread = blocks.size() >= static_cast<std::size_t>(threads);
    detail::SurveyOptions survey;
    survey.block_size = scene.options.block_size;
    survey.adaptive_step =
        scene.options.stepping == Stepping::adaptive && scene.options.refinement != HitRefinement::exact;
    survey.near_misses = scene.options.hit_correction == HitCorrection::quadratic;
    survey.threads = block_per_thread ? 1 : threads;
    const auto prepare = [&](std::size_t k) { prepared[k] = prepare_block(*plan, field_sets[k], survey, camera); };
    detail::run_in_bands(block_per_thread ? threads : 1, blocks.size(), 1,
                         [&](std::size_t begin, std::size_t end) {
                           for (std::size_t k = begin; k < end; ++k) prepare(k);
                         });
    for (const PreparedBlock& b : prepared) boxes.push_back(b.frame.box);
    for (int t = 0; t < threads; ++t)
      marchers.push_back(backend->make_marcher(batch_size, mixed ? MarchKind::mixed_scene : MarchKind::isosurfaces));
  }
  const std::vector<std::size_t> order = visibility_order(boxes, camera);
  stats.stages.block_survey = seconds_between(t_survey, Clock::now());

  std::vector<WorkerTimes> worker_times(static_cast<std::size_t>(threads));
  const PixelSink sink{image.rgba(), image.depth(), image.has_normals() ? image.normals() : nullptr};

  CellFootprints footprints;
  double mask_seconds = 0;
  const RowRaySetup row_setup = detail::row_ray_setup();
  // Until a block is drawn the image is empty (slices are blended under
  // afterwards): no pixel is opaque yet, and the queue need not read alpha
  // (a cache miss per pixel).
  bool nearer_blocks_drawn = false;
  // HitArithmetic::float64: each block's first hits, solved again in double
  // before later blocks (and the slices) are drawn.
  detail::FirstHitPolish polish(blocks, scene, camera, clip_depth, image, threads);
  for (std::size_t block_index : order) {
    const PreparedBlock& block = prepared[block_index];
    if (block.active_count == 0) continue;
    const PixelRect footprint = screen_footprint(camera, scene.width, scene.height, block.frame.box);
    if (footprint.empty()) continue;
    // Tiles of the image grid that the footprint touches.
    const int tx0 = footprint.x0 / kTileWidth, tx1 = (footprint.x1 - 1) / kTileWidth + 1;
    const int ty0 = footprint.y0 / kTileHeight, ty1 = (footprint.y1 - 1) / kTileHeight + 1;
    const int tile_count = (tx1 - tx0) * (ty1 - ty0);
    const Clock::time_point mask_start = Clock::now();
    bin_active_footprints(block, camera, scene.width, scene.height, tx0, ty0, tx1 - tx0, ty1 - ty0, threads,
                          footprints);
    mask_seconds += seconds_between(mask_start, Clock::now());
    std::atomic<int> next_tile{0};

    // Tiles are taken dynamically, so however many threads start share them.
    detail::run_workers(threads, [&](int thread_index) {
      WorkerTimes& times = worker_times[static_cast<std::size_t>(thread_index)];
      const std::size_t worker = static_cast<std::size_t>(thread_index);
      Marcher& marcher = *marchers[worker];
      RayQueue queue;
      queue.reserve(static_cast<std::size_t>(kTileWidth) * kTileHeight);
      std::vector<float> tile_bounds;
      const auto march = [&](bool drain) {
        std::size_t next = 0;
        const Clock::time_point m0 = Clock::now();
        const std::uint64_t k0 = detail::ticks();
        std::visit(
            [&](const auto& grids) {
              marcher.march(block_march(block, grids), queue, next, sink, drain, times.counters);
            },
            block.grids);
        times.marching_ticks += detail::ticks() - k0;
        times.marching += seconds_between(m0, Clock::now());
      };
      for (int tile = next_tile++; tile < tile_count; tile = next_tile++) {
        const int tx = tx0 + tile % (tx1 - tx0), ty = ty0 + tile / (tx1 - tx0);
        const PixelRect rect = intersect(
            footprint, PixelRect{tx * kTileWidth, ty * kTileHeight, (tx + 1) * kTileWidth, (ty + 1) * kTileHeight});
        const Clock::time_point q0 = Clock::now();
        queue.clear();
        NearBounds near;
        if (!fill_tile_bounds(footprints, static_cast<std::size_t>(tile), rect, tile_bounds, near)) {
          times.ray_queue += seconds_between(q0, Clock::now());
          continue;
        }
        build_ray_queue(camera, scene.width, scene.height, rect, block.frame, block.active, scene.options.step,
                        &near, nearer_blocks_drawn ? image.rgba() : nullptr, scene.options.opaque_threshold, queue,
                        row_setup, clip_depth);
        times.ray_queue += seconds_between(q0, Clock::now());
        times.rays_queued += queue.size();
        times.counters.walk.add(queue.walk);
        march(false);
      }
      queue.clear();
      march(true);
    });
    nearer_blocks_drawn = true;
    polish.after_block(block_index, footprint);
  }

  const Clock::time_point t_blend = Clock::now();
  slices.blend_under(image, threads);
  stats.stages.slices += seconds_between(t_blend, Clock::now());
  stats.slice_pixels = slices.owned_pixels();

  stats.stages.ray_queue = mask_seconds;
  stats.stages.ray_casting = polish.seconds();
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
    stats.walk.add(w.counters.walk);
    stats.rays_queued += w.rays_queued;
  }

  stats.pixels = image.pixel_count();
  stats.batch_size = batch_size;
  stats.threads = threads;
  stats.threads_per_rank = {threads};
  stats.ranks = 1;
  stats.blocks = static_cast<int>(blocks.size());
  stats.backend = backend->name;
  stats.simd_target = backend->simd_target();
  stats.total = seconds_between(t_start, Clock::now());
  return result;
}

void flatten_onto_background(Image& image, Color background, int threads) {
  float* rgba = image.rgba();
  const float bg[3] = {background.r, background.g, background.b};
  const std::size_t n = image.pixel_count();
  // Bands of pixels on the render's threads: one thread alone is slow on 40 MB.
  detail::run_in_bands(detail::resolve_thread_count(threads), n, std::size_t{1} << 16,
                       [&](std::size_t begin, std::size_t end) {
                         for (std::size_t p = begin; p < end; ++p) {
                           float* px = rgba + 4 * p;
                           const float keep = 1.0f - px[3];
                           px[0] += keep * bg[0];
                           px[1] += keep * bg[1];
                           px[2] += keep * bg[2];
                           px[3] = 1.0f;
                         }
                       });
}

RenderResult render_blocks(const std::vector<AnyField>& blocks, const Scene& scene) {
  return render_blocks(one_field_per_block(blocks), scene);
}

RenderResult render_blocks(const std::vector<FieldSet>& blocks, const Scene& scene) {
  const Clock::time_point t_start = Clock::now();
  RenderResult result = render_local(blocks, scene);
  RenderStats& stats = result.stats;
  // Blocks were blended front to back into the layer as their rays
  // finished; what remains is the background behind everything.
  const Clock::time_point t_comp = Clock::now();
  flatten_onto_background(result.image, scene.background, scene.options.threads);
  stats.stages.compositing += seconds_between(t_comp, Clock::now());
  if (!scene.output.empty()) {
    const Clock::time_point t_out = Clock::now();
    write_image(result.image, scene.output, scene.output_options);
    stats.stages.output = seconds_between(t_out, Clock::now());
  }
  stats.total = seconds_between(t_start, Clock::now());
  return result;
}

}  // namespace vismo
