// The volume integral over one segment of a ray, written once over a
// lane-ops policy O: the transfer function's tables at a sample
// (VolumePoint) and the emission-absorption between two samples, by the
// trapezoidal rule or pre-integrated (VolumeIntegration; per-target header:
// see kernel_namespace.hpp).
#if defined(VISMO_KERNELS_VOLUME_SEGMENT_HPP_) == defined(VISMO_TARGET_TOGGLE)
#ifdef VISMO_KERNELS_VOLUME_SEGMENT_HPP_
#undef VISMO_KERNELS_VOLUME_SEGMENT_HPP_
#else
#define VISMO_KERNELS_VOLUME_SEGMENT_HPP_
#endif

#include <limits>

#include "vismo/detail/kernels/kernel_namespace.hpp"
#include "vismo/detail/kernels/scene_types.hpp"
#include "vismo/detail/kernels/trilinear.hpp"
#include "vismo/detail/macros.hpp"

VISMO_KERNEL_BEGIN

/// Where `value` falls in table t: its cell (clamped to the table) and the
/// fraction w across it, and whether it lies within the table's span.
template <class O>
VISMO_INLINE void table_cell(const ::vismo::detail::ValueTable& t, typename O::F value, typename O::I& cell,
                             typename O::F& w, typename O::M& inside) {
  using F = typename O::F;
  const F top = O::set(static_cast<float>(t.size - 1));
  const F x = (value - O::set(t.lo)) * O::set(t.nodes_per_value);
  const F xc = O::min(O::max(x, O::set(0.0f)), top);
  const F floor = O::min(O::floor(xc), O::set(static_cast<float>(t.size - 2)));
  w = xc - floor;
  cell = O::to_int(floor);
  inside = O::mask_and(O::ge(x, O::set(0.0f)), O::le(x, top));
}

/// The four channels of `rows` (a ValueTable's layout) interpolated at
/// fraction w of `cell`: one row per lane.
template <class O>
VISMO_INLINE void interpolate_row(const float* rows, typename O::I cell, typename O::F w, typename O::F (&out)[4]) {
  typename O::F at_node[4], to_next[4];
  O::gather_row_pairs(rows, cell, at_node, to_next);
  for (int c = 0; c < 4; ++c) out[c] = O::mul_add(w, to_next[c], at_node[c]);
}

/// The table's colour (and, when `extinction` is given, extinction) at
/// `value`, linearly interpolated between nodes from one row per lane
/// (ValueTable). Colour clamps to the end nodes; extinction is zero outside
/// the table, as the transfer function is outside its stops.
template <class O>
VISMO_INLINE void table_lookup(const ::vismo::detail::ValueTable& t, typename O::F value, typename O::F& red,
                               typename O::F& green, typename O::F& blue, typename O::F* extinction) {
  typename O::I cell;
  typename O::F w, channel[4];
  typename O::M inside;
  table_cell<O>(t, value, cell, w, inside);
  interpolate_row<O>(t.rows, cell, w, channel);
  red = channel[0];
  green = channel[1];
  blue = channel[2];
  if (extinction != nullptr) *extinction = O::select(inside, channel[3], O::set(0.0f));
}

/// What the volume integral needs of one sample: its field value, the
/// extinction and emitted colour there and, pre-integrated, the running
/// integrals of the extinction and of the extinction-weighted colour up to
/// the value, with the headlight shade. Trapezoid: the colour is shaded and
/// the rest unused.
template <class O>
struct VolumePoint {
  using F = typename O::F;
  F value, sigma, red, green, blue;
  F integral[4];  ///< integrals of extinction times red, green, blue, and of extinction
  F shade;
};

/// The volume integration's switches (SceneParams::preintegrated and
/// ::shading) as the kernels read them: from the params (AnyIntegration),
/// or fixed at compile time for the unshaded trapezoidal rule, the common
/// case, whose step then carries no code and no live values for
/// pre-integration or shading (SceneSteps::step picks one).
struct AnyIntegration {
  static bool preintegrated(const ::vismo::detail::SceneParams& p) { return p.preintegrated; }
  static bool shading(const ::vismo::detail::SceneParams& p) { return p.shading; }
};
struct UnshadedTrapezoid {
  static constexpr bool preintegrated(const ::vismo::detail::SceneParams&) { return false; }
  static constexpr bool shading(const ::vismo::detail::SceneParams&) { return false; }
};

/// The headlight shade of the volume at index-space (x, y, z) through the
/// gradient (six samples; a zero gradient faces the light).
template <class O, class T>
VISMO_INLINE typename O::F volume_shade(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::SceneParams& p,
                                        typename O::F x, typename O::F y, typename O::F z) {
  using F = typename O::F;
  const F one = O::set(1.0f);
  const F gx = (trilinear<O>(g, x + one, y, z) - trilinear<O>(g, x - one, y, z)) * O::set(g.normal_scale[0]);
  const F gy = (trilinear<O>(g, x, y + one, z) - trilinear<O>(g, x, y - one, z)) * O::set(g.normal_scale[1]);
  const F gz = (trilinear<O>(g, x, y, z + one) - trilinear<O>(g, x, y, z - one)) * O::set(g.normal_scale[2]);
  // Scaled by the largest component first: extreme spacing or values then
  // neither overflow nor underflow the squares.
  const F largest = O::max(O::max(O::abs(gx), O::abs(gy)), O::abs(gz));
  const auto usable =
      O::mask_and(O::gt(largest, O::set(0.0f)), O::lt(largest, O::set(::std::numeric_limits<float>::infinity())));
  const F scale = one / O::select(usable, largest, one);
  const F ux = gx * scale, uy = gy * scale, uz = gz * scale;
  const F length2 = O::mul_add(ux, ux, O::mul_add(uy, uy, uz * uz));
  const F along = O::mul_add(ux, O::set(p.iso.light.x), O::mul_add(uy, O::set(p.iso.light.y), uz * O::set(p.iso.light.z)));
  const F facing = O::select(usable, O::abs(along) / O::sqrt(O::select(usable, length2, one)), one);
  return O::mul_add(O::set(p.iso.diffuse), facing, O::set(p.iso.ambient));
}

/// The transfer function at `value` into v: colour (clamped to the end
/// nodes), extinction (zero outside the table, as the transfer function is
/// outside its stops) and, pre-integrated, the running integrals, all from
/// the one table cell. Outside the table the integrals hold their end
/// values (no extinction there): the clamped cell and fraction give exactly
/// those.
template <class O, class I = AnyIntegration>
VISMO_INLINE void read_transfer(const ::vismo::detail::SceneParams& p, typename O::F value, VolumePoint<O>& v) {
  typename O::I cell;
  typename O::F w, channel[4];
  typename O::M inside;
  table_cell<O>(p.transfer, value, cell, w, inside);
  interpolate_row<O>(p.transfer.rows, cell, w, channel);
  v.value = value;
  v.red = channel[0];
  v.green = channel[1];
  v.blue = channel[2];
  v.sigma = O::select(inside, channel[3], O::set(0.0f));
  if (I::preintegrated(p))
    interpolate_row<O>(p.integrals.rows, cell, w, v.integral);
  else
    for (typename O::F& c : v.integral) c = O::set(0.0f);
}

/// The volume at index-space (x, y, z) whose field value is `value`, as
/// the scene's integration reads it (VolumePoint); shaded when p.shading.
template <class O, class I = AnyIntegration, class T>
VISMO_INLINE VolumePoint<O> volume_point(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::SceneParams& p,
                                         typename O::F value, typename O::F x, typename O::F y, typename O::F z) {
  VolumePoint<O> v;
  read_transfer<O, I>(p, value, v);
  v.shade = I::shading(p) ? volume_shade<O>(g, p, x, y, z) : O::set(1.0f);
  if (I::shading(p) && !I::preintegrated(p)) {  // (unshaded: times 1, the same bits)
    v.red = v.red * v.shade;
    v.green = v.green * v.shade;
    v.blue = v.blue * v.shade;
  }
  return v;
}

/// Blends a segment of optical depth tau and colour (cr, cg, cb) under
/// what the ray holds.
template <class O>
VISMO_INLINE void blend_segment(typename O::F tau, typename O::F cr, typename O::F cg, typename O::F cb,
                                typename O::F& red, typename O::F& green, typename O::F& blue, typename O::F& alpha) {
  using F = typename O::F;
  // Beyond an optical depth of 105, exp(-tau) is 0 in float, and Highway's
  // expm1 converts tau / ln 2 to int32, which overflows (FE_INVALID) for
  // depths of order 1e9 and more: the limit keeps every image and raises nothing.
  const F limited = O::min(O::max(tau, O::set(0.0f)), O::set(105.0f));
  const F opacity = O::set(0.0f) - O::expm1(O::set(0.0f) - limited);
  const F share = (O::set(1.0f) - alpha) * opacity;
  red = O::mul_add(share, cr, red);
  green = O::mul_add(share, cg, green);
  blue = O::mul_add(share, cb, blue);
  alpha = alpha + share;
}

/// The trapezoidal rule over a segment of world length `length` between
/// samples a and c: optical depth from the mean extinction, colour the
/// extinction-weighted mean of the two (of their colours as given).
template <class O>
VISMO_INLINE void trapezoid_segment(const VolumePoint<O>& a, const VolumePoint<O>& c, typename O::F length,
                                    float inv_unit, typename O::F& tau, typename O::F& cr, typename O::F& cg,
                                    typename O::F& cb) {
  using F = typename O::F;
  const F sum = a.sigma + c.sigma;
  tau = sum * (length * O::set(0.5f * inv_unit));
  const F weight = O::select(O::gt(sum, O::set(0.0f)), O::set(1.0f) / O::max(sum, O::set(1e-30f)), O::set(0.0f));
  cr = O::mul_add(a.sigma, a.red, c.sigma * c.red) * weight;
  cg = O::mul_add(a.sigma, a.green, c.sigma * c.green) * weight;
  cb = O::mul_add(a.sigma, a.blue, c.sigma * c.blue) * weight;
}

/// Pre-integration over a segment (Engel, Kraus and Ertl 2001, with their
/// running-integral tables): the field is taken as linear from a.value to
/// c.value along the segment, so its mean extinction is
/// (S(c) - S(a)) / (c - a) for S the integral of the extinction over the
/// value, and its colour (E(c) - E(a)) / (S(c) - S(a)) for E that of the
/// extinction-weighted colour (self-attenuation within the segment is
/// neglected, as in the trapezoidal rule), times the mean of the two
/// shades. Where the values lie within p.preintegration_span of each other,
/// the difference quotients lose their digits to the subtraction of nearly
/// equal integrals, and the extinction varies too little between them to
/// matter: the trapezoidal rule there.
template <class O>
VISMO_INLINE void preintegrated_segment(const ::vismo::detail::SceneParams& p, const VolumePoint<O>& a,
                                        const VolumePoint<O>& c, typename O::F length, typename O::F& tau,
                                        typename O::F& cr, typename O::F& cg, typename O::F& cb) {
  using F = typename O::F;
  const F zero = O::set(0.0f), one = O::set(1.0f);
  F near_tau, near_r, near_g, near_b;
  trapezoid_segment<O>(a, c, length, p.inv_unit_distance, near_tau, near_r, near_g, near_b);
  const F dv = c.value - a.value;
  const auto far = O::gt(O::abs(dv), O::set(p.preintegration_span));
  const F extinction = c.integral[3] - a.integral[3];
  const F limit = O::set(p.preintegration_limit);
  const F cells = O::min(O::max(dv, O::set(0.0f) - limit), limit) * O::set(p.transfer.nodes_per_value);
  const F mean = extinction / O::select(far, cells, one);
  // Below 1e-20 the segment's depth is nothing against float's digits,
  // and 1 / extinction times the colour integrals' rounding (up to 1e11 of
  // integrals of 4e18) would leave float: the trapezoid's colour there.
  const auto absorbs = O::mask_and(far, O::gt(extinction, O::set(1e-20f)));
  const F per_extinction = one / O::select(absorbs, extinction, one);
  const F far_r = O::min(O::max((c.integral[0] - a.integral[0]) * per_extinction, zero), one);
  const F far_g = O::min(O::max((c.integral[1] - a.integral[1]) * per_extinction, zero), one);
  const F far_b = O::min(O::max((c.integral[2] - a.integral[2]) * per_extinction, zero), one);
  tau = O::select(far, mean * (length * O::set(p.inv_unit_distance)), near_tau);
  const F shade = p.shading ? O::set(0.5f) * (a.shade + c.shade) : one;
  cr = O::select(absorbs, far_r, near_r) * shade;
  cg = O::select(absorbs, far_g, near_g) * shade;
  cb = O::select(absorbs, far_b, near_b) * shade;
}

/// The point halfway between samples a and c with the field taken as
/// linear between them: its value their mean, read from the tables (no
/// sample of the grid), its shade their mean.
template <class O>
VISMO_INLINE VolumePoint<O> midpoint(const ::vismo::detail::SceneParams& p, const VolumePoint<O>& a,
                                     const VolumePoint<O>& c) {
  VolumePoint<O> m;
  read_transfer<O>(p, O::set(0.5f) * (a.value + c.value), m);
  m.shade = O::set(0.5f) * (a.shade + c.shade);
  return m;
}

/// Emission-absorption over a segment of world length `length` between
/// samples a and c, blended under what the ray holds: Beer-Lambert on the
/// actual length, so opacity does not depend on the step. A constant region
/// gives exactly 1 - exp(-sigma * L / unit_distance) however it is cut.
/// Pre-integrated, the segment is cut at its midpoint and the halves are
/// blended front to back: the one-dimensional tables neglect the
/// attenuation of a segment's emission within it, which on an opaque
/// transfer function is most of the error at a given step (the error of
/// the whole segment at step s becomes that at s / 2; docs/accuracy.md).
template <class O, class I = AnyIntegration>
VISMO_INLINE void absorb_segment(const ::vismo::detail::SceneParams& p, const VolumePoint<O>& a,
                                 const VolumePoint<O>& c, typename O::F length, typename O::F& red,
                                 typename O::F& green, typename O::F& blue, typename O::F& alpha) {
  typename O::F tau, cr, cg, cb;
  if (I::preintegrated(p)) {
    const VolumePoint<O> m = midpoint<O>(p, a, c);
    const typename O::F half = O::set(0.5f) * length;
    preintegrated_segment<O>(p, a, m, half, tau, cr, cg, cb);
    blend_segment<O>(tau, cr, cg, cb, red, green, blue, alpha);
    preintegrated_segment<O>(p, m, c, half, tau, cr, cg, cb);
  } else
    trapezoid_segment<O>(a, c, length, p.inv_unit_distance, tau, cr, cg, cb);
  blend_segment<O>(tau, cr, cg, cb, red, green, blue, alpha);
}

VISMO_KERNEL_END

#endif  // per-target include guard
