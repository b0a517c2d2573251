// Seeded marching problems (fields, isosurfaces, rays) that every backend
// renders, and the comparison of a backend's pixels with the scalar ones.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "backends.hpp"
#include "vismo/camera.hpp"
#include "vismo/field.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/marcher.hpp"
#include "vismo/detail/kernels/march_types.hpp"
#include "vismo/detail/kernels/scene_types.hpp"
#include "vismo/detail/block_table.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace vismo_test {

/// Batch sizes: one lane, odd, one AVX-512 vector, the default N - 1 and N
/// (all in the default's storage), and the smallest size of the larger
/// storage (vismo::detail::kBatchStorages).
inline constexpr int kTestBatchSizes[] = {1, 3, 16, 255, 256, 257};

/// plateau: nodes at 0, 1 or 2 with level 1, so that samples land exactly
/// on the level. checkerboard: nodes alternate 0 and 2, so the central
/// differences of the interpolant vanish wherever x +- 1 round alike.
enum class FieldKind { random, sphere, plateau, checkerboard };
enum class Layout { contiguous, z_fastest_with_ghosts };

/// What to build: the field's values, layout and element type, and how
/// many isosurfaces (several with opacity < 1 exercise front-to-back blending).
struct CaseSpec {
  FieldKind kind = FieldKind::random;
  Layout layout = Layout::contiguous;
  bool double_values = false;
  int isosurfaces = 1;
  std::uint32_t seed = 1;
  bool adaptive = false;  ///< adaptive stepping, the hit correction and near-miss checks
};

inline std::string case_name(const CaseSpec& s) {
  const char* const kinds[] = {"Random", "Sphere", "Plateau", "Checkerboard"};
  const char* kind = kinds[static_cast<int>(s.kind)];
  return std::string(kind) + (s.layout == Layout::contiguous ? "" : "Strided") +
         (s.double_values ? "Double" : "Float") + std::to_string(s.isosurfaces) + "Iso" +
         (s.adaptive ? "Adaptive" : "") + std::to_string(s.seed);
}

/// A block, its isosurfaces, and the rays of a random camera in chunks of
/// random length (so that batches carry live lanes from queue to queue).
struct MarchCase {
  std::vector<float> float_storage;
  std::vector<double> double_storage;
  vismo::AnyField field;
  vismo::detail::IsoParams iso;
  vismo::Camera camera = vismo::Camera::perspective({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30);
  int width = 0, height = 0;
  std::vector<vismo::detail::RayQueue> chunks;
  std::size_t rays = 0;
  // Block skipping with a random macro-cell size (1 = no skipping benefit,
  // large = one cell): the active runs every backend must march alike.
  vismo::detail::BlockTable table;
  std::vector<std::uint8_t> active_cells, skip, full;
  std::vector<std::int32_t> skip_words;
  vismo::detail::ActiveGrid active;
};

inline MarchCase make_case(const CaseSpec& spec) {
  std::mt19937 rng(spec.seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto integer = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };

  MarchCase c;
  const vismo::Dims3 dims{integer(6, 20), integer(6, 20), integer(6, 20)};
  const int ghost = spec.layout == Layout::contiguous ? 0 : 1;
  const std::int64_t ax = dims.x + 2 * ghost, ay = dims.y + 2 * ghost, az = dims.z + 2 * ghost;
  const vismo::Vec3d spacing{uniform(0.5, 1.5), uniform(0.5, 1.5), uniform(0.5, 1.5)};
  const vismo::Vec3d origin{uniform(-3, 3), uniform(-3, 3), uniform(-3, 3)};
  const vismo::Vec3d extent{spacing.x * (dims.x - 1), spacing.y * (dims.y - 1), spacing.z * (dims.z - 1)};
  const vismo::Vec3d centre = origin + extent * 0.5;
  const double radius = 0.35 * std::min({extent.x, extent.y, extent.z});

  // Values for every allocated node, ghosts included, in (i, j, k) order.
  std::vector<double> nodes(static_cast<std::size_t>(ax * ay * az));
  vismo::Strides3 strides = spec.layout == Layout::contiguous ? vismo::Strides3{1, ax, ax * ay}
                                                               : vismo::Strides3{az * ay, az, 1};
  for (std::int64_t k = 0; k < az; ++k)
    for (std::int64_t j = 0; j < ay; ++j)
      for (std::int64_t i = 0; i < ax; ++i) {
        const vismo::Vec3d p = origin + vismo::mul(spacing, vismo::Vec3d{static_cast<double>(i - ghost),
                                                                         static_cast<double>(j - ghost),
                                                                         static_cast<double>(k - ghost)});
        double v = vismo::length(p - centre) / radius;
        if (spec.kind == FieldKind::random) v = uniform(0.0, 2.0);
        if (spec.kind == FieldKind::plateau) v = (integer(0, 3) + 1) / 2;  // half the nodes at the level
        if (spec.kind == FieldKind::checkerboard) v = (i + j + k) % 2 == 0 ? 2.0 : 0.0;
        nodes[static_cast<std::size_t>(i * strides.x + j * strides.y + k * strides.z)] = v;
      }
  const std::string name = case_name(spec);
  const vismo::FieldLayout layout{ghost, strides};
  if (spec.double_values) {
    c.double_storage = nodes;
    c.field = vismo::FieldView<double>(c.double_storage.data(), dims, origin, spacing, layout, name);
  } else {
    c.float_storage.assign(nodes.begin(), nodes.end());
    c.field = vismo::FieldView<float>(c.float_storage.data(), dims, origin, spacing, layout, name);
  }

  c.iso.count = spec.isosurfaces;
  for (int k = 0; k < spec.isosurfaces; ++k) {
    c.iso.level[k] = static_cast<float>(spec.isosurfaces == 1 ? 1.0 : 0.5 + k * (1.0 / spec.isosurfaces));
    c.iso.red[k] = 0.3f + 0.2f * k;
    c.iso.green[k] = 0.9f - 0.1f * k;
    c.iso.blue[k] = 0.5f;
    c.iso.opacity[k] = spec.isosurfaces == 1 ? 1.0f : 0.45f;
  }
  c.iso.refine_iterations = integer(0, 4);

  // A random perspective camera outside the block, looking near its centre.
  const vismo::Vec3d dir = vismo::normalize(vismo::Vec3d{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)});
  const double diagonal = vismo::length(extent);
  const vismo::Vec3d eye = centre + dir * (diagonal * uniform(1.0, 2.0));
  const vismo::Vec3d target = centre + vismo::Vec3d{uniform(-0.1, 0.1), uniform(-0.1, 0.1), uniform(-0.1, 0.1)} * diagonal;
  c.camera = vismo::Camera::perspective(eye, target, {0, 1, 0}, uniform(35, 55));
  c.iso.light = vismo::vec_cast<float>(c.camera.forward());
  c.width = integer(90, 140);
  c.height = integer(60, 100);
  const float step = static_cast<float>(uniform(0.3, 2.0));

  c.table = std::visit([&](const auto& view) { return vismo::detail::build_block_table(view, integer(1, 24), 1); }, c.field);
  c.active_cells = vismo::detail::active_blocks(c.table, c.iso.level, c.iso.count);
  c.skip = vismo::detail::skip_distances(c.active_cells, c.table.cells, 16);
  c.active = vismo::detail::ActiveGrid{c.active_cells.data(), c.skip.data(),
                               {c.table.cells[0], c.table.cells[1], c.table.cells[2]},
                               static_cast<float>(c.table.block_size)};
  c.full = vismo::detail::full_distances(c.active_cells, c.table.cells, 16);
  c.active.full = c.full.data();
  // Every other pair of seeds takes the default backend's batched (SIMD)
  // traversal, the others the reference: the marchers must not care.
  if (spec.seed / 2 % 2 == 1) {
    c.skip_words.resize(c.skip.size());
    vismo::detail::pack_skip_words(c.skip.data(), nullptr, nullptr, c.skip.size(), c.skip_words.data(), c.full.data());
    c.active.skip_words = c.skip_words.data();
    c.active.search_runs = vismo::detail::find_backend(vismo::Backend::automatic)->active_run_search;
  }
  if (spec.adaptive) {
    // The adaptive cases also take the hit correction and its near-miss
    // checks, as render() does by default.
    float second[3];
    std::visit([&](const auto& view) {
      vismo::detail::active_max_difference(view, c.table, c.active_cells, c.active.max_difference, 1, second);
    }, c.field);
    c.active.correction_bound = vismo::detail::quadratic_correction_bound(second);
    c.iso.quadratic_hits = true;
  }

  vismo::detail::RayQueue all;
  const vismo::Box3 box = vismo::field_bounds(c.field);
  const vismo::detail::BlockFrame frame{box, origin, spacing};
  vismo::detail::build_ray_queue(c.camera, c.width, c.height, vismo::PixelRect{0, 0, c.width, c.height}, frame, c.active,
                         step, nullptr, nullptr, c.iso.opaque_threshold, all);
  c.rays = all.size();
  for (std::size_t from = 0; from < all.size();) {
    const std::size_t take = std::min<std::size_t>(all.size() - from, static_cast<std::size_t>(integer(1, 300)));
    vismo::detail::RayQueue q;
    for (std::size_t r = from; r < from + take; ++r)
      q.push_back(all.pixel[r], {all.ox[r], all.oy[r], all.oz[r]}, {all.dx[r], all.dy[r], all.dz[r]},
                  all.t_start[r], all.t_end[r], all.t_exit[r], all.dt[r], all.t_base[r]);
    c.chunks.push_back(std::move(q));
    from += take;
  }
  return c;
}

/// The pixels a backend produced for a case, and its counters.
struct MarchResult {
  std::vector<float> rgba, depth, normals;
  vismo::detail::MarchCounters counters;
};

inline MarchResult march(const vismo::detail::BackendOps& backend, int batch_size, const MarchCase& c) {
  const std::size_t pixels = static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height);
  MarchResult r;
  r.rgba.assign(4 * pixels, 0.0f);
  r.depth.assign(pixels, std::numeric_limits<float>::infinity());
  r.normals.assign(3 * pixels, 0.0f);
  const vismo::detail::PixelSink sink{r.rgba.data(), r.depth.data(), r.normals.data()};
  std::unique_ptr<vismo::detail::Marcher> marcher = backend.make_marcher(batch_size, vismo::detail::MarchKind::isosurfaces);
  vismo::detail::SceneParams params;
  params.iso = c.iso;
  std::visit(
      [&](const auto& view) {
        using T = typename std::decay_t<decltype(view)>::value_type;
        vismo::detail::SceneGrids<T> grids;
        grids.field[0] = vismo::detail::make_grid_access(view);
        grids.count = 1;
        const vismo::detail::BlockMarch<T> block{&grids, &c.active, &params};
        for (const vismo::detail::RayQueue& q : c.chunks) {
          std::size_t next = 0;
          marcher->march(block, q, next, sink, false, r.counters);
          EXPECT_EQ(next, q.size()) << "a non-draining march must take the whole queue";
        }
        const vismo::detail::RayQueue none;
        std::size_t next = 0;
        marcher->march(block, none, next, sink, true, r.counters);
      },
      c.field);
  EXPECT_EQ(marcher->live(), 0u) << "draining must finish every ray";
  return r;
}

/// How far a result is from the reference, over the pixels both hit.
struct Difference {
  int coverage_mismatches = 0;  ///< pixels hit by one and not the other
  int grazing_mismatches = 0;   ///< of those, where the view ray grazes the surface
  int both_hit = 0;
  double max_depth_error_h = 0;  ///< world depth difference / smallest spacing
  double max_normal_error_deg = 0;
  double max_rgba_error = 0;
};

/// |cos| between the view ray and a world normal below which a hit counts
/// as grazing: one float rounding moves such a crossing in or out of a step.
inline constexpr double kGrazingCos = 0.1;

inline Difference compare(const MarchCase& c, const MarchResult& ref, const MarchResult& got) {
  Difference d;
  const vismo::Vec3d spacing = std::visit([](const auto& v) { return v.spacing(); }, c.field);
  const double h = std::min({spacing.x, spacing.y, spacing.z});
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * static_cast<std::size_t>(c.width) + static_cast<std::size_t>(x);
      const bool hit_ref = std::isfinite(ref.depth[p]), hit_got = std::isfinite(got.depth[p]);
      if (hit_ref != hit_got) {
        ++d.coverage_mismatches;
        const float* n = (hit_ref ? ref.normals : got.normals).data() + 3 * p;
        const vismo::Vec3d dir = c.camera.ray(x + 0.5, y + 0.5, c.width, c.height).direction;
        if (std::fabs(n[0] * dir.x + n[1] * dir.y + n[2] * dir.z) < kGrazingCos) ++d.grazing_mismatches;
        continue;
      }
      for (int ch = 0; ch < 4; ++ch)
        d.max_rgba_error = std::max(d.max_rgba_error, static_cast<double>(std::fabs(ref.rgba[4 * p + ch] - got.rgba[4 * p + ch])));
      if (!hit_ref) continue;
      ++d.both_hit;
      d.max_depth_error_h = std::max(d.max_depth_error_h, std::fabs(static_cast<double>(ref.depth[p]) - got.depth[p]) / h);
      double dot = 0;
      for (int a = 0; a < 3; ++a) dot += static_cast<double>(ref.normals[3 * p + a]) * got.normals[3 * p + a];
      d.max_normal_error_deg =
          std::max(d.max_normal_error_deg, std::acos(std::clamp(dot, -1.0, 1.0)) * 180.0 / 3.14159265358979323846);
    }
  return d;
}

/// Tolerances of a backend whose mul_add is fused (Highway on AVX2 and
/// AVX-512) against scalar code, which rounds the product first. The field
/// values differ by an ulp or two; a crossing then moves by about
/// ulp / |df/dt|, so hits stay put except where the ray grazes the surface.
inline constexpr double kMaxDepthErrorH = 2e-3;      ///< world depth, in units of the smallest spacing
inline constexpr double kMaxNormalErrorDeg = 0.1;    ///< angle between first-hit normals
inline constexpr double kMaxRgbaError = 1e-3;        ///< premultiplied colour and alpha
inline constexpr double kMaxMismatchShare = 0.005;   ///< coverage mismatches per pixel hit, all grazing

inline void expect_close_to_reference(const MarchCase& c, const MarchResult& ref, const MarchResult& got) {
  const Difference d = compare(c, ref, got);
  EXPECT_EQ(d.coverage_mismatches, d.grazing_mismatches) << "a non-grazing pixel changed coverage";
  EXPECT_LE(d.coverage_mismatches, std::max(1.0, kMaxMismatchShare * d.both_hit));
  EXPECT_LE(d.max_depth_error_h, kMaxDepthErrorH);
  EXPECT_LE(d.max_normal_error_deg, kMaxNormalErrorDeg);
  EXPECT_LE(d.max_rgba_error, kMaxRgbaError);
}

/// What the counters must satisfy whatever the backend: every ray steps at
/// least once, no step has more live lanes than the batch, samples include
/// every step, and compaction ran and was timed.
inline void expect_consistent_counters(const vismo::detail::MarchCounters& k, int batch_size, std::size_t rays) {
  EXPECT_GE(k.lane_steps, rays);
  EXPECT_LE(k.lane_steps, k.batch_steps * static_cast<std::uint64_t>(batch_size));
  EXPECT_GE(k.samples, k.lane_steps);
  EXPECT_GE(k.compactions, 1u);
  EXPECT_GT(k.compaction_ticks, 0u);
}

/// The pixels whose first-hit normal is the zero-gradient fallback (-light).
inline int facing_light(const MarchCase& c, const MarchResult& r) {
  int count = 0;
  for (std::size_t p = 0; p < r.depth.size(); ++p)
    count += std::isfinite(r.depth[p]) && r.normals[3 * p] == -c.iso.light.x &&
             r.normals[3 * p + 1] == -c.iso.light.y && r.normals[3 * p + 2] == -c.iso.light.z;
  return count;
}

/// Cases for the refinement and normal modes: smooth fields, which every
/// backend must match within the fused multiply-add tolerances, and with
/// `exact_fields` the plateau and checkerboard, whose exact values only a
/// backend rounding as the scalar one does reproduces hit for hit.
inline std::vector<CaseSpec> mode_case_specs(bool exact_fields) {
  std::vector<CaseSpec> specs = {{FieldKind::sphere, Layout::contiguous, false, 1, 101},
                                 {FieldKind::random, Layout::z_fastest_with_ghosts, false, 3, 102}};
  if (exact_fields) {
    specs.push_back({FieldKind::plateau, Layout::contiguous, false, 1, 103});
    specs.push_back({FieldKind::checkerboard, Layout::z_fastest_with_ghosts, true, 1, 104});
    specs.push_back({FieldKind::checkerboard, Layout::contiguous, false, 3, 105});
  }
  return specs;
}

/// Every refinement mode (linear, Illinois, bisection) with every normal
/// mode (central, forward, none) and a short and a long refinement: the
/// backend at `batch` against the scalar one-lane result of the same mode,
/// bit for bit if `exact`. The checkerboard must reach the zero-gradient
/// fallback, or it tests nothing.
inline void expect_modes_match(const vismo::detail::BackendOps& scalar,
                               const vismo::detail::BackendOps& backend, int batch, bool exact,
                               const std::vector<CaseSpec>& specs) {
  for (const CaseSpec& spec : specs) {
    MarchCase problem = make_case(spec);
    for (int refinement = 0; refinement < vismo::detail::kExactRefinement; ++refinement)
      for (int normals = 0; normals < 3; ++normals)
        for (int iterations : {1, 4}) {
          SCOPED_TRACE(case_name(spec) + " refinement " + std::to_string(refinement) + " normals " +
                       std::to_string(normals) + " iterations " + std::to_string(iterations));
          problem.iso.refinement = refinement;
          problem.iso.normals = normals;
          problem.iso.refine_iterations = iterations;
          const MarchResult ref = march(scalar, 1, problem);
          ASSERT_GT(ref.counters.hits, 10u);
          if (spec.kind == FieldKind::checkerboard && normals == 0) {
            EXPECT_GT(facing_light(problem, ref), 0);
          }
          const MarchResult got = march(backend, batch, problem);
          if (exact) {
            EXPECT_EQ(got.depth, ref.depth);
            EXPECT_EQ(got.rgba, ref.rgba);
            EXPECT_EQ(got.normals, ref.normals);
            EXPECT_EQ(got.counters.samples, ref.counters.samples);
            EXPECT_EQ(got.counters.hits, ref.counters.hits);
          } else {
            expect_close_to_reference(problem, ref, got);
          }
        }
  }
}

/// Seeded cases: both field kinds, both layouts, float and double, one
/// opaque isosurface or three translucent ones.
inline std::vector<CaseSpec> all_case_specs() {
  std::vector<CaseSpec> specs;
  std::uint32_t seed = 11;
  for (FieldKind kind : {FieldKind::random, FieldKind::sphere})
    for (Layout layout : {Layout::contiguous, Layout::z_fastest_with_ghosts})
      for (bool dbl : {false, true})
        for (int iso : {1, 3})
          for (int repeat = 0; repeat < 2; ++repeat)
            specs.push_back(CaseSpec{kind, layout, dbl, iso, seed++, repeat == 1});
  return specs;
}

}  // namespace vismo_test
