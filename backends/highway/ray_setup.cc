// The ray queue's per-row set-ups (camera rays, slab tests, index-space
// start), in a block's own frame and in the global frame of placed blocks,
// over Highway vectors of doubles, one target per CPU family and dispatched
// at run time. Every operation is the reference's (setup_row_rays,
// setup_lattice_rows) in the same order, without fused multiply-adds, and
// IEEE division, square root and conversion round alike in both: the two
// agree bit for bit.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "backends/highway/backend_highway.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "vismo/detail/slice_rows.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "backends/highway/ray_setup.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using DF = hn::Rebind<float, D>;
using DI = hn::Rebind<std::int32_t, D>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

// What Camera::ray computes per pixel of image row y, with its per-image
// terms hoisted (perspective rays: they all start at the eye).
struct RowCamera {
  RowCamera(const Camera& camera, int width, int height, int y)
      : w(width), half_height(camera.half_height()), aspect(w / height),
        v((1.0 - 2.0 * (y + 0.5) / height) * half_height), forward(camera.forward()), right(camera.right()),
        up(camera.up()), eye(camera.eye()) {}
  double w, half_height, aspect, v;
  Vec3d forward, right, up, eye;
};

// The pixel centres x + 0.5 of columns x[0, Lanes(d)).
HWY_INLINE V pixel_centres(D d, const std::int32_t* x) { return hn::Add(hn::PromoteTo(d, hn::LoadU(DI(), x)), hn::Set(d, 0.5)); }

// The unit directions of the rays through the row's pixel centres px.
HWY_INLINE void camera_directions(D d, const RowCamera& c, V px, V dir[3]) {
  const V u = hn::Mul(hn::Mul(hn::Sub(hn::Div(hn::Mul(hn::Set(d, 2.0), px), hn::Set(d, c.w)), hn::Set(d, 1.0)),
                              hn::Set(d, c.half_height)),
                      hn::Set(d, c.aspect));
  // forward + right * u + up * v, added in that order (as Vec3d does).
  const V v = hn::Set(d, c.v);
  for (int a = 0; a < 3; ++a)
    dir[a] = hn::Add(hn::Add(hn::Set(d, c.forward[a]), hn::Mul(hn::Set(d, c.right[a]), u)),
                     hn::Mul(hn::Set(d, c.up[a]), v));
  const V len = hn::Sqrt(hn::Add(hn::Add(hn::Mul(dir[0], dir[0]), hn::Mul(dir[1], dir[1])), hn::Mul(dir[2], dir[2])));
  for (int a = 0; a < 3; ++a) dir[a] = hn::Div(dir[a], len);
}

// intersect_box per lane: the lanes that hit, and their [t_near, t_far].
// Axes in order; a zero component tests the slab instead.
HWY_INLINE M slab_test(D d, const Vec3d& eye, const V dir[3], const Box3& box, V& t_near, V& t_far) {
  const V zero = hn::Zero(d);
  t_near = zero;
  t_far = hn::Set(d, std::numeric_limits<double>::infinity());
  M outside = hn::FirstN(d, 0);
  for (int a = 0; a < 3; ++a) {
    const V o = hn::Set(d, eye[a]);
    const V lo = hn::Set(d, box.lo[a]), hi = hn::Set(d, box.hi[a]);
    const M parallel = hn::Eq(dir[a], zero);
    outside = hn::Or(outside, hn::And(parallel, hn::Or(hn::Lt(o, lo), hn::Gt(o, hi))));
    // Parallel lanes divide by 1, not 0 (no FE_DIVBYZERO); their times are not used.
    const V divisor = hn::IfThenElse(parallel, hn::Set(d, 1.0), dir[a]);
    const V ta = hn::Div(hn::Sub(lo, o), divisor), tb = hn::Div(hn::Sub(hi, o), divisor);
    const M swapped = hn::Gt(ta, tb);
    const V t_lo = hn::IfThenElse(swapped, tb, ta), t_hi = hn::IfThenElse(swapped, ta, tb);
    // std::max(t_near, t_lo) and std::min(t_far, t_hi), NaN cases included.
    t_near = hn::IfThenElse(hn::AndNot(parallel, hn::Lt(t_near, t_lo)), t_lo, t_near);
    t_far = hn::IfThenElse(hn::AndNot(parallel, hn::Lt(t_hi, t_far)), t_hi, t_far);
  }
  return hn::AndNot(outside, hn::Le(t_near, t_far));
}

// Converts to float the lanes that hit and 0 for the others (the reference
// leaves them unset): their values may lie beyond float's range, whose
// conversion would overflow.
HWY_INLINE hn::Vec<DF> hit_lanes_to_float(M hit, V value) { return hn::DemoteTo(DF(), hn::IfThenElseZero(hit, value)); }

// (eye + dir * t - origin) * inv_spacing along one axis, in float.
HWY_INLINE hn::Vec<DF> index_point(D d, M hit, double eye, V dir, V t, double origin, V inv_spacing) {
  return hit_lanes_to_float(hit, hn::Mul(hn::Sub(hn::Add(hn::Set(d, eye), hn::Mul(dir, t)), hn::Set(d, origin)),
                                         inv_spacing));
}

// Stores the index-space directions (dir * inv_spacing) of rays [k, k +
// Lanes(d)) and their world step, step_voxels / |index direction|.
HWY_INLINE void store_index_steps(D d, const V dir[3], const V inv_spacing[3], float step_voxels, std::size_t k,
                                  RowRays& rows) {
  float* dir_out[3] = {rows.dx, rows.dy, rows.dz};
  V index_dir[3];
  for (int a = 0; a < 3; ++a) {
    index_dir[a] = hn::Mul(dir[a], inv_spacing[a]);
    hn::StoreU(hn::DemoteTo(DF(), index_dir[a]), DF(), dir_out[a] + k);
  }
  const V index_len = hn::Sqrt(hn::Add(hn::Add(hn::Mul(index_dir[0], index_dir[0]), hn::Mul(index_dir[1], index_dir[1])),
                                       hn::Mul(index_dir[2], index_dir[2])));
  hn::StoreU(hn::DemoteTo(DF(), hn::Div(hn::Set(d, static_cast<double>(step_voxels)), index_len)), DF(), rows.dt + k);
}

HWY_INLINE void load_inv_spacing(D d, const Vec3d& spacing, V inv_spacing[3]) {
  for (int a = 0; a < 3; ++a) inv_spacing[a] = hn::Set(d, 1.0 / spacing[a]);
}

void setup_row_rays_simd(const Camera& camera, int width, int height, const BlockFrame& block, float step_voxels,
                         int y, std::size_t count, RowRays& rows) {
  if (camera.projection() != Projection::perspective) {
    // Orthographic rays share one direction: rare enough to stay scalar.
    setup_row_rays(camera, width, height, block, step_voxels, y, count, rows);
    return;
  }
  const D d;
  const RowCamera row(camera, width, height, y);
  V inv_spacing[3];
  load_inv_spacing(d, block.spacing, inv_spacing);
  float* entry_out[3] = {rows.ox, rows.oy, rows.oz};
  for (std::size_t k = 0; k < count; k += hn::Lanes(d)) {
    V dir[3], t_near, t_far;
    camera_directions(d, row, pixel_centres(d, rows.x + k), dir);
    const M hit = slab_test(d, row.eye, dir, block.box, t_near, t_far);
    hn::StoreU(hn::DemoteTo(DI(), hn::IfThenElseZero(hit, hn::Set(d, 1.0))), DI(), rows.hit + k);
    hn::StoreU(t_near, d, rows.t_enter + k);
    for (int a = 0; a < 3; ++a)
      hn::StoreU(index_point(d, hit, row.eye[a], dir[a], t_near, block.origin[a], inv_spacing[a]), DF(),
                 entry_out[a] + k);
    hn::StoreU(hit_lanes_to_float(hit, hn::Sub(t_far, t_near)), DF(), rows.t_exit + k);
    store_index_steps(d, dir, inv_spacing, step_voxels, k, rows);
  }
}

// setup_lattice_rows over vectors: the same rays and slab tests, against
// the block's box and the domain.
void setup_lattice_rows_simd(const Camera& camera, int width, int height, const BlockFrame& block,
                             float step_voxels, int y, std::size_t count, RowRays& rows, LatticeRows& lattice) {
  if (camera.projection() != Projection::perspective) {
    setup_lattice_rows(camera, width, height, block, step_voxels, y, count, rows, lattice);
    return;
  }
  const D d;
  const DF df;
  const RowCamera row(camera, width, height, y);
  V inv_spacing[3];
  load_inv_spacing(d, block.spacing, inv_spacing);
  float* block_out[3] = {rows.ox, rows.oy, rows.oz};
  float* global_out[3] = {lattice.ox, lattice.oy, lattice.oz};
  for (std::size_t k = 0; k < count; k += hn::Lanes(d)) {
    V dir[3], t0, t1, g0, g1;
    camera_directions(d, row, pixel_centres(d, rows.x + k), dir);
    // Both tests on every lane (the reference skips the domain's after a
    // miss; the hit lanes are the same).
    const M in_box = slab_test(d, row.eye, dir, block.box, t0, t1);
    const M hit = hn::And(in_box, slab_test(d, row.eye, dir, block.domain, g0, g1));
    hn::StoreU(hn::DemoteTo(DI(), hn::IfThenElseZero(hit, hn::Set(d, 1.0))), DI(), rows.hit + k);
    hn::StoreU(g0, d, rows.t_enter + k);
    for (int a = 0; a < 3; ++a) {
      const hn::Vec<DF> o = index_point(d, hit, row.eye[a], dir[a], g0, block.domain.lo[a], inv_spacing[a]);
      hn::StoreU(o, df, global_out[a] + k);
      hn::StoreU(hn::Sub(o, hn::Set(df, static_cast<float>(block.node_offset[a]))), df, block_out[a] + k);
    }
    const hn::Vec<DF> stop = hit_lanes_to_float(hit, hn::Sub(g1, g0));
    const hn::Vec<DF> exit = hit_lanes_to_float(hit, hn::Sub(t1, g0));
    // std::min(exit, stop) and std::max(0.0, t0 - g0), NaN cases included.
    hn::StoreU(hn::IfThenElse(hn::Lt(stop, exit), stop, exit), df, rows.t_exit + k);
    hn::StoreU(stop, df, lattice.t_stop + k);
    const V t_in = hn::Sub(t0, g0);
    hn::StoreU(hit_lanes_to_float(hit, hn::IfThenElse(hn::Lt(hn::Zero(d), t_in), t_in, hn::Zero(d))), df,
               lattice.t_in + k);
    store_index_steps(d, dir, inv_spacing, step_voxels, k, rows);
  }
}

// Whether `box` holds the lanes' points p, faces included (box_contains).
HWY_INLINE M box_holds(D d, const Box3& box, const V p[3]) {
  M in = hn::FirstN(d, hn::Lanes(d));
  for (int a = 0; a < 3; ++a)
    in = hn::And(in, hn::And(hn::Ge(p[a], hn::Set(d, box.lo[a])), hn::Le(p[a], hn::Set(d, box.hi[a]))));
  return in;
}

// Per lane of `open`, the first of the boxes that holds p, as a double
// (`owner`); the lanes no box holds stay in `open`, the others leave it.
HWY_INLINE void first_boxes_holding(D d, const SliceRowScene& s, const V p[3], M& open, V& owner) {
  for (std::size_t b = 0; b < s.box_count && !hn::AllFalse(d, open); ++b) {
    const M holds = hn::And(open, box_holds(d, s.boxes[b], p));
    owner = hn::IfThenElse(holds, hn::Set(d, static_cast<double>(b)), owner);
    open = hn::AndNot(holds, open);
  }
}

// The box that holds every box of the domain.
HWY_INLINE Box3 union_of_boxes(const SliceRowScene& s) {
  const double inf = std::numeric_limits<double>::infinity();
  Box3 all{{inf, inf, inf}, {-inf, -inf, -inf}};
  for (std::size_t b = 0; b < s.box_count; ++b)
    for (int a = 0; a < 3; ++a) {
      all.lo[a] = std::min(all.lo[a], s.boxes[b].lo[a]);
      all.hi[a] = std::max(all.hi[a], s.boxes[b].hi[a]);
    }
  return all;
}

// A vector of rays' nearest slice points so far (setup_slice_row's best):
// t = +inf for none; slice and box indices as doubles.
struct NearestPoints {
  V t, slice, box, point[3];
};

// Plane k against the rays from the eye along `dir`: the lanes that meet it
// nearer than their point so far, at a point a box holds, take it. Lanes
// outside the boxes' union `all` need no search (a box that holds a point,
// the union holds).
HWY_INLINE void take_nearer_points(D d, const SliceRowScene& s, const Box3& all, const Vec3d& eye, const V dir[3],
                                   std::size_t k, NearestPoints& best) {
  const SlicePlane& plane = s.planes[k];
  const V zero = hn::Zero(d);
  const V denom = hn::Add(hn::Add(hn::Mul(dir[0], hn::Set(d, plane.normal.x)), hn::Mul(dir[1], hn::Set(d, plane.normal.y))),
                          hn::Mul(dir[2], hn::Set(d, plane.normal.z)));
  const M crossing = hn::Ne(denom, zero);
  // Lanes parallel to the plane divide by 1, not 0 (no FE_DIVBYZERO).
  const V t = hn::Div(hn::Set(d, dot(plane.point - eye, plane.normal)), hn::IfThenElse(crossing, denom, hn::Set(d, 1.0)));
  M open = hn::And(crossing, hn::And(hn::Lt(zero, t), hn::Lt(t, best.t)));
  if (hn::AllFalse(d, open)) return;
  V p[3];
  for (int a = 0; a < 3; ++a)
    p[a] = a == plane.axis ? hn::Set(d, plane.point[a]) : hn::Add(hn::Set(d, eye[a]), hn::Mul(dir[a], t));
  open = hn::And(open, box_holds(d, all, p));
  const M candidates = open;
  V owner = zero;
  first_boxes_holding(d, s, p, open, owner);
  const M nearer = hn::AndNot(open, candidates);
  best.t = hn::IfThenElse(nearer, t, best.t);
  best.slice = hn::IfThenElse(nearer, hn::Set(d, static_cast<double>(k)), best.slice);
  best.box = hn::IfThenElse(nearer, owner, best.box);
  for (int a = 0; a < 3; ++a) best.point[a] = hn::IfThenElse(nearer, p[a], best.point[a]);
}

// setup_slice_row over vectors of pixels: the planes in order, each lane
// taking a nearer point when a box holds it.
void setup_slice_row_simd(const SliceRowScene& s, int y, SliceRowPoints& out) {
  if (s.camera->projection() != Projection::perspective) {
    setup_slice_row(s, y, out);
    return;
  }
  const D d;
  const RowCamera row(*s.camera, s.width, s.height, y);
  const Box3 all = union_of_boxes(s);
  const V zero = hn::Zero(d);
  double* point_out[3] = {out.x.data(), out.y.data(), out.z.data()};
  for (int x0 = 0; x0 < s.width; x0 += static_cast<int>(hn::Lanes(d))) {
    V dir[3];
    camera_directions(d, row, hn::Add(hn::Iota(d, static_cast<double>(x0)), hn::Set(d, 0.5)), dir);
    NearestPoints best{hn::Set(d, std::numeric_limits<double>::infinity()), zero, zero, {zero, zero, zero}};
    for (std::size_t k = 0; k < s.plane_count; ++k) take_nearer_points(d, s, all, row.eye, dir, k, best);
    const std::size_t i = static_cast<std::size_t>(x0);
    hn::StoreU(best.t, d, out.t.data() + i);
    for (int a = 0; a < 3; ++a) hn::StoreU(best.point[a], d, point_out[a] + i);
    hn::StoreU(hn::DemoteTo(DI(), best.slice), DI(), out.slice.data() + i);
    hn::StoreU(hn::DemoteTo(DI(), best.box), DI(), out.box.data() + i);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace vismo::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vismo::detail {

HWY_EXPORT(setup_row_rays_simd);
HWY_EXPORT(setup_lattice_rows_simd);
HWY_EXPORT(setup_slice_row_simd);

namespace {

// Dispatches per call (one indirect call per row of a tile), as the
// marchers do, so that tests may switch targets in between.
void dispatch_setup_row_rays(const Camera& camera, int width, int height, const BlockFrame& block,
                             float step_voxels, int y, std::size_t count, RowRays& rows) {
  HWY_DYNAMIC_DISPATCH(setup_row_rays_simd)(camera, width, height, block, step_voxels, y, count, rows);
}

void dispatch_setup_lattice_rows(const Camera& camera, int width, int height, const BlockFrame& block,
                                 float step_voxels, int y, std::size_t count, RowRays& rows, LatticeRows& lattice) {
  HWY_DYNAMIC_DISPATCH(setup_lattice_rows_simd)(camera, width, height, block, step_voxels, y, count, rows, lattice);
}

void dispatch_setup_slice_row(const SliceRowScene& scene, int y, SliceRowPoints& out) {
  HWY_DYNAMIC_DISPATCH(setup_slice_row_simd)(scene, y, out);
}

}  // namespace

RowRaySetup highway_row_ray_setup() { return &dispatch_setup_row_rays; }
LatticeRowSetup highway_lattice_row_setup() { return &dispatch_setup_lattice_rows; }
SliceRowSetup highway_slice_row_setup() { return &dispatch_setup_slice_row; }

}  // namespace vismo::detail
#endif  // HWY_ONCE
