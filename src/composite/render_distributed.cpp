// render_distributed(): set-up agreement (scene, camera, level statistics),
// the local render, its agreement, compositing, and output on rank 0 —
// every step that can fail on one rank is followed by an agreement, so an
// error anywhere reaches every rank instead of leaving some in a collective.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "box_overlap.hpp"
#include "slice_pass.hpp"
#include "thread_count.hpp"
#include "vismo/composite.hpp"
#include "vismo/image_io.hpp"
#include "vismo/statistics.hpp"
#include "wire.hpp"

namespace vismo {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string what_of(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what()[0] != '\0' ? x.what() : "unnamed error";
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

// The scene and option values every rank must pass alike, each with the key
// that names it in an error.
struct Fingerprint {
  std::vector<std::string> keys;
  std::vector<double> values;
  void add(std::string key, double value) {
    keys.push_back(std::move(key));
    values.push_back(value);
  }
};

Fingerprint fingerprint(const Scene& scene, const CompositeOptions& options) {
  Fingerprint f;
  f.add("scene.width", scene.width);
  f.add("scene.height", scene.height);
  f.add("scene.isosurfaces (count)", static_cast<double>(scene.isosurfaces.size()));
  for (std::size_t k = 0; k < scene.isosurfaces.size(); ++k) {
    const Isosurface& s = scene.isosurfaces[k];
    const std::string key = "scene.isosurfaces[" + std::to_string(k) + "]";
    f.add(key + ".level", s.statistic ? 0.0 : s.level);
    f.add(key + ".opacity", s.opacity);
    f.add(key + ".statistic", s.statistic ? 1.0 : 0.0);
    f.add(key + ".statistic.sigmas", s.statistic ? s.statistic->sigmas : 0.0);
  }
  f.add("scene.volume (set)", scene.volume ? 1.0 : 0.0);
  if (scene.volume) {
    const TransferFunction& tf = scene.volume->transfer;
    f.add("scene.volume.shading", scene.volume->shading ? 1.0 : 0.0);
    f.add("scene.volume.transfer.unit_distance", tf.unit_distance);
    f.add("scene.volume.transfer.range_lo", tf.range_lo);
    f.add("scene.volume.transfer.range_hi", tf.range_hi);
    f.add("scene.volume.transfer.extinction (count)", static_cast<double>(tf.extinction.size()));
    for (std::size_t k = 0; k < tf.extinction.size(); ++k) {
      const std::string key = "scene.volume.transfer.extinction[" + std::to_string(k) + "]";
      f.add(key + ".value", tf.extinction[k].value);
      f.add(key + ".extinction", tf.extinction[k].extinction);
    }
  }
  f.add("scene.options.jitter", scene.options.jitter ? 1.0 : 0.0);
  f.add("scene.slices (count)", static_cast<double>(scene.slices.size()));
  for (std::size_t k = 0; k < scene.slices.size(); ++k) {
    const Slice& s = scene.slices[k];
    const std::string key = "scene.slices[" + std::to_string(k) + "]";
    for (int a = 0; a < 3; ++a) f.add(key + ".plane.point", s.plane.point[a]);
    for (int a = 0; a < 3; ++a) f.add(key + ".plane.normal", s.plane.normal[a]);
    f.add(key + ".opacity", s.opacity);
    f.add(key + ".range (set)", s.range ? 1.0 : 0.0);
    f.add(key + ".range.lo", s.range ? s.range->lo : 0.0);
    f.add(key + ".range.hi", s.range ? s.range->hi : 0.0);
    f.add(key + ".colormap (stops)", static_cast<double>(s.colormap.stops().size()));
  }
  f.add("scene.camera (set)", scene.camera ? 1.0 : 0.0);
  if (scene.camera) {
    const Camera& c = *scene.camera;
    for (int a = 0; a < 3; ++a) f.add("scene.camera.eye", c.eye()[a]);
    for (int a = 0; a < 3; ++a) f.add("scene.camera.forward", c.forward()[a]);
    for (int a = 0; a < 3; ++a) f.add("scene.camera.up", c.up()[a]);
    f.add("scene.camera.projection", static_cast<double>(c.projection()));
    f.add("scene.camera.size", c.half_height());
  }
  f.add("composite options.strategy", static_cast<double>(options.strategy));
  f.add("composite options.mode", static_cast<double>(options.mode));
  f.add("composite options.radix_k", options.radix_k);
  f.add("composite options.image_on_every_rank", options.image_on_every_rank ? 1.0 : 0.0);
  return f;
}

// Compares bit patterns so that NaN equals NaN and -0 differs from 0.
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Throws, on every rank alike, naming the ranks whose value of the first
// disagreeing key differs from the one most ranks have.
void require_same_scene(const Fingerprint& mine, const std::vector<std::vector<double>>& all) {
  std::size_t length = 0;
  for (const auto& f : all) length = std::max(length, f.size());
  const auto at = [](const std::vector<double>& v, std::size_t i) -> std::optional<double> {
    if (i < v.size()) return v[i];
    return std::nullopt;
  };
  const auto same = [](std::optional<double> a, std::optional<double> b) {
    return a.has_value() == b.has_value() && (!a || same_bits(*a, *b));
  };
  const auto text = [](std::optional<double> v) {
    if (!v) return std::string("(absent)");
    std::ostringstream out;
    out.precision(17);
    out << *v;
    return out.str();
  };
  for (std::size_t i = 0; i < length; ++i) {
    std::size_t majority = 0, majority_count = 0;
    for (std::size_t r = 0; r < all.size(); ++r) {
      std::size_t count = 0;
      for (const auto& f : all) count += same(at(f, i), at(all[r], i)) ? 1 : 0;
      if (count > majority_count) {
        majority = r;
        majority_count = count;
      }
    }
    if (majority_count == all.size()) continue;
    const std::optional<double> expected = at(all[majority], i);
    std::string odd;
    std::size_t first_odd = 0, odd_count = 0;
    for (std::size_t r = 0; r < all.size(); ++r) {
      if (same(at(all[r], i), expected)) continue;
      if (odd.empty()) first_odd = r;
      odd += (odd.empty() ? "" : ", ") + std::to_string(r);
      ++odd_count;
    }
    const std::string key = i < mine.keys.size() ? mine.keys[i] : "the scene";
    throw InvalidArgument("render_distributed: " + std::string(odd_count > 1 ? "ranks " : "rank ") + odd + " of " +
                          std::to_string(all.size()) + " has " + key +
                          " = " + text(at(all[first_odd], i)) + " where rank " + std::to_string(majority) +
                          " has " + text(expected) + "; every rank must pass the same scene and composite options");
  }
}

Box3 union_box(const Box3& a, const Box3& b) {
  Box3 out = a;
  for (int axis = 0; axis < 3; ++axis) {
    out.lo[axis] = std::min(a.lo[axis], b.lo[axis]);
    out.hi[axis] = std::max(a.hi[axis], b.hi[axis]);
  }
  return out;
}

PixelRect union_rect(PixelRect a, PixelRect b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

// Blocks of different ranks may share a face but no cell, whatever the
// scene: an overlap would be drawn twice (depth compositing hides that,
// "over" could not order it). Disjoint blocks with a GridPlacement only
// touch: each renders its owned cells plus the gap cell to the next.
void require_disjoint_rank_blocks(const std::vector<Box3>& boxes, const std::vector<int>& rank) {
  for (std::size_t a = 0; a < boxes.size(); ++a)
    for (std::size_t b = a + 1; b < boxes.size(); ++b)
      if (rank[a] != rank[b] && detail::boxes_overlap(boxes[a], boxes[b]))
        throw InvalidArgument("render_distributed: a block of rank " + std::to_string(rank[a]) + " " +
                              detail::box_string(boxes[a]) + " and a block of rank " + std::to_string(rank[b]) +
                              " " + detail::box_string(boxes[b]) +
                              " overlap; blocks of different ranks may share a face but no cell (ranks that own "
                              "disjoint nodes give each block its GridPlacement, see docs/compositing.md)");
}

// Per-rank render statistics as they travel.
struct WireStats {
  double block_survey, ray_queue, ray_casting, compaction, slices;
  std::uint64_t rays_queued, batch_steps, lane_steps, samples, hits, slice_pixels;
  WalkCounters walk;
  std::int32_t blocks, threads, batch_size;
};

}  // namespace

DistributedRenderResult render_distributed(Communicator& comm, const std::vector<AnyField>& blocks,
                                           const Scene& scene, const CompositeOptions& options) {
  return render_distributed(comm, one_field_per_block(blocks), scene, options);
}

DistributedRenderResult render_distributed(Communicator& comm, const std::vector<FieldSet>& blocks,
                                           const Scene& scene, const CompositeOptions& options) {
  const Clock::time_point t_start = Clock::now();
  const int ranks = comm.size();

  // 1. Set-up: what every rank must agree on, this rank's block boxes (the
  //    domain slices exist in), for levels given as statistics the moments
  //    of each of its blocks, and for slices without a range their fields'
  //    extrema.
  const Fingerprint mine = fingerprint(scene, options);
  std::optional<Box3> box;
  std::vector<Box3> block_boxes;
  std::vector<Moments> block_moments;
  std::vector<ValueRange> slice_extrema;
  std::string error;
  try {
    const std::string iso_field = scene.isosurfaces.empty() ? std::string() : scene.isosurfaces.front().field;
    const std::vector<AnyField> iso_blocks = select_fields(blocks, iso_field, "scene.isosurfaces[0]");
    for (const AnyField& b : iso_blocks) {
      box = box ? union_box(*box, field_bounds(b)) : field_bounds(b);
      block_boxes.push_back(field_bounds(b));
    }
    if (has_level_statistics(scene))
      for (const AnyField& b : iso_blocks) block_moments.push_back(field_moments(b));
    slice_extrema =
        detail::slice_field_extrema(scene, blocks, detail::resolve_thread_count(scene.options.threads));
  } catch (...) {
    error = what_of(std::current_exception());
  }
  detail::ByteWriter setup;
  setup.put_vector(mine.values);
  setup.put<std::uint8_t>(box ? 1 : 0);
  setup.put(box.value_or(Box3{}));
  setup.put_vector(block_boxes);
  setup.put_vector(block_moments);
  setup.put_vector(slice_extrema);
  setup.put<std::uint8_t>(scene.output.empty() ? 0 : 1);
  const std::vector<ByteBuffer> setups = agree_and_gather(comm, error, setup.take());

  std::vector<std::vector<double>> fingerprints;
  std::optional<Box3> global_box;
  detail::SliceDomain slice_domain;
  Moments moments;
  std::vector<ValueRange> global_extrema(scene.slices.size(), ValueRange{std::numeric_limits<double>::infinity(),
                                                                         -std::numeric_limits<double>::infinity()});
  bool root_writes = false;
  std::vector<int> block_rank;  // the rank of each of slice_domain.boxes
  for (int r = 0; r < ranks; ++r) {
    detail::ByteReader in(setups[static_cast<std::size_t>(r)], "render_distributed set-up");
    fingerprints.push_back(in.get_vector<double>());
    const bool has_box = in.get<std::uint8_t>() != 0;
    const Box3 b = in.get<Box3>();
    if (has_box) global_box = global_box ? union_box(*global_box, b) : b;
    // Rank order, then block order: the owner order of slice points.
    if (r == comm.rank()) slice_domain.first_local = slice_domain.boxes.size();
    for (const Box3& block_box : in.get_vector<Box3>()) {
      slice_domain.boxes.push_back(block_box);
      block_rank.push_back(r);
    }
    // In rank order, block by block: the same merges as one process given
    // every rank's blocks in rank order, so the same bits.
    for (const Moments& m : in.get_vector<Moments>()) moments = merge_moments(moments, m);
    const std::vector<ValueRange> extrema = in.get_vector<ValueRange>();
    for (std::size_t k = 0; k < std::min(extrema.size(), global_extrema.size()); ++k) {
      global_extrema[k].lo = std::min(global_extrema[k].lo, extrema[k].lo);
      global_extrema[k].hi = std::max(global_extrema[k].hi, extrema[k].hi);
    }
    const bool writes = in.get<std::uint8_t>() != 0;
    if (r == 0) root_writes = writes;
  }
  // From here on every decision uses data every rank holds alike.
  require_same_scene(mine, fingerprints);
  require_disjoint_rank_blocks(slice_domain.boxes, block_rank);
  if (!global_box) throw InvalidArgument("render_distributed: no rank has a block to render");
  Scene resolved = has_level_statistics(scene) ? resolve_level_statistics(scene, moments) : scene;
  resolved = detail::with_slice_ranges(resolved, global_extrema);
  if (!resolved.camera) resolved.camera = default_camera(*global_box, scene.width, scene.height);
  const Camera camera = *resolved.camera;

  // 2. This rank's layer.
  DistributedRenderResult result;
  RenderResult local;
  PixelRect bounds;
  try {
    if (!blocks.empty()) {
      local = detail::render_local_in_domain(blocks, resolved, &slice_domain);
      for (const Box3& b : block_boxes)
        bounds = union_rect(bounds, detail::screen_footprint(camera, scene.width, scene.height, b));
    }
  } catch (...) {
    error = what_of(std::current_exception());
  }
  const RenderStats& ls = local.stats;
  const WireStats wire{ls.stages.block_survey,
                       ls.stages.ray_queue,
                       ls.stages.ray_casting,
                       ls.stages.compaction,
                       ls.stages.slices,
                       ls.rays_queued,
                       ls.batch_steps,
                       ls.lane_steps,
                       ls.samples,
                       ls.hits,
                       ls.slice_pixels,
                       ls.walk,
                       static_cast<std::int32_t>(blocks.size()),
                       ls.threads,
                       ls.batch_size};
  detail::ByteWriter rendered;
  rendered.put(wire);
  rendered.put_string(ls.backend);
  rendered.put_string(ls.simd_target);
  const std::vector<ByteBuffer> renders = agree_and_gather(comm, error, rendered.take());

  RenderStats& stats = result.stats;
  stats.threads_per_rank.clear();  // the local render's entry; every rank's follows
  for (int r = 0; r < ranks; ++r) {
    detail::ByteReader in(renders[static_cast<std::size_t>(r)], "render_distributed statistics");
    const WireStats s = in.get<WireStats>();
    const std::string backend = in.get_string(), simd = in.get_string();
    // The slowest rank sets each stage's time; work adds up.
    stats.stages.block_survey = std::max(stats.stages.block_survey, s.block_survey);
    stats.stages.ray_queue = std::max(stats.stages.ray_queue, s.ray_queue);
    stats.stages.ray_casting = std::max(stats.stages.ray_casting, s.ray_casting);
    stats.stages.compaction = std::max(stats.stages.compaction, s.compaction);
    stats.stages.slices = std::max(stats.stages.slices, s.slices);
    stats.slice_pixels += s.slice_pixels;
    stats.rays_queued += s.rays_queued;
    stats.batch_steps += s.batch_steps;
    stats.lane_steps += s.lane_steps;
    stats.samples += s.samples;
    stats.hits += s.hits;
    stats.walk.add(s.walk);
    stats.blocks += s.blocks;
    stats.threads = std::max(stats.threads, s.threads);
    stats.threads_per_rank.push_back(s.threads);
    if (s.blocks > 0 && stats.backend.empty()) {
      stats.backend = backend;
      stats.simd_target = simd;
      stats.batch_size = s.batch_size;
    }
  }
  stats.ranks = ranks;
  stats.pixels = static_cast<std::uint64_t>(scene.width) * static_cast<std::uint64_t>(scene.height);

  // 3. Compositing, then the background.
  const Clock::time_point t_comp = Clock::now();
  CompositeOperator op = CompositeOperator::depth;
  if (options.mode == CompositeMode::ordered_over) {
    op = CompositeOperator::over;
  } else if (options.mode == CompositeMode::automatic) {
    // Anything translucent (a volume, a surface or slice below opacity 1)
    // needs the ranks in visibility order.
    if (resolved.volume) op = CompositeOperator::over;
    for (const Isosurface& s : resolved.isosurfaces)
      if (s.opacity < 1.0f) op = CompositeOperator::over;
    for (const Slice& s : resolved.slices)
      if (s.opacity < 1.0f) op = CompositeOperator::over;
  }
  LayerContribution contribution{std::move(local.image), bounds, blocks.empty() ? std::nullopt : box};
  result.image = composite_layers(comm, std::move(contribution), camera, scene.width, scene.height, op, options,
                                  &result.composite);
  if (result.image.width() != 0) flatten_onto_background(result.image, scene.background, scene.options.threads);
  stats.stages.compositing = seconds_since(t_comp);

  // 4. Output on the image's rank, and agreement on whether it worked.
  if (root_writes) {
    const Clock::time_point t_out = Clock::now();
    error.clear();
    if (comm.rank() == options.image_rank) {
      try {
        write_image(result.image, scene.output, scene.output_options);
      } catch (...) {
        error = what_of(std::current_exception());
      }
    }
    agree_and_gather(comm, error, {});
    stats.stages.output = seconds_since(t_out);
  }
  stats.total = seconds_since(t_start);
  return result;
}

}  // namespace vismo
