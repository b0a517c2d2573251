// The ray queue: only rays that meet a block's box (the paper's section 2.1.2
// step 1), set up in the block's index space so far-away origins keep precision.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "vismo/detail/active_run_search.hpp"
#include "vismo/detail/block_table.hpp"
#include "vismo/camera.hpp"
#include "vismo/detail/ray_fields.hpp"
#include "vismo/pixel_rect.hpp"
#include "vismo/vec3.hpp"

namespace vismo::detail {

/// Rays in structure-of-arrays layout, in the order they will be marched:
/// the fields a RayBatch takes (QueuedRayFields), and [t_start, t_end], the
/// first run of active macro cells the ray must march.
struct RayQueue : QueuedRayFields<VectorArrays> {
  std::vector<float> t_start;

  /// Rays in the queue: entries [0, size()) of every array are valid (the
  /// arrays may be longer; they keep their capacity across clear()).
  std::size_t size() const { return count_; }
  void clear() {
    count_ = 0;
    walk = {};
  }
  /// The first-run searches of the rays appended since clear().
  WalkCounters walk;
  /// Makes room for `n` rays in total without reallocating while appending.
  void reserve(std::size_t n) {
    if (pixel.size() >= n) return;
    for_each_queued_field([n](auto& field) { field.resize(n); }, *this);
    t_start.resize(n);
  }
  /// Appends one ray; reserve() must have made room. `stop` is its t_stop
  /// (NaN: its exit).
  void append(std::int32_t p, Vec3f o, Vec3f d, float start, float end, float exit, float step, float base,
              float stop = std::numeric_limits<float>::quiet_NaN()) {
    const std::size_t i = count_++;
    set_segment(i, o, d, exit);
    pixel[i] = p;
    t_start[i] = start;
    t_end[i] = end;
    dt[i] = step;
    t_base[i] = base;
    t_stop[i] = stop == stop ? stop : exit;
  }
  /// reserve(size() + 1) then append(): for callers that do not know the count.
  void push_back(std::int32_t p, Vec3f o, Vec3f d, float start, float end, float exit, float step, float base,
                 float stop = std::numeric_limits<float>::quiet_NaN()) {
    if (count_ == pixel.size()) reserve(2 * count_ + 16);
    append(p, o, d, start, end, exit, step, base, stop);
  }

 private:
  std::size_t count_ = 0;
};

/// Where a block sits: world p maps to index space (p - origin) / spacing,
/// and the block covers `box` (world). With `lattice` (a block with a
/// GridPlacement in an isosurface scene) its rays are set up in the global
/// frame instead (global_frame.hpp): origin at their entry into `domain`
/// (the global grid's world box, whose low corner is global node 0), in
/// global grid units, the block's first node being `node_offset` there.
/// `box` is where its rays are set up and its macro cells met; it is the
/// block's own box (FieldView::bounds()) but in a lattice march of segments,
/// whose box reaches `reach_below` (world) below the block's first node
/// into its low ghost layers (enter_segment_lattice, mixed_scene.cpp).
/// `bounds` is the block's own box all the same (visibility order).
struct BlockFrame {
  Box3 box;
  Vec3d origin;
  Vec3d spacing;
  bool lattice = false;
  bool lattice_steps = false;  ///< and steps on the lattice (not the exact mode's cell walk)
  Box3 domain{};
  Vec3d node_offset{};
  Vec3d reach_below{};
  Box3 bounds = box;
};

/// Intersects a ray with the closed box: on a hit, [t_enter, t_exit] is the
/// world-t interval inside it, with t_enter >= 0 (a camera inside the box
/// enters at 0). Robust to zero direction components (handled as "inside the
/// slab or not"), rays in the plane of a face, and rays through edges or
/// corners (a zero-length interval counts as a hit).
/// offset / d, or the infinity of its sign where that overflows (d
/// subnormal), found without dividing: the division would raise FE_OVERFLOW
/// in a host that traps it. |d| < 1 keeps |d| * max finite.
inline double face_distance(double offset, double d) {
  const bool overflows = std::fabs(d) < 1.0 && std::fabs(offset) > std::fabs(d) * std::numeric_limits<double>::max();
  if (!overflows) return offset / d;
  return (offset < 0.0) == (d < 0.0) ? std::numeric_limits<double>::infinity()
                                     : -std::numeric_limits<double>::infinity();
}

inline bool intersect_box(const Ray& ray, const Box3& box, double& t_enter, double& t_exit) {
  double t_near = 0.0;
  double t_far = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    const double o = ray.origin[axis], d = ray.direction[axis];
    const double lo = box.lo[axis], hi = box.hi[axis];
    if (d == 0.0) {
      if (o < lo || o > hi) return false;
      continue;
    }
    // Division rather than a reciprocal: (lo - o) * (1/d) is NaN when d is
    // subnormal and lo == o; (lo - o) / d is then 0.
    double ta = face_distance(lo - o, d), tb = face_distance(hi - o, d);
    if (ta > tb) std::swap(ta, tb);
    t_near = std::max(t_near, ta);
    t_far = std::min(t_far, tb);
  }
  if (!(t_near <= t_far)) return false;
  t_enter = t_near;
  t_exit = t_far;
  return true;
}

/// A conservative pixel rectangle containing every pixel whose ray can meet
/// the box; the whole image when the box reaches behind the eye.
inline PixelRect screen_footprint(const Camera& camera, int width, int height, const Box3& box) {
  const PixelRect full{0, 0, width, height};
  const double aspect = static_cast<double>(width) / height;
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3d p{(corner & 1) ? box.hi.x : box.lo.x, (corner & 2) ? box.hi.y : box.lo.y,
                  (corner & 4) ? box.hi.z : box.lo.z};
    const Vec3d q = p - camera.eye();
    double u = dot(q, camera.right()), v = dot(q, camera.up());
    if (camera.projection() == Projection::perspective) {
      const double z = dot(q, camera.forward());
      if (!(z > 1e-12 * (1.0 + length(q)))) return full;
      u /= z;
      v /= z;
    }
    const double px = (u / (camera.half_height() * aspect) + 1.0) * 0.5 * width;
    const double py = (1.0 - v / camera.half_height()) * 0.5 * height;
    x_min = std::min(x_min, px);
    x_max = std::max(x_max, px);
    y_min = std::min(y_min, py);
    y_max = std::max(y_max, py);
  }
  // One pixel of margin absorbs rounding; the slab test decides exactly.
  const auto clamp_to = [](double v, int hi) {
    return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(hi) + 1.0));
  };
  PixelRect r{clamp_to(std::floor(x_min) - 1, width), clamp_to(std::floor(y_min) - 1, height),
              clamp_to(std::ceil(x_max) + 1, width), clamp_to(std::ceil(y_max) + 1, height)};
  return intersect(r, full);
}

/// Lower bounds, per pixel of `rect` (row-major, `stride` floats a row), of
/// the world distance from each pixel's ray origin to the nearest active
/// macro cell its ray can meet; +inf where none can. Built from the cells'
/// conservative screen rectangles (render.cpp): the first-run search starts
/// there instead of walking the empty cells in front of the surface, and
/// pixels at +inf are never set up.
struct NearBounds {
  const float* t = nullptr;
  PixelRect rect;
  int stride = 0;
  float at(int x, int y) const {
    return t[static_cast<std::size_t>(y - rect.y0) * static_cast<std::size_t>(stride) +
             static_cast<std::size_t>(x - rect.x0)];
  }
};

/// The world distance from the ray origin of every pixel to `box` is at
/// least this (perspective: from the eye; orthographic: along the view axis
/// from the image plane); 0 when the box holds the eye or reaches behind it.
inline double distance_lower_bound(const Camera& camera, const Box3& box) {
  if (camera.projection() == Projection::perspective) {
    double squared = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      const double e = camera.eye()[axis];
      const double gap = e < box.lo[axis] ? box.lo[axis] - e : (e > box.hi[axis] ? e - box.hi[axis] : 0.0);
      squared += gap * gap;
    }
    return std::sqrt(squared);
  }
  double nearest = std::numeric_limits<double>::infinity();
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3d p{(corner & 1) ? box.hi.x : box.lo.x, (corner & 2) ? box.hi.y : box.lo.y,
                  (corner & 4) ? box.hi.z : box.lo.z};
    nearest = std::min(nearest, dot(p - camera.eye(), camera.forward()));
  }
  return std::max(nearest, 0.0);
}

/// The set-up of up to kMax candidate pixels of one image row: their camera
/// rays, slab tests against the block's box and index-space segments
/// (RaySegment, out), as structure of arrays (padded, so SIMD code needs no
/// remainder loop).
struct RowRays : RaySegment<LaneArrays<64 + kMaxSimdLanes>> {
  static constexpr std::size_t kPadded = FieldStorage::kLanes;
  static constexpr std::size_t kMax = kPadded - kMaxSimdLanes;
  alignas(64) std::int32_t x[kPadded];     ///< in: the pixels' columns
  alignas(64) std::int32_t hit[kPadded];   ///< out: 1 where the ray meets the box
  alignas(64) double t_enter[kPadded];     ///< out: world t of the entry (>= 0)
  alignas(64) float dt[kPadded];           ///< out: world step
};

/// Fills rays [0, count) of `rows` for image row y. Implementations must
/// agree bit for bit with setup_row_rays (the reference below): the queue,
/// and so the image, must not depend on which one runs.
using RowRaySetup = void (*)(const Camera& camera, int width, int height, const BlockFrame& block,
                             float step_voxels, int y, std::size_t count, RowRays& rows);

/// The reference set-up, one ray at a time in double precision.
inline void setup_row_rays(const Camera& camera, int width, int height, const BlockFrame& block, float step_voxels,
                           int y, std::size_t count, RowRays& rows) {
  const Vec3d inv_spacing{1.0 / block.spacing.x, 1.0 / block.spacing.y, 1.0 / block.spacing.z};
  for (std::size_t k = 0; k < count; ++k) {
    const Ray ray = camera.ray(rows.x[k] + 0.5, y + 0.5, width, height);
    double t0 = 0.0, t1 = 0.0;
    rows.hit[k] = intersect_box(ray, block.box, t0, t1) ? 1 : 0;
    if (rows.hit[k] == 0) continue;
    // The entry point in double, then index space: far-away cameras and
    // origins lose nothing before the float conversion.
    const Vec3d entry = mul(ray.origin + ray.direction * t0 - block.origin, inv_spacing);
    const Vec3d d = mul(ray.direction, inv_spacing);
    rows.t_enter[k] = t0;
    rows.set_segment(k, vec_cast<float>(entry), vec_cast<float>(d), static_cast<float>(t1 - t0));
    rows.dt[k] = static_cast<float>(step_voxels / length(d));
  }
}

/// What the lattice set-up adds to a row's rays (RowRays): the global
/// origin, and where the ray enters the block and leaves the domain (t in
/// the global frame).
struct LatticeRows {
  float ox[RowRays::kPadded], oy[RowRays::kPadded], oz[RowRays::kPadded];
  float t_in[RowRays::kPadded];
  float t_stop[RowRays::kPadded];
};

/// setup_row_rays in the global frame of `block` (BlockFrame::lattice,
/// global_frame.hpp):
/// rows' segments hold the block's own origin (O minus the node offset, as
/// block_origin() takes it, for the run searches over its macro cells) and
/// t_exit, the block's exit, in the global frame; t_enter is the world
/// distance to the domain's entry (the rays' t_base). The reference, one ray
/// at a time in double, as setup_row_rays is.
inline void setup_lattice_rows(const Camera& camera, int width, int height, const BlockFrame& block,
                               float step_voxels, int y, std::size_t count, RowRays& rows, LatticeRows& lattice) {
  const Vec3d inv_spacing{1.0 / block.spacing.x, 1.0 / block.spacing.y, 1.0 / block.spacing.z};
  for (std::size_t k = 0; k < count; ++k) {
    const Ray ray = camera.ray(rows.x[k] + 0.5, y + 0.5, width, height);
    double t0 = 0.0, t1 = 0.0, g0 = 0.0, g1 = 0.0;
    rows.hit[k] = intersect_box(ray, block.box, t0, t1) && intersect_box(ray, block.domain, g0, g1) ? 1 : 0;
    if (rows.hit[k] == 0) continue;
    const Vec3f o = vec_cast<float>(mul(ray.origin + ray.direction * g0 - block.domain.lo, inv_spacing));
    const Vec3d d = mul(ray.direction, inv_spacing);
    const float stop = static_cast<float>(g1 - g0);
    const Vec3f offset = vec_cast<float>(block.node_offset);
    rows.t_enter[k] = g0;
    rows.set_segment(k, {o.x - offset.x, o.y - offset.y, o.z - offset.z}, vec_cast<float>(d),
                     std::min(static_cast<float>(t1 - g0), stop));
    rows.dt[k] = static_cast<float>(step_voxels / length(d));
    lattice.ox[k] = o.x;
    lattice.oy[k] = o.y;
    lattice.oz[k] = o.z;
    lattice.t_in[k] = static_cast<float>(std::max(0.0, t0 - g0));
    lattice.t_stop[k] = stop;
  }
}

/// Fills rays [0, count) of `rows` and `lattice` for image row y of a block
/// in its global frame; implementations agree bit for bit with
/// setup_lattice_rows, as RowRaySetup ones do with setup_row_rays.
using LatticeRowSetup = void (*)(const Camera& camera, int width, int height, const BlockFrame& block,
                                 float step_voxels, int y, std::size_t count, RowRays& rows, LatticeRows& lattice);

/// Appends to `queue` the rays of the pixels in `rect` that meet an active
/// macro cell of the block (`active`; the whole box counts when it has one
/// cell), skipping pixels whose `near` bound (when given, covering `rect`)
/// is +inf and pixels whose alpha (from blocks in front) already reaches
/// `opaque_threshold` when `rgba` is given. `step_voxels` sets each ray's
/// world step so that one step advances that many voxels in index space.
/// `setup` computes the rays, `lattice_setup` those of a lattice frame
/// (SIMD ones where the library has them).
/// `clip_depth` (when given: per pixel, row-major over the image, world
/// distance from the ray's origin, +inf for none) ends each ray there: opaque
/// slices hide what lies behind them, and a ray clipped before it enters the
/// block is not queued. `rgba` and `clip_depth` may hold a band of the
/// image's rows, starting at image pixel `first_pixel`; queued rays keep
/// their image pixel.
inline void build_ray_queue(const Camera& camera, int width, int height, PixelRect rect,
                            const BlockFrame& block, const ActiveGrid& active, float step_voxels,
                            const NearBounds* near, const float* rgba, float opaque_threshold,
                            RayQueue& queue, RowRaySetup setup = &setup_row_rays,
                            LatticeRowSetup lattice_setup = &setup_lattice_rows,
                            const float* clip_depth = nullptr, std::size_t first_pixel = 0) {
  queue.reserve(queue.size() + static_cast<std::size_t>(rect.area()));
  // Zeroed once per call (not per row): GCC cannot see that the set-up
  // writes every ray read below (-Wmaybe-uninitialized).
  RowRays rows{};
  LatticeRows lattice{};  // a lattice frame's rays (block.lattice)
  float t_near[RowRays::kMax];
  static_assert(RunQueries::kMax >= RowRays::kMax, "a row's rays are searched in one batch");
  RunQueries runs;
  std::size_t ray[RowRays::kMax];  // the row ray of each query
  for (int y = rect.y0; y < rect.y1; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    for (int x_begin = rect.x0; x_begin < rect.x1; x_begin += static_cast<int>(RowRays::kMax)) {
      const int x_end = std::min(rect.x1, x_begin + static_cast<int>(RowRays::kMax));
      // Candidates first, so that the set-up runs over whole vectors of them.
      std::size_t count = 0;
      for (int x = x_begin; x < x_end; ++x) {
        const float bound = near != nullptr ? near->at(x, y) : 0.0f;
        if (bound == std::numeric_limits<float>::infinity()) continue;
        if (rgba != nullptr && rgba[4 * (row - first_pixel + static_cast<std::size_t>(x)) + 3] >= opaque_threshold)
          continue;
        rows.x[count] = x;
        t_near[count++] = bound;
      }
      if (count == 0) continue;
      if (block.lattice)
        lattice_setup(camera, width, height, block, step_voxels, y, count, rows, lattice);
      else
        setup(camera, width, height, block, step_voxels, y, count, rows);
      // Then the first-run searches, all of the row's rays at once.
      std::size_t queries = 0;
      for (std::size_t k = 0; k < count; ++k) {
        if (rows.hit[k] == 0) continue;
        const std::size_t p = row + static_cast<std::size_t>(rows.x[k]);
        float t_exit = rows.t_exit[k];
        if (clip_depth != nullptr) {
          const double clip = clip_depth[p - first_pixel];
          if (!(clip > rows.t_enter[k])) continue;
          t_exit = std::min(t_exit, static_cast<float>(clip - rows.t_enter[k]));
          // A lattice ray stops at the domain's exit or at the slice.
          lattice.t_stop[k] = std::min(lattice.t_stop[k], static_cast<float>(clip - rows.t_enter[k]));
        }
        // The bound is a lower bound already (render.cpp leaves a margin);
        // before the entry the search starts at the entry.
        // (In a lattice frame t_enter is the domain's entry and the block's comes later.)
        const float t_in = block.lattice ? lattice.t_in[k] : 0.0f;
        const float t_from = std::max(t_in, static_cast<float>(static_cast<double>(t_near[k]) - rows.t_enter[k]));
        runs.set(queries, {rows.ox[k], rows.oy[k], rows.oz[k]}, {rows.dx[k], rows.dy[k], rows.dz[k]}, t_from, t_exit);
        ray[queries++] = k;
      }
      find_active_runs(active, queries, runs);
      for (std::size_t q = 0; q < queries; ++q) {
        if (runs.found[q] == 0) continue;
        const std::size_t k = ray[q];
        const Vec3f origin = block.lattice ? Vec3f{lattice.ox[k], lattice.oy[k], lattice.oz[k]}
                                           : Vec3f{rows.ox[k], rows.oy[k], rows.oz[k]};
        const float stop = block.lattice ? lattice.t_stop[k] : std::numeric_limits<float>::quiet_NaN();
        queue.append(static_cast<std::int32_t>(row + static_cast<std::size_t>(rows.x[k])), origin,
                     {rows.dx[k], rows.dy[k], rows.dz[k]}, runs.t_start[q], runs.t_end[q], runs.t_exit[q], rows.dt[k],
                     static_cast<float>(rows.t_enter[k]), stop);
      }
    }
  }
  queue.walk.add(runs.walk);
}

}  // namespace vismo::detail
