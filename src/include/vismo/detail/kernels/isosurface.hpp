// The isosurface kernel, written once over a lane-ops policy O and a batch
// size N: fixed-step marching, crossing detection, hit refinement, gradient
// normals and headlight shading (the paper's section 2.1; per-target header:
// see kernel_namespace.hpp).
#if defined(VISMO_KERNELS_ISOSURFACE_HPP_) == defined(VISMO_TARGET_TOGGLE)
#ifdef VISMO_KERNELS_ISOSURFACE_HPP_
#undef VISMO_KERNELS_ISOSURFACE_HPP_
#else
#define VISMO_KERNELS_ISOSURFACE_HPP_
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "vismo/detail/active_run_search.hpp"
#include "vismo/detail/block_table.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/kernels/kernel_namespace.hpp"
#include "vismo/detail/kernels/march_types.hpp"
#include "vismo/detail/kernels/exact_cell.hpp"
#include "vismo/detail/kernels/hit_resolution.hpp"
#include "vismo/detail/kernels/trilinear.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"
#include "vismo/detail/macros.hpp"
#include "vismo/detail/ray_batch.hpp"

VISMO_KERNEL_BEGIN

/// True where the field passes `level` between two samples: below -> at or
/// above, above -> at or below. A sample exactly at the level counts once,
/// as the ray reaches it, not again as it leaves.
template <class O>
VISMO_INLINE typename O::M crosses(typename O::F f0, typename O::F f1, typename O::F level) {
  const typename O::F d0 = f0 - level, d1 = f1 - level;
  const typename O::F zero = O::set(0.0f);
  return O::mask_or(O::mask_and(O::lt(d0, zero), O::ge(d1, zero)),
                    O::mask_and(O::gt(d0, zero), O::le(d1, zero)));
}

/// True where a ray passed within `margin` of `level` at f_old without
/// crossing it and now turns away from it (f moves off the side f_old
/// stayed on): a grazing ray, whose corrected interpolant may dip across
/// the level near f_old (the near-miss check, find_graze). A NaN f_old (a
/// fresh lane) flags nothing.
template <class O>
VISMO_INLINE typename O::M turns_away(typename O::F f_old, typename O::F f, typename O::F level,
                                      typename O::F margin) {
  const typename O::F zero = O::set(0.0f), low = O::set(0.0f) - margin;
  const typename O::F rise = f - f_old, gap = f_old - level;
  const typename O::M above = O::mask_and(O::mask_and(O::gt(gap, zero), O::lt(gap, margin)), O::gt(rise, zero));
  const typename O::M below = O::mask_and(O::mask_and(O::lt(gap, zero), O::gt(gap, low)), O::lt(rise, zero));
  return O::mask_or(above, below);
}

/// Advances every lane of the batch one step: samples the field at the new
/// t (clamped to the exit, so the last sample sits on the block face) and
/// lists the lanes with a crossing or at the end of their run in
/// b.event_lane. Returns their count. Lanes past b.size are padding:
/// computed, never listed. With kAdaptive, a lane whose last sample lies
/// |f - level| from the nearest level moves that gap divided by the
/// fastest the field can change along its ray (max_difference, per voxel
/// along each axis, times the ray's voxels per unit t), when that is more
/// than its fixed step: the field cannot reach a level in between, so no
/// crossing is skipped that fixed stepping would find. With near_margin > 0
/// a lane is also listed where it turns away from a level it passed within
/// near_margin of without crossing (a grazing ray: resolve_events checks
/// the corrected interpolant there).
///
/// With kLattice (a lattice march, global_frame.hpp; never adaptive) the
/// lane's samples are the lattice points t = fl(k * dt) of its ray, k
/// counted from its entry into the global domain, the last one at or after
/// the run's end (not clamped to it: the step that straddles a block face
/// is marched whole, from the same samples in every block), clamped only to
/// t_stop, the ray's exit from the domain.
template <class O, bool kAdaptive, bool kLattice, class T, std::size_t N>
VISMO_INLINE std::size_t iso_step(const ::vismo::detail::GridAccess<T>& grid, const ::vismo::detail::IsoParams& iso,
                                  const float (&max_difference)[3], float near_margin,
                                  ::vismo::detail::RayBatch<N>& b) noexcept {
  using F = typename O::F;
  using M = typename O::M;
  const std::size_t n = b.size;
  // A local copy: the batch stores below cannot alias it, so the compiler
  // keeps corner pointers, strides and clamp bounds in registers.
  const ::vismo::detail::GridAccess<T> g = grid;
  const F diff_x = O::set(max_difference[0]), diff_y = O::set(max_difference[1]),
          diff_z = O::set(max_difference[2]);
  std::size_t events = 0;
  VISMO_IVDEP
  for (std::size_t i = 0; i < n; i += O::kLanes) {
    const F t_old = O::load(b.t + i);
    const F t_end = O::load(b.t_end + i);
    const F f_old = O::load(b.f + i);
    const F dx = O::load(b.dx + i), dy = O::load(b.dy + i), dz = O::load(b.dz + i);
    F step = O::load(b.dt + i);
    if (kAdaptive) {
      // A fresh lane's NaN f_old is read as the first level (gap 0: a
      // fixed step, as NaN gives): min of a NaN raises FE_INVALID.
      // (x86's "not equal" is false for NaN; an ordered compare is the test.)
      const F f_known = O::select(O::ge(f_old, f_old), f_old, O::set(iso.level[0]));
      F gap = O::abs(f_known - O::set(iso.level[0]));
      for (int k = 1; k < iso.count; ++k) gap = O::min(gap, O::abs(f_known - O::set(iso.level[k])));
      const F slope = O::mul_add(O::abs(dx), diff_x, O::mul_add(O::abs(dy), diff_y, O::abs(dz) * diff_z));
      // gap / slope, without dividing by a zero slope (FE_DIVBYZERO): inf
      // where the gap is positive, NaN (a fixed step) where it is not.
      const F zero = O::set(0.0f);
      const M sloped = O::gt(slope, zero);
      const F flat = O::select(O::gt(gap, zero), O::set(::std::numeric_limits<float>::infinity()),
                               O::set(::std::numeric_limits<float>::quiet_NaN()));
      const F leap = O::select(sloped, gap / O::select(sloped, slope, O::set(1.0f)), flat);
      // False for a NaN leap (a fresh lane's NaN f_old, or 0 / 0): fixed step.
      step = O::select(O::gt(leap, step), leap, step);
    }
    F t_next, t;
    if (kLattice) {
      const F k = O::load(b.step_index + i) + O::set(1.0f);
      O::store(k, b.step_index + i);
      t_next = k * step;
      t = O::min(t_next, O::load(b.t_stop + i));
    } else {
      t_next = t_old + step;
      t = O::min(t_next, t_end);
    }
    const M last = O::ge(t_next, t_end);
    const F x = O::mul_add(t, dx, O::load(b.ox + i));
    const F y = O::mul_add(t, dy, O::load(b.oy + i));
    const F z = O::mul_add(t, dz, O::load(b.oz + i));
    const F f = trilinear<O>(g, x, y, z);
    // A fresh lane's f_old is NaN: its first sample has no predecessor and
    // every comparison with NaN is false, so it flags no crossing.
    M cross = O::mask_false();
    for (int k = 0; k < iso.count; ++k) cross = O::mask_or(cross, crosses<O>(f_old, f, O::set(iso.level[k])));
    if (near_margin > 0.0f)
      for (int k = 0; k < iso.count; ++k)
        cross = O::mask_or(cross, turns_away<O>(f_old, f, O::set(iso.level[k]), O::set(near_margin)));
    const M flagged = O::mask_and(O::mask_or(cross, last), O::first_n(n - i));
    O::store(t_old, b.t_prev + i);
    O::store(t, b.t + i);
    O::store(f_old, b.f_prev + i);
    O::store(f, b.f + i);
    events += O::store_lane_indices(flagged, static_cast<std::int32_t>(i), b.event_lane + events);
  }
  b.event_count = events;
  return events;
}

/// The crossing of `level` in [t0, t1] (f - level changes sign there),
/// refined as iso.refinement says, ending with the secant of the final
/// bracket.
template <class T, std::size_t N>
inline float refine_crossing(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::RayBatch<N>& b, std::size_t i,
                             const ::vismo::detail::IsoParams& iso, float level, float t0, float f0, float t1, float f1,
                             std::uint64_t& samples) {
  float d0 = f0 - level, d1 = f1 - level;
  const int iterations = iso.refinement == 0 ? 0 : iso.refine_iterations;
  if (iso.refinement == 2) {
    for (int it = 0; it < iterations; ++it) {
      const float tm = 0.5f * (t0 + t1);
      if (!(tm > t0 && tm < t1)) break;
      const float dm = sample_lane(g, b, i, tm) - level;
      ++samples;
      if (dm == 0.0f) return tm;
      if ((dm < 0.0f) == (d0 < 0.0f)) {
        t0 = tm;
        d0 = dm;
      } else {
        t1 = tm;
        d1 = dm;
      }
    }
  }
  int kept_side = 0;  // which end survived the last iteration (for Illinois)
  for (int it = 0; iso.refinement == 1 && it < iterations; ++it) {
    if (d0 == d1) break;
    const float tm = t0 + (t1 - t0) * (d0 / (d0 - d1));
    if (!(tm > t0 && tm < t1)) break;  // bracket at float resolution
    const float dm = sample_lane(g, b, i, tm) - level;
    ++samples;
    if (dm == 0.0f) return tm;
    if ((dm < 0.0f) == (d0 < 0.0f)) {
      t0 = tm;
      d0 = dm;
      if (kept_side == 1) d1 *= 0.5f;
      kept_side = 1;
    } else {
      t1 = tm;
      d1 = dm;
      if (kept_side == -1) d0 *= 0.5f;
      kept_side = -1;
    }
  }
  if (d0 == d1) return 0.5f * (t0 + t1);
  const float t = t0 + (t1 - t0) * (d0 / (d0 - d1));
  return t < t0 ? t0 : (t > t1 ? t1 : t);
}

/// World-space unit normal from central differences of the trilinear field
/// one voxel either side (equal to trilinearly interpolated node central
/// differences, which is how they are taken: correction_and_differences);
/// a zero gradient (plateau, constant field) faces the light. With
/// iso.normals: central (above), forward differences from the hit (whose
/// value is the level: 3 samples), or none (facing the light). With
/// `correction`, also the quadratic correction at the hit, which central
/// normals read from the same nodes.
template <class T, std::size_t N>
inline ::vismo::Vec3f gradient_normal(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::RayBatch<N>& b,
                                      std::size_t i, float t, const ::vismo::detail::IsoParams& iso, float level,
                                      std::uint64_t& samples, float* correction = nullptr) {
  using S = ::vismo::detail::ScalarLaneOps;
  const ::vismo::Vec3f light = iso.light;
  const float x = S::mul_add(t, b.dx[i], b.ox[i]);
  const float y = S::mul_add(t, b.dy[i], b.oy[i]);
  const float z = S::mul_add(t, b.dz[i], b.oz[i]);
  if (iso.normals != 0 && correction != nullptr) *correction = quadratic_correction<S>(g, x, y, z);
  if (iso.normals == 2) return -light;
  float gx, gy, gz;
  if (iso.normals == 1) {
    gx = trilinear<S>(g, x + 1.0f, y, z) - level;
    gy = trilinear<S>(g, x, y + 1.0f, z) - level;
    gz = trilinear<S>(g, x, y, z + 1.0f) - level;
    samples += 3;
  } else {
    float difference[3];
    const float c = correction_and_differences<S, true>(g, x, y, z, difference);
    if (correction != nullptr) *correction = c;
    gx = difference[0];
    gy = difference[1];
    gz = difference[2];
    samples += 6;  // what they stand for: six trilinear samples' worth
  }
  const ::vismo::Vec3f w{gx * g.normal_scale[0], gy * g.normal_scale[1], gz * g.normal_scale[2]};
  // Scaled by its largest component before squaring (as hit_normals): tiny
  // spacing or values then neither overflow nor underflow the length.
  const float largest = ::std::max(::std::max(::std::fabs(w.x), ::std::fabs(w.y)), ::std::fabs(w.z));
  if (!(largest > 0.0f) || !(largest < ::std::numeric_limits<float>::infinity())) return -light;
  const ::vismo::Vec3f u{w.x / largest, w.y / largest, w.z / largest};
  const float len = std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
  return {u.x / len, u.y / len, u.z / len};
}

/// Blends a finished lane "under" its pixel (blocks arrive front to back).
template <std::size_t N>
inline void write_lane(const ::vismo::detail::RayBatch<N>& b, std::size_t i, const ::vismo::detail::PixelSink& sink) {
  if (!(b.a[i] > 0.0f)) return;
  const std::size_t p = static_cast<std::size_t>(b.pixel[i]) - sink.first_pixel;
  float* dst = sink.rgba + 4 * p;
  const float keep = 1.0f - dst[3];
  dst[0] += keep * b.r[i];
  dst[1] += keep * b.g[i];
  dst[2] += keep * b.b[i];
  dst[3] += keep * b.a[i];
  if (sink.depth[p] == ::std::numeric_limits<float>::infinity()) {
    sink.depth[p] = b.depth[i];
    if (sink.normals != nullptr) {
      sink.normals[3 * p] = b.nx[i];
      sink.normals[3 * p + 1] = b.ny[i];
      sink.normals[3 * p + 2] = b.nz[i];
    }
  }
}

/// Whether lane i's point at t lies in the block's region (owns_point):
/// every point of a block that marches its own frame; in a lattice march,
/// the one block whose half-open region holds it.
template <class T, std::size_t N>
inline bool owns_lane_point(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::RayBatch<N>& b,
                            std::size_t i, float t) {
  using S = ::vismo::detail::ScalarLaneOps;
  return ::vismo::detail::owns_point(g, S::mul_add(t, b.dx[i], b.ox[i]), S::mul_add(t, b.dy[i], b.oy[i]),
                                     S::mul_add(t, b.dz[i], b.oz[i]));
}

/// Shades the crossing of isosurface k at t and accumulates it front to
/// back into lane i (premultiplied); records the first hit's depth (moved
/// by the hit correction if asked, unless t is already on the corrected
/// surface) and normal.
template <class O, class T, std::size_t N>
inline void shade_hit(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::IsoParams& iso, ::vismo::detail::RayBatch<N>& b,
                      std::size_t i, float t, int k, ::vismo::detail::MarchCounters& counters,
                      bool on_corrected_surface = false) {
  if (!owns_lane_point(g, b, i, t)) return;  // another block's hit (a lattice march)
  float correction = 0.0f;
  const ::vismo::Vec3f normal =
      gradient_normal(g, b, i, t, iso, iso.level[k], counters.samples,
                      on_corrected_surface || !iso.quadratic_hits ? nullptr : &correction);
  const float shade = iso.ambient + iso.diffuse * std::fabs(::vismo::dot(normal, iso.light));
  if (on_corrected_surface)
    blend_hit(iso, b, i, t, k, normal, shade, 0.0f);
  else
    accumulate_hit(g, iso, b, i, t, k, normal, shade, correction, counters.samples);
  ++counters.hits;
}

/// Lane i's origin in the block's own index space, where its macro cells
/// are (a lattice march keeps the global one; the difference need not be
/// exact: the run ends are rounded out to lattice points).
template <class Batch>
inline ::vismo::Vec3f block_origin(const ::vismo::detail::ActiveGrid& active, const Batch& b, std::size_t i) {
  return {b.ox[i] - active.node_offset[0], b.oy[i] - active.node_offset[1], b.oz[i] - active.node_offset[2]};
}

/// The run of active cells after lane i's current one, before its exit
/// from the block: false when there is none (block skipping).
template <class Batch>
inline bool lane_next_run(const ::vismo::detail::ActiveGrid& active, const Batch& b, std::size_t i, float& run_start,
                          float& run_end) {
  return b.t_end[i] < b.t_exit[i] &&
         ::vismo::detail::next_active_run(active, block_origin(active, b, i), {b.dx[i], b.dy[i], b.dz[i]}, b.t_end[i],
                                  b.t_exit[i], run_start, run_end);
}

/// Lane i goes on at the active run [run_start, run_end] of its block
/// (block skipping). `restart` is how far before the run start the lane's t
/// goes (one step for fixed stepping: the next step lands on the run start).
///
/// In a lattice march the lane goes on from the last lattice point at or
/// before the run's start, or, where that is not past its latest sample
/// (the two runs' lattice steps meet), marches on without a restart.
template <std::size_t N>
inline void begin_next_run(const ::vismo::detail::ActiveGrid& active, ::vismo::detail::RayBatch<N>& b, std::size_t i,
                           float run_start, float run_end, float restart) {
  if (active.lattice) {
    const float first = ::std::floor(run_start / b.dt[i]);
    b.t_end[i] = run_end;
    if (first <= b.step_index[i]) return;
    b.step_index[i] = first - 1.0f;
    b.f[i] = ::std::numeric_limits<float>::quiet_NaN();
    return;
  }
  b.t[i] = run_start - restart;
  b.t_end[i] = run_end;
  // The lane's f belongs to the sample at the previous run's end, not to
  // t: a NaN makes the next step a plain one (adaptive stepping must not
  // leap from a value sampled elsewhere) and tests no crossing at the run
  // start, where the skipped cells leave the field on the same side of
  // every level as at the previous run's end.
  b.f[i] = ::std::numeric_limits<float>::quiet_NaN();
}

/// Writes lane i under its pixel and marks it finished.
template <std::size_t N>
inline void finish_lane(::vismo::detail::RayBatch<N>& b, std::size_t i, const ::vismo::detail::PixelSink& sink) {
  write_lane(b, i, sink);
  b.state[i] = ::vismo::detail::kLaneFinished;
}

/// After lane i's hits: finishes it if opaque or past its last run (writing
/// it under its pixel), or moves it on to the next active run (block
/// skipping) with begin_next_run. Returns true if the lane finished.
template <std::size_t N>
inline bool finish_or_advance(const ::vismo::detail::ActiveGrid& active, const ::vismo::detail::IsoParams& iso,
                              ::vismo::detail::RayBatch<N>& b, std::size_t i, float restart,
                              const ::vismo::detail::PixelSink& sink) {
  bool done = b.a[i] >= iso.opaque_threshold;
  if (!done && b.t[i] >= b.t_end[i]) {
    float run_start = 0.0f, run_end = 0.0f;
    done = !lane_next_run(active, b, i, run_start, run_end);
    if (!done) begin_next_run(active, b, i, run_start, run_end, restart);
  }
  if (done) finish_lane(b, i, sink);
  return done;
}

/// Whether lane i, not opaque yet, has reached its run's end short of its
/// exit from the block: the lanes whose next run a search must find.
template <class Batch>
inline bool searches_next_run(const Batch& b, std::size_t i, float opaque_threshold) {
  return b.a[i] < opaque_threshold && b.t[i] >= b.t_end[i] && b.t_end[i] < b.t_exit[i];
}

/// Lanes' searches for the run after their current one (from t_end to
/// t_exit), gathered and run RunQueries::kMax at a time through
/// find_active_runs (SIMD where the backend has it): each searched lane i
/// goes to found(i, run_start, run_end), or to none(i) when no run is left.
template <class Batch, class Found, class None>
class RunSearches {
 public:
  RunSearches(const ::vismo::detail::ActiveGrid& active, const Batch& b, Found found, None none)
      : active_(active), b_(b), found_(found), none_(none) {}

  void add(std::size_t i) {
    runs_.set(pending_, block_origin(active_, b_, i), {b_.dx[i], b_.dy[i], b_.dz[i]}, b_.t_end[i], b_.t_exit[i]);
    lane_[pending_++] = i;
    if (pending_ == ::vismo::detail::RunQueries::kMax) run();
  }
  /// Searches what is pending.
  void run() {
    ::vismo::detail::find_active_runs(active_, pending_, runs_);
    for (std::size_t q = 0; q < pending_; ++q)
      if (runs_.found[q] != 0)
        found_(lane_[q], runs_.t_start[q], runs_.t_end[q]);
      else
        none_(lane_[q]);
    pending_ = 0;
  }
  const ::vismo::WalkCounters& walk() const { return runs_.walk; }

 private:
  const ::vismo::detail::ActiveGrid& active_;
  const Batch& b_;
  Found found_;
  None none_;
  ::vismo::detail::RunQueries runs_;
  std::size_t lane_[::vismo::detail::RunQueries::kMax];
  std::size_t pending_ = 0;
};

/// finish_or_advance for the batch's listed events (b.event_lane) with a
/// restart of one step, the lanes that need their next run searched
/// together (RunSearches; their work is added to counters.walk). Returns
/// how many lanes finished.
template <std::size_t N>
inline std::size_t finish_or_advance_events(const ::vismo::detail::ActiveGrid& active, const ::vismo::detail::IsoParams& iso,
                                            ::vismo::detail::RayBatch<N>& b, const ::vismo::detail::PixelSink& sink,
                                            ::vismo::detail::MarchCounters& counters) {
  std::size_t finished = 0;
  RunSearches searches(
      active, b,
      [&](std::size_t i, float run_start, float run_end) { begin_next_run(active, b, i, run_start, run_end, b.dt[i]); },
      [&](std::size_t i) {
        finish_lane(b, i, sink);
        ++finished;
      });
  for (std::size_t e = 0; e < b.event_count; ++e) {
    const std::size_t i = static_cast<std::size_t>(b.event_lane[e]);
    if (b.state[i] != ::vismo::detail::kLaneLive) continue;
    if (searches_next_run(b, i, iso.opaque_threshold))
      searches.add(i);
    else
      finished += finish_or_advance(active, iso, b, i, b.dt[i], sink) ? 1 : 0;
  }
  searches.run();
  counters.walk.add(searches.walk());
  return finished;
}

/// Adds the crossing of level k at t to the first `count` crossings of a
/// step, kept sorted by t (several levels may cross within one step).
inline void insert_in_ray_order(float* hit_t, int* hit_k, int& count, float t, int k) {
  int j = count++;
  for (; j > 0 && hit_t[j - 1] > t; --j) {
    hit_t[j] = hit_t[j - 1];
    hit_k[j] = hit_k[j - 1];
  }
  hit_t[j] = t;
  hit_k[j] = k;
}

/// Refines every crossing of lane i's step and shades them in ray order
/// while the lane is not opaque, one lane with scalar samples: the path of
/// lanes that cross several levels in one step (or are already opaque).
template <class O, class T, std::size_t N>
inline void resolve_lane_crossings(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::IsoParams& iso,
                                   ::vismo::detail::RayBatch<N>& b, std::size_t i, ::vismo::detail::MarchCounters& counters) {
  float hit_t[::vismo::detail::kMaxIsosurfaces];
  int hit_k[::vismo::detail::kMaxIsosurfaces];
  int hits = 0;
  for (int k = 0; k < iso.count; ++k) {
    if (!crosses<::vismo::detail::ScalarLaneOps>(b.f_prev[i], b.f[i], iso.level[k])) continue;
    const float t = refine_crossing(g, b, i, iso, iso.level[k], b.t_prev[i], b.f_prev[i], b.t[i], b.f[i],
                                    counters.samples);
    insert_in_ray_order(hit_t, hit_k, hits, t, k);
  }
  for (int h = 0; h < hits && b.a[i] < iso.opaque_threshold; ++h)
    shade_hit<O>(g, iso, b, i, hit_t[h], hit_k[h], counters);
}

/// The corrected field (trilinear plus quadratic correction) minus `level`
/// at t along lane i's ray.
template <class T, std::size_t N>
inline float corrected_gap(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::RayBatch<N>& b, std::size_t i, float t,
                           float level) {
  using S = ::vismo::detail::ScalarLaneOps;
  const float x = S::mul_add(t, b.dx[i], b.ox[i]), y = S::mul_add(t, b.dy[i], b.oy[i]),
              z = S::mul_add(t, b.dz[i], b.oz[i]);
  return trilinear<S>(g, x, y, z) + quadratic_correction<S>(g, x, y, z) - level;
}

/// A power of two that brings `largest` (positive, finite) near 1, within
/// [2^-100, 2^100]: scaling by it is exact.
inline float unit_scale(float largest) {
  const int exponent = ::std::min(100, ::std::max(-100, ::std::ilogb(largest)));
  return ::std::ldexp(1.0f, -exponent);
}

/// The vertex of the parabola through (t0, g0), (t1, g1), (t2, g2) with
/// t0 < t1 < t2 and positive gaps, clamped to [t0, t2]; false where the
/// three points are not convex. The gaps and the distances from t1 are
/// first scaled by powers of two (exact, so the vertex's bits are those of
/// the unscaled formula) that bring the largest of each near 1: squared
/// distances times gaps overflow float for gaps near float's largest, or for
/// distances of 1e19 world units at the largest spacing a field may have
/// (FE_OVERFLOW in a host that traps it).
inline bool parabola_vertex(float t0, float g0, float t1, float g1, float t2, float g2, float& vertex) {
  const float span = ::std::max(t1 - t0, t2 - t1);
  if (!(span > 0.0f)) return false;  // the three points coincide
  const float gap_scale = unit_scale(::std::max(g0, ::std::max(g1, g2)));
  g0 *= gap_scale, g1 *= gap_scale, g2 *= gap_scale;
  const float t_scale = unit_scale(span);
  const float before = (t1 - t0) * t_scale, after = (t1 - t2) * t_scale;
  const float p = before * (g1 - g2), q = after * (g1 - g0);
  const float den = p - q;
  if (!(den < 0.0f)) return false;
  vertex = ::std::min(t2, ::std::max(t0, t1 - 0.5f * (before * p - after * q) / den / t_scale));
  return true;
}

/// From (t_out, g_out) on the side of the level the samples stayed on
/// (sign * gap > 0) to (t_in, g_in) across it: six bisections, then a
/// secant step between the last two. The hit lands within rounding of the
/// corrected surface whatever bracket the samples gave, so renders that
/// step differently (other block sizes) agree on it.
template <class T, std::size_t N>
inline float corrected_crossing(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::RayBatch<N>& b, std::size_t i,
                                float level, float sign, float t_out, float g_out, float t_in, float g_in,
                                ::vismo::detail::MarchCounters& counters) {
  float t0 = t_out, g0 = g_out, t1 = t_in, g1 = g_in;
  for (int it = 0; it < 6; ++it) {
    const float tm = 0.5f * (t0 + t1);
    const float gm = sign * corrected_gap(g, b, i, tm, level);
    if (gm > 0.0f) {
      t0 = tm;
      g0 = gm;
    } else {
      t1 = tm;
      g1 = gm;
    }
  }
  counters.samples += 6;
  return g0 - g1 > 0.0f ? t0 + (t1 - t0) * (g0 / (g0 - g1)) : 0.5f * (t0 + t1);
}

/// Where a grazing ray meets the corrected interpolant of one level
/// (find_graze): its first crossing, and the crossing back after it
/// (exit < 0: not asked for, or not within the search's window, which
/// ends at `end`).
struct Graze {
  float entry = -1.0f;
  float exit = -1.0f;
  float end = -1.0f;
};

/// A lane that passed within `margin` of `level` without its samples
/// crossing it: the corrected interpolant may cross where the trilinear one
/// does not (small curved features, which trilinear interpolation shrinks),
/// or the trilinear one may dip across between two samples. Looks for the
/// corrected field's extremum over the last two steps (parabolic
/// interpolation) and, if it lies across the level, finds the first
/// crossing before it (and with `want_exit`, for translucent surfaces,
/// the crossing back after it). The samples' point nearest the level is at
/// t_low with value f_low, and the search reaches at least to t_after (a
/// stepped ray: its last two samples). False where it finds no crossing.
template <class T, std::size_t N>
inline bool find_graze(const ::vismo::detail::GridAccess<T>& g, float level, float margin, const ::vismo::detail::RayBatch<N>& b,
                       std::size_t i, float t_low, float f_low, float t_after, bool want_exit, Graze& graze,
                       ::vismo::detail::MarchCounters& counters) {
  const float gap = f_low - level;
  if (!(::std::fabs(gap) < margin)) return false;
  const float sign = gap > 0.0f ? 1.0f : -1.0f;  // which side the samples stayed on
  // The search spans the steps either side of the lowest sample, and at
  // least kGrazeReach voxels: the trilinear interpolant's minimum along
  // the ray snaps towards cell faces, so the corrected one's can lie a
  // voxel or more away, and windows of a small step missed it (128
  // spheres R/4: 869 silhouette pixels lost at step 1/4, 115 at 1).
  constexpr float kGrazeReach = 2.0f;
  const float d[3] = {b.dx[i], b.dy[i], b.dz[i]};
  const float voxel = 1.0f / index_length<::vismo::detail::ScalarLaneOps>(g, d);
  const float reach = ::std::max(b.dt[i], kGrazeReach * voxel);
  // A lattice march clips the window to the domain, not to the block's run.
  const float lo = ::std::max(0.0f, t_low - reach),
              hi = ::std::max(t_after, ::std::min(t_low + reach, g.lattice ? b.t_stop[i] : b.t_end[i]));
  const float start = sign * corrected_gap(g, b, i, lo, level);
  if (!(start > 0.0f)) return false;  // already across at the bracket's start: not a graze
  // The minimum of sign * gap over [lo, hi] by successive parabolic
  // interpolation from the three sample positions: along a grazing ray
  // the corrected field is nearly a parabola there, so two vertices find
  // a dip (5 corrected samples, against 11 for a golden section that
  // found the same pixels).
  float t0 = lo, t1 = t_low > lo && t_low < hi ? t_low : 0.5f * (lo + hi), t2 = hi;
  float g0 = start, g1 = sign * corrected_gap(g, b, i, t1, level), g2 = sign * corrected_gap(g, b, i, t2, level);
  const float end = g2;  // at hi, where the exit's bracket ends
  int samples = 3;
  float t_across = -1.0f, g_across = 0.0f;
  if (g1 <= 0.0f) {
    t_across = t1;
    g_across = g1;
  } else if (g2 <= 0.0f) {
    t_across = t2;
    g_across = g2;
  }
  for (int it = 0; it < 2 && t_across < 0.0f; ++it) {
    float tv = 0.0f;
    if (!parabola_vertex(t0, g0, t1, g1, t2, g2, tv)) break;  // not convex: the minimum is at an end, which stayed across
    const float gv = sign * corrected_gap(g, b, i, tv, level);
    ++samples;
    if (gv <= 0.0f) {
      t_across = tv;
      g_across = gv;
      break;
    }
    // Keep the three points around the lowest.
    if (tv < t1) {
      if (gv < g1) {
        t2 = t1, g2 = g1;
        t1 = tv, g1 = gv;
      } else {
        t0 = tv, g0 = gv;
      }
    } else {
      if (gv < g1) {
        t0 = t1, g0 = g1;
        t1 = tv, g1 = gv;
      } else {
        t2 = tv, g2 = gv;
      }
    }
  }
  counters.samples += static_cast<std::uint64_t>(samples);
  if (t_across < 0.0f) return false;
  graze.end = hi;
  graze.entry = corrected_crossing(g, b, i, level, sign, lo, start, t_across, g_across, counters);
  graze.exit = want_exit && end > 0.0f
                   ? corrected_crossing(g, b, i, level, sign, hi, end, t_across, g_across, counters)
                   : -1.0f;
  return true;
}

/// find_graze for each level in turn: shades the first graze found (an
/// opaque surface's silhouette; one graze per step is enough, levels this
/// close are rare).
template <class O, class T, std::size_t N>
inline void resolve_near_miss(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::IsoParams& iso, float margin,
                              ::vismo::detail::RayBatch<N>& b, std::size_t i, float t_low, float f_low, float t_after,
                              ::vismo::detail::MarchCounters& counters) {
  for (int k = 0; k < iso.count; ++k) {
    Graze graze;
    if (!find_graze(g, iso.level[k], margin, b, i, t_low, f_low, t_after, false, graze, counters)) continue;
    shade_hit<O>(g, iso, b, i, graze.entry, k, counters, /*on_corrected_surface=*/true);
    return;
  }
}

/// Handles the flagged lanes of a fixed-step march: refines and shades
/// each crossing in ray order, then finishes the lane or moves it to its
/// next run. Returns how many lanes finished. The common case, a lane that
/// crosses one level, is resolved O::kLanes hits at a time
/// (hit_resolution.hpp); lanes crossing several go one by one.
/// `single` is the caller's list, zeroed once (see IsoSteps).
template <class O, class T, std::size_t N>
inline std::size_t resolve_events(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::ActiveGrid& active,
                                  const ::vismo::detail::IsoParams& iso, ::vismo::detail::RayBatch<N>& b, HitList<N>& single,
                                  const ::vismo::detail::PixelSink& sink, ::vismo::detail::MarchCounters& counters) noexcept {
  single.count = 0;
  for (std::size_t e = 0; e < b.event_count; ++e) {
    const std::size_t i = static_cast<std::size_t>(b.event_lane[e]);
    if (b.state[i] != ::vismo::detail::kLaneLive) continue;
    int crossed = 0, surface = 0;
    for (int k = 0; k < iso.count; ++k) {
      if (!crosses<::vismo::detail::ScalarLaneOps>(b.f_prev[i], b.f[i], iso.level[k])) continue;
      ++crossed;
      surface = k;
    }
    if (crossed == 1 && b.a[i] < iso.opaque_threshold) {
      single.add(b, i, surface, iso.level[surface]);
    } else if (crossed > 0) {
      resolve_lane_crossings<O>(g, iso, b, i, counters);
    } else if (active.correction_bound > 0.0f && iso.quadratic_hits && b.a[i] < iso.opaque_threshold) {
      resolve_near_miss<O>(g, iso, active.correction_bound, b, i, b.t_prev[i], b.f_prev[i], b.t[i], counters);
    }
  }
  resolve_hit_list<O>(g, iso, b, single, counters);
  return finish_or_advance_events(active, iso, b, sink, counters);
}

/// The exact mode's near-miss check, for a cell that lane i crosses no
/// level in: where the trilinear interpolant turns away from a level
/// within the correction bound, the corrected one may cross it (small
/// spheres, which trilinear interpolation shrinks, keep their silhouettes);
/// resolve_near_miss then searches it around that turn, as it does around
/// the lowest sample of a stepped ray.
/// `cubics` are the cell's cell_cubic per level.
template <class O, class T, std::size_t N>
inline void exact_near_miss(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::IsoParams& iso, float margin,
                            const ::vismo::detail::CellCubic* cubics, ::vismo::detail::RayBatch<N>& b, std::size_t i,
                            ::vismo::detail::MarchCounters& counters) {
  for (int k = 0; k < iso.count; ++k) {
    float t_turn = 0.0f, gap = 0.0f;
    if (!::vismo::detail::closest_turn(cubics[k], t_turn, gap) || !(::std::fabs(gap) < margin)) continue;
    const float alpha = b.a[i];
    resolve_near_miss<O>(g, iso, margin, b, i, t_turn, iso.level[k] + gap, t_turn, counters);
    if (b.a[i] != alpha) return;
  }
}

/// The exact mode's step: every live lane crosses one grid cell, finding
/// the crossings of every level inside it from the cubic that the
/// trilinear interpolant is along the ray (exact_cell.hpp), so no crossing
/// of the interpolant is missed, however thin. Returns lanes finished.
/// The lane's f holds the t up to which crossings are already taken (NaN:
/// fresh lane, a crossing exactly at its entry counts).
template <class O, class T, std::size_t N>
inline std::size_t exact_step(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::ActiveGrid& active,
                              const ::vismo::detail::IsoParams& iso, ::vismo::detail::RayBatch<N>& b,
                              const ::vismo::detail::PixelSink& sink, ::vismo::detail::MarchCounters& counters) noexcept {
  std::size_t finished = 0;
  for (std::size_t i = 0; i < b.size; ++i) {
    if (b.state[i] != ::vismo::detail::kLaneLive) continue;
    // A fresh lane starts one step before its run (fixed-step convention).
    if (b.f[i] != b.f[i]) b.t[i] = ::std::min(b.t[i] + b.dt[i], b.t_end[i]);
    const float t0 = ::std::max(b.t[i], 0.0f);
    const ::vismo::detail::CellSpan cell =
        ::vismo::detail::cell_span(g, {b.ox[i], b.oy[i], b.oz[i]}, {b.dx[i], b.dy[i], b.dz[i]}, t0, b.t_end[i]);
    const bool fresh = b.f[i] != b.f[i];
    const float taken = fresh ? -::std::numeric_limits<float>::infinity() : b.f[i];
    // Each level's cubic serves both the crossing search and the near-miss check.
    ::vismo::detail::CellCubic cubics[::vismo::detail::kMaxIsosurfaces];
    float hits_t[::vismo::detail::kMaxIsosurfaces];
    int hits_k[::vismo::detail::kMaxIsosurfaces];
    int hits = 0;
    for (int k = 0; k < iso.count; ++k) {
      float t_hit;
      cubics[k] = ::vismo::detail::cell_cubic(g, cell, iso.level[k]);
      if (!::vismo::detail::first_cell_crossing(cubics[k], cell, fresh, taken, t_hit)) continue;
      insert_in_ray_order(hits_t, hits_k, hits, t_hit, k);
    }
    if (hits > 0 && b.a[i] < iso.opaque_threshold) {
      // Take the nearest crossing; the lane looks for later ones in this
      // same cell next step (translucent surfaces).
      shade_hit<O>(g, iso, b, i, hits_t[0], hits_k[0], counters);
      b.t[i] = hits_t[0];
      b.f[i] = ::vismo::detail::crossing_guard(cell, hits_t[0]);
    } else {
      if (active.correction_bound > 0.0f && iso.quadratic_hits && b.a[i] < iso.opaque_threshold)
        exact_near_miss<O>(g, iso, active.correction_bound, cubics, b, i, counters);
      b.t[i] = cell.t1;
      b.f[i] = -::std::numeric_limits<float>::infinity();
    }
    if (b.a[i] >= iso.opaque_threshold || b.t[i] >= b.t_end[i]) {
      const bool done = finish_or_advance(active, iso, b, i, 0.0f, sink);
      finished += done ? 1 : 0;
      if (!done) b.f[i] = -::std::numeric_limits<float>::infinity();
    }
  }
  return finished;
}

/// The isosurface-only scene's step for march_block: every lane one fixed
/// or adaptive step (iso_step) and its events resolved (resolve_events), or
/// one grid cell in the exact mode (exact_step).
template <class O, class T, std::size_t N>
class IsoSteps {
 public:
  IsoSteps(const ::vismo::detail::GridAccess<T>& grid, const ::vismo::detail::ActiveGrid& active, const ::vismo::detail::IsoParams& iso,
           const ::vismo::detail::PixelSink& sink)
      : grid_(grid),
        active_(active),
        iso_(iso),
        sink_(sink),
        adaptive_(std::isfinite(active.max_difference[0]) && std::isfinite(active.max_difference[1]) &&
                  std::isfinite(active.max_difference[2]) && iso.count > 0),
        near_(iso.quadratic_hits ? active.correction_bound : 0.0f) {}

  void start(::vismo::detail::RayBatch<N>&) const {}
  static constexpr std::uint64_t samples_per_lane_step() { return 1; }

  std::size_t step(::vismo::detail::RayBatch<N>& b, ::vismo::detail::MarchCounters& counters) noexcept {
    if (iso_.refinement == ::vismo::detail::kExactRefinement) return exact_step<O>(grid_, active_, iso_, b, sink_, counters);
    const std::size_t events = active_.lattice ? iso_step<O, false, true>(grid_, iso_, active_.max_difference, near_, b)
                               : adaptive_     ? iso_step<O, true, false>(grid_, iso_, active_.max_difference, near_, b)
                                               : iso_step<O, false, false>(grid_, iso_, active_.max_difference, near_, b);
    return events > 0 ? resolve_events<O>(grid_, active_, iso_, b, single_, sink_, counters) : 0;
  }

 private:
  const ::vismo::detail::GridAccess<T>& grid_;
  const ::vismo::detail::ActiveGrid& active_;
  const ::vismo::detail::IsoParams& iso_;
  const ::vismo::detail::PixelSink& sink_;
  const bool adaptive_;
  const float near_;
  // Zeroed once per march, not per step: GCC's SLP vectoriser reads a
  // hit's neighbours into spare lanes (shade_hits multiplies
  // direction[a][h + 1] with ScalarLaneOps), so entries past `count` must
  // hold finite values, never stack garbage (an sNaN there raised
  // FE_INVALID). Later entries only ever hold real hits' finite values.
  HitList<N> single_{};
};

VISMO_KERNEL_END

#endif  // per-target include guard
