// Hit resolution across lanes: the single crossings that one fixed step
// found are refined, given normals and shaded O::kLanes hits at a time
// rather than one hit at a time with scalar samples (per-target header:
// see kernel_namespace.hpp). The arithmetic is the scalar path's
// (refine_crossing, gradient_normal, shade_hit in isosurface.hpp) in the
// same order, so backends without fused multiply-adds give its bits.
#if defined(VISMO_KERNELS_HIT_RESOLUTION_HPP_) == defined(VISMO_TARGET_TOGGLE)
#ifdef VISMO_KERNELS_HIT_RESOLUTION_HPP_
#undef VISMO_KERNELS_HIT_RESOLUTION_HPP_
#else
#define VISMO_KERNELS_HIT_RESOLUTION_HPP_
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/kernels/kernel_namespace.hpp"
#include "vismo/detail/kernels/march_types.hpp"
#include "vismo/detail/kernels/quadratic_correction.hpp"
#include "vismo/detail/kernels/trilinear.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"
#include "vismo/detail/macros.hpp"
#include "vismo/detail/ray_batch.hpp"
#include "vismo/vec3.hpp"

VISMO_KERNEL_BEGIN

/// The lanes of one step that cross exactly one level, with the bracket of
/// each crossing as refinement narrows it. Entries past `count` up to a
/// whole vector repeat the last hit, so every vector reads valid lanes.
/// A crossing found exactly (the field at the level) collapses its bracket
/// to [t, t] with both ends at 0, which stops both refinement loops and
/// makes the final interpolation return t.
template <std::size_t N>
struct HitList {
  static constexpr std::size_t kCapacity = ::vismo::detail::RayBatch<N>::kPadded;
  alignas(64) std::int32_t lane[kCapacity];
  alignas(64) std::int32_t surface[kCapacity];  ///< index k of the level crossed
  alignas(64) float level[kCapacity];
  alignas(64) float t0[kCapacity];  ///< bracket [t0, t1] and field - level at its ends
  alignas(64) float d0[kCapacity];
  alignas(64) float t1[kCapacity];
  alignas(64) float d1[kCapacity];
  /// Illinois: +1 if t0 moved last, -1 if t1 did, 0 before the first move.
  alignas(64) float moved_last[kCapacity];
  alignas(64) float origin[3][kCapacity];  ///< the lane's ray, copied once for every sample
  alignas(64) float direction[3][kCapacity];
  std::size_t count = 0;

  /// Lists lane i's crossing of level k (whose value is `level_k`). The
  /// copies go lane by lane: cheaper than gathering a whole vector of each
  /// for the few hits of a step.
  void add(const ::vismo::detail::RayBatch<N>& b, std::size_t i, int k, float level_k) {
    put(count++, b, i, k, level_k, b.f_prev[i], b.f[i]);
  }

  /// Lists lane i's crossing of level k by a field other than the batch's
  /// own: f0 and f1 at the ends of the lane's step.
  void add(const ::vismo::detail::RayBatch<N>& b, std::size_t i, int k, float level_k, float f0, float f1) {
    put(count++, b, i, k, level_k, f0, f1);
  }

  /// Repeats the last hit up to a multiple of `lanes`; returns that size.
  std::size_t pad_to(std::size_t lanes) {
    std::size_t padded = count;
    const std::size_t last = count - 1;
    for (; padded % lanes != 0; ++padded) {
      lane[padded] = lane[last];
      surface[padded] = surface[last];
      level[padded] = level[last];
      t0[padded] = t0[last];
      d0[padded] = d0[last];
      t1[padded] = t1[last];
      d1[padded] = d1[last];
      moved_last[padded] = moved_last[last];
      for (int a = 0; a < 3; ++a) {
        origin[a][padded] = origin[a][last];
        direction[a][padded] = direction[a][last];
      }
    }
    return padded;
  }

 private:
  void put(std::size_t j, const ::vismo::detail::RayBatch<N>& b, std::size_t i, int k, float level_k, float f0,
           float f1) {
    lane[j] = static_cast<std::int32_t>(i);
    surface[j] = k;
    level[j] = level_k;
    t0[j] = b.t_prev[i];
    d0[j] = f0 - level_k;
    t1[j] = b.t[i];
    d1[j] = f1 - level_k;
    moved_last[j] = 0.0f;
    origin[0][j] = b.ox[i];
    origin[1][j] = b.oy[i];
    origin[2][j] = b.oz[i];
    direction[0][j] = b.dx[i];
    direction[1][j] = b.dy[i];
    direction[2][j] = b.dz[i];
  }
};

/// The field at t along each lane's ray.
template <class O, class T>
VISMO_INLINE typename O::F sample_rays(const ::vismo::detail::GridAccess<T>& g, typename O::F t,
                                       const typename O::F (&o)[3], const typename O::F (&d)[3]) {
  return trilinear<O>(g, O::mul_add(t, d[0], o[0]), O::mul_add(t, d[1], o[1]), O::mul_add(t, d[2], o[2]));
}

/// The rays of the hits [h, h + kLanes).
template <class O, std::size_t N>
VISMO_INLINE void load_rays(const HitList<N>& hits, std::size_t h, typename O::F (&o)[3],
                            typename O::F (&d)[3]) {
  for (int a = 0; a < 3; ++a) {
    o[a] = O::load(hits.origin[a] + h);
    d[a] = O::load(hits.direction[a] + h);
  }
}

/// True where a and b lie on different sides of zero (a < 0 but not b, or
/// the reverse), as the scalar refinement's (a < 0) != (b < 0).
template <class O>
VISMO_INLINE typename O::M differ_in_sign(typename O::F a, typename O::F b) {
  const typename O::F zero = O::set(0.0f), one = O::set(1.0f);
  return O::ne(O::select(O::lt(a, zero), one, zero), O::select(O::lt(b, zero), one, zero));
}

/// d0 / (d0 - d1), the secant's fraction of a bracket, where d0 != d1; 0
/// where they are equal (a bracket collapsed on an exact crossing, whose
/// ends are both 0), which every caller then ignores: dividing there
/// would raise FE_INVALID (0 / 0) in a host that traps it.
template <class O>
VISMO_INLINE typename O::F secant_fraction(typename O::F d0, typename O::F d1) {
  const typename O::M distinct = O::ne(d0, d1);
  return O::select(distinct, d0 / O::select(distinct, d0 - d1, O::set(1.0f)), O::set(0.0f));
}

/// One Illinois or bisection iteration on the hits [h, h + kLanes): each
/// lane whose bracket still narrows samples its new point and keeps the end
/// on the other side of the level. Returns how many lanes sampled.
template <class O, class T, std::size_t N>
inline std::size_t narrow_brackets(const ::vismo::detail::GridAccess<T>& g, HitList<N>& hits, std::size_t h,
                                   bool illinois) {
  using F = typename O::F;
  using M = typename O::M;
  const F t0 = O::load(hits.t0 + h), d0 = O::load(hits.d0 + h);
  const F t1 = O::load(hits.t1 + h), d1 = O::load(hits.d1 + h);
  const F zero = O::set(0.0f), half = O::set(0.5f);
  const F tm = illinois ? t0 + (t1 - t0) * secant_fraction<O>(d0, d1) : half * (t0 + t1);
  M samples = O::mask_and(O::first_n(hits.count - h), O::mask_and(O::gt(tm, t0), O::lt(tm, t1)));
  if (illinois) samples = O::mask_and(samples, O::ne(d0, d1));
  const std::size_t sampled = O::count_true(samples);
  if (sampled == 0) return 0;
  F o[3], d[3];
  load_rays<O>(hits, h, o, d);
  // Lanes that do not sample read a point inside their bracket instead.
  const F dm = sample_rays<O>(g, O::select(samples, tm, t1), o, d) - O::load(hits.level + h);
  const M moves_t1 = O::mask_and(samples, differ_in_sign<O>(dm, d0));
  const M moves_t0 = O::mask_and(samples, O::mask_not(differ_in_sign<O>(dm, d0)));
  const M exact = O::mask_and(samples, O::mask_not(O::ne(dm, zero)));
  F new_d0 = d0, new_d1 = d1;
  if (illinois) {
    // The end kept twice running has its value halved (the Illinois rule).
    const F moved_last = O::load(hits.moved_last + h);
    new_d0 = O::select(O::mask_and(moves_t1, O::lt(moved_last, zero)), d0 * half, d0);
    new_d1 = O::select(O::mask_and(moves_t0, O::gt(moved_last, zero)), d1 * half, d1);
    O::store(O::select(moves_t0, O::set(1.0f), O::select(moves_t1, O::set(-1.0f), moved_last)),
             hits.moved_last + h);
  }
  new_d0 = O::select(exact, zero, O::select(moves_t0, dm, new_d0));
  new_d1 = O::select(exact, zero, O::select(moves_t1, dm, new_d1));
  O::store(O::select(O::mask_or(moves_t0, exact), tm, t0), hits.t0 + h);
  O::store(O::select(O::mask_or(moves_t1, exact), tm, t1), hits.t1 + h);
  O::store(new_d0, hits.d0 + h);
  O::store(new_d1, hits.d1 + h);
  return sampled;
}

/// The crossing in the final bracket [t0, t1]: its secant point, clamped
/// to the bracket, or its middle where both ends have the same value.
template <class O>
VISMO_INLINE typename O::F final_crossing(typename O::F t0, typename O::F d0, typename O::F t1,
                                          typename O::F d1) {
  const typename O::F t = t0 + (t1 - t0) * secant_fraction<O>(d0, d1);
  const typename O::F clamped = O::select(O::lt(t, t0), t0, O::select(O::gt(t, t1), t1, t));
  return O::select(O::ne(d0, d1), clamped, O::set(0.5f) * (t0 + t1));
}

/// World-space unit normals at the points p (field value `level` there),
/// as gradient_normal computes them: iso.normals central, forward or none;
/// a zero or non-finite gradient faces the light. With `correction`, also
/// the quadratic correction at p (quadratic_correction): central normals
/// read it from the same 32 nodes (correction_and_differences).
template <class O, class T>
VISMO_INLINE void hit_normals(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::IsoParams& iso,
                              const typename O::F (&p)[3], typename O::F level, typename O::F (&n)[3],
                              typename O::F* correction = nullptr) {
  using F = typename O::F;
  const F facing_light[3] = {O::set(-iso.light.x), O::set(-iso.light.y), O::set(-iso.light.z)};
  if (iso.normals != 0 && correction != nullptr) *correction = quadratic_correction<O>(g, p[0], p[1], p[2]);
  if (iso.normals == 2) {
    for (int a = 0; a < 3; ++a) n[a] = facing_light[a];
    return;
  }
  const F zero = O::set(0.0f);
  const F one = O::set(1.0f);
  F grad[3];
  if (iso.normals == 0) {
    const F c = correction_and_differences<O, true>(g, p[0], p[1], p[2], grad);
    if (correction != nullptr) *correction = c;
  } else {
    for (int a = 0; a < 3; ++a) {
      F ahead[3] = {p[0], p[1], p[2]};
      ahead[a] = ahead[a] + one;
      grad[a] = trilinear<O>(g, ahead[0], ahead[1], ahead[2]) - level;
    }
  }
  for (int a = 0; a < 3; ++a) grad[a] = grad[a] * O::set(g.normal_scale[a]);
  // Scaled by the largest component before squaring (as gradient_normal):
  // extreme spacing or values then neither overflow nor underflow the length.
  const F largest = O::max(O::max(O::abs(grad[0]), O::abs(grad[1])), O::abs(grad[2]));
  const typename O::M usable =
      O::mask_and(O::gt(largest, zero), O::lt(largest, O::set(::std::numeric_limits<float>::infinity())));
  const F divisor = O::select(usable, largest, O::set(1.0f));
  F u[3];
  for (int a = 0; a < 3; ++a) u[a] = grad[a] / divisor;
  const F len = O::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  const F len_divisor = O::select(usable, len, O::set(1.0f));
  for (int a = 0; a < 3; ++a) n[a] = O::select(usable, u[a] / len_divisor, facing_light[a]);
}

/// The field at t along lane i's ray (one lane, scalar ops).
template <class T, std::size_t N>
inline float sample_lane(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::RayBatch<N>& b, std::size_t i,
                         float t) {
  using S = ::vismo::detail::ScalarLaneOps;
  return trilinear<S>(g, S::mul_add(t, b.dx[i], b.ox[i]), S::mul_add(t, b.dy[i], b.oy[i]),
                      S::mul_add(t, b.dz[i], b.oz[i]));
}

/// The length of d, a direction in index units per world unit, scaled by
/// g.direction_scale before it is squared and unscaled after: exact, so its
/// bits are those of sqrt(d . d), which overflows float at the smallest
/// spacings (FE_OVERFLOW in a host that traps it).
template <class O, class T>
VISMO_INLINE typename O::F index_length(const ::vismo::detail::GridAccess<T>& g, const typename O::F (&d)[3]) {
  const typename O::F scale = O::set(g.direction_scale);
  const typename O::F x = d[0] * scale, y = d[1] * scale, z = d[2] * scale;
  return O::sqrt(x * x + y * y + z * z) / scale;
}

/// How far each lane's hit at t moves along its ray (o, d) onto the crossing
/// of the quadratic-corrected interpolant (HitCorrection::quadratic): one
/// Newton step, -C(t) over the trilinear field's derivative along the ray
/// (a central difference half a voxel either side). On a smooth field the
/// surface moves a small fraction of a voxel along its normal n (0.04 voxel
/// on a sphere of radius 6 voxels; along a grazing ray that is more, by
/// 1 / cos); a move of more than 1/8 voxel along the normal, or of more
/// than a voxel along the ray, means a kink or a jump, where the quadratic
/// model does not hold and the trilinear hit is the better guess: not
/// taken; nor is one that leaves the block, [0, t_exit] along the ray
/// (`t_exit`: the lane's t_stop; in a lattice march the domain's, so that
/// every block takes the same offsets)
/// (blocks are composited in visibility order, so a hit moved past the
/// block's exit could hide a nearer hit of the next block in one
/// decomposition and not in another). `correction` is C at the hit
/// (hit_normals gives it). `sampled` is set where the step took its two
/// samples (not for a ray of zero direction, which does not move).
template <class O, class T>
VISMO_INLINE typename O::F quadratic_hit_offsets(const ::vismo::detail::GridAccess<T>& g, typename O::F t,
                                                 typename O::F t_exit, const typename O::F (&o)[3],
                                                 const typename O::F (&d)[3], const typename O::F (&n)[3],
                                                 typename O::F correction, typename O::M& sampled) {
  using F = typename O::F;
  const F zero = O::set(0.0f);
  const F length = index_length<O>(g, d);
  sampled = O::gt(length, zero);
  // A zero direction samples at t itself (no NaN points reach the gathers).
  // Every division by a value that may be 0 divides by 1 instead where it
  // is, and the lane is not taken: no FE_DIVBYZERO or FE_INVALID.
  const F one = O::set(1.0f);
  const F half_voxel = O::select(sampled, O::set(0.5f) / O::select(sampled, length, one), zero);  // world t per half voxel
  // The field's change over the voxel around t. The Newton step moves
  // -C / change voxels: only a move of at most one voxel is taken, so the
  // step is divided only where |C| <= |change|, and no quotient can
  // overflow (a slope per world unit would, for values near float's largest
  // at small spacing).
  const F change = sample_rays<O>(g, t + half_voxel, o, d) - sample_rays<O>(g, t - half_voxel, o, d);
  const typename O::M sloped = O::mask_and(O::ne(change, zero), O::le(O::abs(correction), O::abs(change)));
  // exact negation, then the scalar -C / change; 0 on a plateau (change 0), whose 0 / 0 was not taken either
  const F voxels = O::select(sloped, O::set(-1.0f) * correction / O::select(sloped, change, one), zero);
  const F offset = voxels * (O::set(2.0f) * half_voxel);
  // The world direction is d over inv_spacing (t is world distance).
  const F cosine = n[0] * d[0] / O::set(g.inv_spacing[0]) + n[1] * d[1] / O::set(g.inv_spacing[1]) +
                   n[2] * d[2] / O::set(g.inv_spacing[2]);
  const F along_voxels = O::abs(offset) * length;
  // False for NaN too (0 / 0 on a plateau).
  const typename O::M small_move =
      O::mask_and(O::le(along_voxels, O::set(1.0f)), O::le(along_voxels * O::abs(cosine), O::set(0.125f)));
  const F moved = t + offset;
  const typename O::M inside = O::mask_and(O::ge(moved, zero), O::le(moved, t_exit));
  return O::select(O::mask_and(O::mask_and(O::mask_and(sampled, sloped), small_move), inside), offset, zero);
}

/// quadratic_hit_offsets for lane i's hit at t alone (one lane, scalar ops):
/// the path of hits resolved one by one.
template <class T, std::size_t N>
inline float quadratic_hit_offset(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::RayBatch<N>& b, std::size_t i,
                                  float t, ::vismo::Vec3f normal, float correction, std::uint64_t& samples) {
  using S = ::vismo::detail::ScalarLaneOps;
  const float o[3] = {b.ox[i], b.oy[i], b.oz[i]}, d[3] = {b.dx[i], b.dy[i], b.dz[i]};
  const float n[3] = {normal.x, normal.y, normal.z};
  bool sampled = false;
  const float offset = quadratic_hit_offsets<S>(g, t, b.t_stop[i], o, d, n, correction, sampled);
  samples += sampled ? 2 : 0;
  return offset;
}

/// Accumulates a hit of isosurface k at t, lit by `shade`, front to back
/// into lane i (premultiplied); records the first hit's depth, moved by
/// `depth_offset` (the hit correction's), and normal.
template <std::size_t N>
inline void blend_hit(const ::vismo::detail::IsoParams& iso, ::vismo::detail::RayBatch<N>& b, std::size_t i, float t, int k,
                      ::vismo::Vec3f normal, float shade, float depth_offset) {
  const float weight = (1.0f - b.a[i]) * iso.opacity[k];
  b.r[i] += weight * iso.red[k] * shade;
  b.g[i] += weight * iso.green[k] * shade;
  b.b[i] += weight * iso.blue[k] * shade;
  b.a[i] += weight;
  if (b.depth[i] == ::std::numeric_limits<float>::infinity()) {
    b.depth[i] = b.t_base[i] + t + depth_offset;
    b.nx[i] = normal.x;
    b.ny[i] = normal.y;
    b.nz[i] = normal.z;
  }
}

/// blend_hit for one hit, corrected if asked when it is the lane's first
/// (only the first hit's depth is kept, so only it is corrected).
/// `correction` is C at the hit (gradient_normal gives it).
template <class T, std::size_t N>
inline void accumulate_hit(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::IsoParams& iso, ::vismo::detail::RayBatch<N>& b,
                           std::size_t i, float t, int k, ::vismo::Vec3f normal, float shade, float correction,
                           std::uint64_t& samples) {
  const bool corrected = iso.quadratic_hits && b.depth[i] == ::std::numeric_limits<float>::infinity();
  const float depth_offset = corrected ? quadratic_hit_offset(g, b, i, t, normal, correction, samples) : 0.0f;
  blend_hit(iso, b, i, t, k, normal, shade, depth_offset);
}

/// The hits [h, h + kLanes) at the end of refinement: each one's crossing
/// (final_crossing), ray, point, unit normal, shade and, with
/// iso.quadratic_hits, quadratic correction (else 0).
template <class O>
struct FinishedHits {
  using F = typename O::F;
  F t, o[3], d[3], p[3], n[3], shade, correction;
};

template <class O, class T, std::size_t N>
VISMO_INLINE FinishedHits<O> finish_hits(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::IsoParams& iso,
                                         const HitList<N>& hits, std::size_t h) {
  FinishedHits<O> f;
  f.t = final_crossing<O>(O::load(hits.t0 + h), O::load(hits.d0 + h), O::load(hits.t1 + h), O::load(hits.d1 + h));
  load_rays<O>(hits, h, f.o, f.d);
  for (int a = 0; a < 3; ++a) f.p[a] = O::mul_add(f.t, f.d[a], f.o[a]);
  f.correction = O::set(0.0f);
  hit_normals<O>(g, iso, f.p, O::load(hits.level + h), f.n, iso.quadratic_hits ? &f.correction : nullptr);
  f.shade = O::set(iso.ambient) + O::set(iso.diffuse) * O::abs(f.n[0] * O::set(iso.light.x) +
                                                               f.n[1] * O::set(iso.light.y) +
                                                               f.n[2] * O::set(iso.light.z));
  return f;
}

/// Ends refinement of the hits [h, h + kLanes), computes their normals,
/// shading and (for first hits) depth corrections as vectors and
/// accumulates each into its lane. Returns the trilinear samples taken.
template <class O, class T, std::size_t N>
inline std::size_t shade_hits(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::IsoParams& iso,
                              ::vismo::detail::RayBatch<N>& b, const HitList<N>& hits, std::size_t h) {
  using F = typename O::F;
  using M = typename O::M;
  const FinishedHits<O> finished = finish_hits<O>(g, iso, hits, h);
  const F t = finished.t, correction = finished.correction, shade = finished.shade;
  const F(&o)[3] = finished.o;
  const F(&d)[3] = finished.d;
  const F(&p)[3] = finished.p;
  const F(&n)[3] = finished.n;
  const std::size_t real = hits.count - h < O::kLanes ? hits.count - h : O::kLanes;
  // Lane by lane from here: there is no scatter op, and each hit updates
  // only a few values of its lane.
  alignas(64) float out[6][O::kLanes];
  std::size_t correction_samples = 0;
  F offset = O::set(0.0f);
  if (iso.quadratic_hits) {
    // A lane appears once per list, so its depth is still unset here
    // exactly when this hit will be its first.
    const auto lanes = O::load(hits.lane + h);
    const M first_hit = O::mask_and(
        O::first_n(real), O::mask_not(O::ne(O::gather(b.depth, lanes),
                                            O::set(::std::numeric_limits<float>::infinity()))));
    if (O::count_true(first_hit) > 0) {
      M sampled;
      offset = quadratic_hit_offsets<O>(g, t, O::gather(b.t_stop, lanes), o, d, n, correction, sampled);
      correction_samples = 2 * O::count_true(O::mask_and(first_hit, sampled));
    }
  }
  O::store(t, out[0]);
  for (int a = 0; a < 3; ++a) O::store(n[a], out[1 + a]);
  O::store(shade, out[4]);
  O::store(offset, out[5]);
  alignas(64) float at[3][O::kLanes];  // the hits' points, for ownership in a lattice march
  for (int a = 0; a < 3; ++a) O::store(p[a], at[a]);
  for (std::size_t l = 0; l < real; ++l)
    if (::vismo::detail::owns_point(g, at[0][l], at[1][l], at[2][l]))
      blend_hit(iso, b, static_cast<std::size_t>(hits.lane[h + l]), out[0][l], hits.surface[h + l],
              {out[1][l], out[2][l], out[3][l]}, out[4][l], out[5][l]);
  const std::size_t per_hit = iso.normals == 2 ? 0 : (iso.normals == 1 ? 3 : 6);
  return per_hit * real + correction_samples;
}

/// Refines every hit of the (non-empty) list to its final bracket
/// (iso.refinement 0 linear, 1 Illinois, 2 bisection; the exact mode's
/// stepped crossings, in a mixed scene, as refine_crossing takes them: the
/// secant, as linear), O::kLanes at a time; returns the list's size padded
/// to whole vectors.
template <class O, class T, std::size_t N>
inline std::size_t refine_hit_list(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::IsoParams& iso,
                                   HitList<N>& hits, ::vismo::detail::MarchCounters& counters) {
  const std::size_t padded = hits.pad_to(O::kLanes);
  const bool illinois = iso.refinement == 1;
  const int iterations = illinois || iso.refinement == 2 ? iso.refine_iterations : 0;
  // Iteration by iteration over all hits (not hit by hit): the loops over
  // hits have no data-dependent exit, the shape long-vector compilers want.
  for (int it = 0; it < iterations; ++it) {
    std::size_t sampled = 0;
    for (std::size_t h = 0; h < padded; h += O::kLanes) sampled += narrow_brackets<O>(g, hits, h, illinois);
    counters.samples += sampled;
    if (sampled == 0) break;  // every bracket is final: later iterations would change nothing
  }
  return padded;
}

/// Refines, shades and accumulates every hit of the list into its lane,
/// O::kLanes at a time.
template <class O, class T, std::size_t N>
inline void resolve_hit_list(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::IsoParams& iso,
                             ::vismo::detail::RayBatch<N>& b, HitList<N>& hits, ::vismo::detail::MarchCounters& counters) {
  if (hits.count == 0) return;
  const std::size_t padded = refine_hit_list<O>(g, iso, hits, counters);
  for (std::size_t h = 0; h < padded; h += O::kLanes) counters.samples += shade_hits<O>(g, iso, b, hits, h);
  counters.hits += hits.count;
}

VISMO_KERNEL_END

#endif  // per-target include guard
