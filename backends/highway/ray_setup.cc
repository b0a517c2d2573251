// The ray queue's per-row set-up (camera rays, slab tests, index-space
// start) over Highway vectors of doubles, one target per CPU family and
// dispatched at run time. Every operation is the reference's
// (setup_row_rays) in the same order, without fused multiply-adds, and
// IEEE division, square root and conversion round alike in both: the two
// agree bit for bit.
#include <cstddef>
#include <cstdint>
#include <limits>

#include "backends.hpp"
#include "vismo/detail/ray_queue.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "backends/highway/ray_setup.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

void setup_row_rays_simd(const Camera& camera, int width, int height, const BlockFrame& block, float step_voxels,
                         int y, std::size_t count, RowRays& rows) {
  if (camera.projection() != Projection::perspective) {
    // Orthographic rays share one direction: rare enough to stay scalar.
    setup_row_rays(camera, width, height, block, step_voxels, y, count, rows);
    return;
  }
  const hn::ScalableTag<double> d;
  const hn::Rebind<float, decltype(d)> df;
  const hn::Rebind<std::int32_t, decltype(d)> di;
  const std::size_t lanes = hn::Lanes(d);
  using V = hn::Vec<decltype(d)>;

  // What Camera::ray computes per pixel, with its per-image terms hoisted.
  const double w = width, h = height;
  const double aspect = w / h;
  const double half_height = camera.half_height();
  const double py = y + 0.5;
  const double v_scalar = (1.0 - 2.0 * py / h) * half_height;
  const Vec3d forward = camera.forward(), right = camera.right(), up = camera.up(), eye = camera.eye();
  // forward + up * v per axis: the same additions as forward + right * u + up * v
  // only if done in that order, so up * v is kept separate.
  const V v = hn::Set(d, v_scalar);
  const V two = hn::Set(d, 2.0), one = hn::Set(d, 1.0), half = hn::Set(d, 0.5);
  const V vw = hn::Set(d, w), vhh = hn::Set(d, half_height), vaspect = hn::Set(d, aspect);
  const V zero = hn::Zero(d), inf = hn::Set(d, std::numeric_limits<double>::infinity());
  const V step = hn::Set(d, static_cast<double>(step_voxels));
  const V inv_spacing[3] = {hn::Set(d, 1.0 / block.spacing.x), hn::Set(d, 1.0 / block.spacing.y),
                            hn::Set(d, 1.0 / block.spacing.z)};

  for (std::size_t k = 0; k < count; k += lanes) {
    const V px = hn::Add(hn::PromoteTo(d, hn::LoadU(di, rows.x + k)), half);
    const V u = hn::Mul(hn::Mul(hn::Sub(hn::Div(hn::Mul(two, px), vw), one), vhh), vaspect);
    V dir[3];
    for (int a = 0; a < 3; ++a)
      dir[a] = hn::Add(hn::Add(hn::Set(d, forward[a]), hn::Mul(hn::Set(d, right[a]), u)),
                       hn::Mul(hn::Set(d, up[a]), v));
    const V len = hn::Sqrt(hn::Add(hn::Add(hn::Mul(dir[0], dir[0]), hn::Mul(dir[1], dir[1])), hn::Mul(dir[2], dir[2])));
    for (int a = 0; a < 3; ++a) dir[a] = hn::Div(dir[a], len);

    // intersect_box: axes in order; a zero component tests the slab instead.
    V t_near = zero, t_far = inf;
    auto outside = hn::FirstN(d, 0);
    for (int a = 0; a < 3; ++a) {
      const V o = hn::Set(d, eye[a]);
      const V lo = hn::Set(d, block.box.lo[a]), hi = hn::Set(d, block.box.hi[a]);
      const auto parallel = hn::Eq(dir[a], zero);
      outside = hn::Or(outside, hn::And(parallel, hn::Or(hn::Lt(o, lo), hn::Gt(o, hi))));
      // Parallel lanes divide by 1, not 0 (no FE_DIVBYZERO); their times are not used.
      const V divisor = hn::IfThenElse(parallel, hn::Set(d, 1.0), dir[a]);
      const V ta = hn::Div(hn::Sub(lo, o), divisor), tb = hn::Div(hn::Sub(hi, o), divisor);
      const auto swapped = hn::Gt(ta, tb);
      const V t_lo = hn::IfThenElse(swapped, tb, ta), t_hi = hn::IfThenElse(swapped, ta, tb);
      // std::max(t_near, t_lo) and std::min(t_far, t_hi), NaN cases included.
      t_near = hn::IfThenElse(hn::AndNot(parallel, hn::Lt(t_near, t_lo)), t_lo, t_near);
      t_far = hn::IfThenElse(hn::AndNot(parallel, hn::Lt(t_hi, t_far)), t_hi, t_far);
    }
    const auto hit = hn::AndNot(outside, hn::Le(t_near, t_far));
    hn::StoreU(hn::DemoteTo(di, hn::IfThenElseZero(hit, one)), di, rows.hit + k);
    hn::StoreU(t_near, d, rows.t_enter + k);

    float* entry_out[3] = {rows.ox, rows.oy, rows.oz};
    float* dir_out[3] = {rows.dx, rows.dy, rows.dz};
    V index_dir[3];
    for (int a = 0; a < 3; ++a) {
      // Lanes that miss the box keep 0 (the reference leaves them unset): their
      // entry may lie beyond float's range, whose conversion would overflow.
      const V entry = hn::IfThenElseZero(
          hit, hn::Mul(hn::Sub(hn::Add(hn::Set(d, eye[a]), hn::Mul(dir[a], t_near)), hn::Set(d, block.origin[a])),
                       inv_spacing[a]));
      index_dir[a] = hn::Mul(dir[a], inv_spacing[a]);
      hn::StoreU(hn::DemoteTo(df, entry), df, entry_out[a] + k);
      hn::StoreU(hn::DemoteTo(df, index_dir[a]), df, dir_out[a] + k);
    }
    hn::StoreU(hn::DemoteTo(df, hn::IfThenElseZero(hit, hn::Sub(t_far, t_near))), df, rows.t_exit + k);
    const V index_len = hn::Sqrt(hn::Add(hn::Add(hn::Mul(index_dir[0], index_dir[0]), hn::Mul(index_dir[1], index_dir[1])),
                                         hn::Mul(index_dir[2], index_dir[2])));
    hn::StoreU(hn::DemoteTo(df, hn::Div(step, index_len)), df, rows.dt + k);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace vismo::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vismo::detail {

HWY_EXPORT(setup_row_rays_simd);

namespace {

// Dispatches per call (one indirect call per row of a tile), as the
// marchers do, so that tests may switch targets in between.
void dispatch_setup_row_rays(const Camera& camera, int width, int height, const BlockFrame& block,
                             float step_voxels, int y, std::size_t count, RowRays& rows) {
  HWY_DYNAMIC_DISPATCH(setup_row_rays_simd)(camera, width, height, block, step_voxels, y, count, rows);
}

}  // namespace

RowRaySetup row_ray_setup() { return &dispatch_setup_row_rays; }

}  // namespace vismo::detail
#endif  // HWY_ONCE
