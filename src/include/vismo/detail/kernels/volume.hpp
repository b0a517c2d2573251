// The mixed-scene kernel, written once over a lane-ops policy O and a batch
// size N: emission-absorption volume rendering with a transfer function,
// isosurfaces of several fields and translucent slices, met in ray order
// along each ray (per-target header: see kernel_namespace.hpp).
//
// A ray's samples cut it into segments that tile [run start, run end]
// exactly: each step integrates [t_prev, t] and the next one starts where it
// ended; an isosurface or slice met inside a step splits its segment there.
// Skipped macro cells have zero extinction (block table against the
// transfer function's non-zero intervals), so runs tile the ray as well.
#if defined(VISMO_KERNELS_VOLUME_HPP_) == defined(VISMO_TARGET_TOGGLE)
#ifdef VISMO_KERNELS_VOLUME_HPP_
#undef VISMO_KERNELS_VOLUME_HPP_
#else
#define VISMO_KERNELS_VOLUME_HPP_
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>

#include "vismo/detail/block_table.hpp"
#include "vismo/detail/kernels/isosurface.hpp"
#include "vismo/detail/kernels/kernel_namespace.hpp"
#include "vismo/detail/kernels/scene_types.hpp"
#include "vismo/detail/kernels/trilinear.hpp"
#include "vismo/detail/kernels/volume_segment.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"
#include "vismo/detail/macros.hpp"
#include "vismo/detail/marcher.hpp"
#include "vismo/detail/scene_batch.hpp"

VISMO_KERNEL_BEGIN

/// Lane i's (or, for a vector O, lanes i...'s) volume sample at t (`prev`:
/// at t_prev) from the batch.
template <class O, class I = AnyIntegration, std::size_t N>
VISMO_INLINE VolumePoint<O> load_point(const ::vismo::detail::SceneParams& p, const ::vismo::detail::SceneBatch<N>& b,
                                       std::size_t i, bool prev) {
  const auto& samples = b.volume(prev);
  VolumePoint<O> v;
  v.value = O::load((prev ? b.value_prev(p.volume_field) : b.value(p.volume_field)) + i);
  v.sigma = O::load(samples.sigma + i);
  v.red = O::load(samples.er + i);
  v.green = O::load(samples.eg + i);
  v.blue = O::load(samples.eb + i);
  if (I::preintegrated(p)) {
    for (int c = 0; c < 4; ++c) v.integral[c] = O::load(samples.integral[c] + i);
    v.shade = O::load(samples.shade + i);
  } else {
    for (auto& c : v.integral) c = O::set(0.0f);
    v.shade = O::set(1.0f);
  }
  return v;
}

/// Stores a volume sample as the batch's at t (`prev`: at t_prev); the
/// field value is stored with the other fields.
template <class O, class I = AnyIntegration, std::size_t N>
VISMO_INLINE void store_point(const ::vismo::detail::SceneParams& p, const VolumePoint<O>& v,
                              ::vismo::detail::SceneBatch<N>& b, std::size_t i, bool prev) {
  auto& samples = b.volume(prev);
  O::store(v.sigma, samples.sigma + i);
  O::store(v.red, samples.er + i);
  O::store(v.green, samples.eg + i);
  O::store(v.blue, samples.eb + i);
  if (I::preintegrated(p)) {
    for (int c = 0; c < 4; ++c) O::store(v.integral[c], samples.integral[c] + i);
    O::store(v.shade, samples.shade + i);
  }
}

/// Signed index-space distance of lane points from slice s's plane.
template <class O>
VISMO_INLINE typename O::F plane_distance(const ::vismo::detail::SliceParams& s, typename O::F x, typename O::F y,
                                          typename O::F z) {
  return O::mul_add(O::set(s.normal[0]), x, O::mul_add(O::set(s.normal[1]), y, O::mul_add(O::set(s.normal[2]), z, O::set(-s.offset))));
}

/// How far along t from a lane's sample `gap` (the sample's distance to
/// what it must not reach) lasts at the rate `slope`: gap / slope, at most
/// `limit` (also for a flat field), 0 for no gap; without dividing by zero
/// or overflowing (the quotient is taken only where it is below `limit`).
template <class O>
VISMO_INLINE typename O::F reach_of(typename O::F gap, typename O::F slope, typename O::F limit) {
  const typename O::F zero = O::set(0.0f);
  const typename O::M positive = O::gt(gap, zero);
  const typename O::M within = O::mask_and(positive, O::lt(gap, slope * limit));
  const typename O::F quotient = gap / O::select(within, slope, O::set(1.0f));
  return O::select(within, quotient, O::select(positive, limit, zero));
}

/// Adaptive stepping of a mixed scene, kept on the sampling lattice: from
/// its sample at t0, a lane in `leaps` goes on past t_next (its next
/// lattice point) by as many whole steps dt as stay within 3/4 of the reach
/// in which no event can happen: no isosurface's field comes within its
/// near-miss margin of its level, no translucent slice is met, and the
/// volume's field stays outside the values of non-zero extinction (so the
/// skipped segments would absorb nothing) or, with p.volume_leap_steps, the
/// leap takes at most that many steps (the volume's own step: the skipped
/// samples change only its integral, within the step's budget). Each field
/// changes along the ray by at most sum |d_a| G_a per unit t (G:
/// p.max_difference, the Lipschitz bound of the trilinear interpolant); a
/// plane's distance changes linearly. The lattice points are reached by the
/// same float additions fixed stepping makes, so the lane samples where
/// fixed stepping would and meets every event at the same samples.
/// (`gap` loses a rounding allowance of the
/// values, so rounding of the samples cannot cross what exact arithmetic
/// keeps apart.) Returns how many whole steps past t_next the lanes leap
/// (0 for lanes that take the fixed step): a lattice march adds them to its
/// lattice index, a lane in its own frame takes them as additions of dt
/// (add_whole_steps below).
template <class O, std::size_t N>
VISMO_INLINE typename O::F leap_steps(const ::vismo::detail::SceneParams& p, const ::vismo::detail::SceneBatch<N>& b,
                                      std::size_t i, typename O::M leaps, typename O::F t0, typename O::F t_next,
                                      typename O::F dt, typename O::F x0, typename O::F y0, typename O::F z0,
                                      typename O::F dx, typename O::F dy, typename O::F dz) {
  using F = typename O::F;
  constexpr float kRounding = 1.0f / (1 << 20);
  constexpr float kMostSteps = 32.0f;  // the additions a leap may take, per step
  // The share of the reach a leap may take: the rest is a margin for the
  // rounding of the sample positions and values.
  constexpr float kShare = 0.75f;
  const F ax = O::abs(dx), ay = O::abs(dy), az = O::abs(dz);
  const auto slope = [&](int field) {
    const float(&g)[3] = p.max_difference[field];
    return O::mul_add(ax, O::set(g[0]), O::mul_add(ay, O::set(g[1]), az * O::set(g[2])));
  };
  const auto value = [&](int field) {
    const F f = O::load(b.value(field) + i);
    return O::select(leaps, f, O::set(0.0f));  // a fresh lane's NaN is not read
  };
  // Each constraint as a gap and the rate at which it can close; the volume
  // first: where it absorbs (most of a volume's active cells) no lane leaps.
  constexpr int kMostConstraints = 1 + ::vismo::detail::kMaxIsosurfaces + ::vismo::detail::kMaxTranslucentSlices;
  F gap[kMostConstraints], rate[kMostConstraints];
  int constraints = 0;
  // The reach one step more than t_next needs: lanes short of it on any
  // constraint take the fixed step, found with no division.
  const F needed = O::set(1.0f / kShare) * ((t_next - t0) + dt);
  typename O::M can = leaps;
  const auto add = [&](F g, F r) {
    gap[constraints] = g;
    rate[constraints++] = r;
    can = O::mask_and(can, O::gt(g, r * needed));
  };
  // Lanes where the volume absorbs leap at most p.volume_leap_steps (none
  // without it), on the other constraints alone.
  F most_steps = O::set(kMostSteps);
  if (p.has_volume) {
    const F f = value(p.volume_field), lo = O::set(p.volume_lo), hi = O::set(p.volume_hi);
    const F g = O::max(lo - f, f - hi) - O::set(kRounding) * (O::abs(f) + O::max(O::abs(lo), O::abs(hi)));
    const F r = slope(p.volume_field);
    const typename O::M clear = O::gt(g, r * needed);
    if (p.volume_leap_steps > 0.0f) {
      most_steps = O::select(clear, most_steps, O::set(p.volume_leap_steps));
      gap[constraints] = O::select(clear, g, O::set(::std::numeric_limits<float>::infinity()));
      rate[constraints++] = r;
    } else {
      add(g, r);
    }
    if (O::count_true(can) == 0) return O::set(0.0f);
  }
  // An isosurface's gap excludes its near-miss margin: the samples that a
  // near-miss check reads are not leapt over.
  for (int k = 0; k < p.iso.count; ++k) {
    const F f = value(p.iso_field[k]), level = O::set(p.iso.level[k]);
    add(O::abs(f - level) - O::set(p.near_margin[k]) - O::set(kRounding) * (O::abs(f) + O::abs(level)),
        slope(p.iso_field[k]));
  }
  for (int s = 0; s < p.slice_count; ++s) {
    const ::vismo::detail::SliceParams& slice = p.slice[s];
    const F distance = O::abs(plane_distance<O>(slice, x0, y0, z0));
    add(distance - O::set(kRounding) * (distance + O::abs(O::set(slice.offset))),
        O::abs(O::mul_add(O::set(slice.normal[0]), dx,
                          O::mul_add(O::set(slice.normal[1]), dy, O::set(slice.normal[2]) * dz))));
  }
  if (O::count_true(can) == 0) return O::set(0.0f);
  // Past the longest leap's reach, reach makes no difference.
  const F limit = O::set(1.0f / kShare) * ((t_next - t0) + O::set(kMostSteps) * dt);
  F reach = limit;
  for (int c = 0; c < constraints; ++c) reach = O::min(reach, reach_of<O>(gap[c], rate[c], limit));
  // Whole steps past t_next that stay within kShare of the reach. (Lanes
  // outside `can`, padding among them, may hold dt = 0: not divided by.)
  const F room = (O::set(kShare) * reach - (t_next - t0)) / O::select(can, dt, O::set(1.0f));
  return O::select(O::mask_and(can, O::gt(room, O::set(1.0f))), O::floor(O::min(room, most_steps)),
                   O::set(0.0f));
}

/// t_next past whole `steps` of dt (leap_steps), for a lane marching its
/// own frame: reached by the float additions fixed stepping makes.
template <class O>
VISMO_INLINE typename O::F add_whole_steps(typename O::F t_next, typename O::F dt, typename O::F steps) {
  typename O::F t = t_next;
  for (typename O::F taken = O::set(0.0f);; taken = taken + O::set(1.0f)) {
    const typename O::M more = O::lt(taken, steps);
    if (O::count_true(more) == 0) break;
    t = O::select(more, t + dt, t);
  }
  return t;
}

/// Advances every lane one step (a fresh lane samples where it stands),
/// samples every field, integrates the volume over the step for lanes with
/// nothing else to do, and lists in b.event_lane the lanes that cross an
/// isosurface or slice or turn away from an isosurface within its
/// near-miss margin: those the resolve integrates in ray order. Lanes that
/// only reach their run's end or turn opaque keep the step's integration
/// (the resolve would integrate the same segment from the same two
/// samples) and are listed in b.run_end_lane, for the resolve to finish or
/// restart on their next run. Returns how many lanes the two lists hold.
///
/// With kLattice (SceneParams::lattice, global_frame.hpp) the lane's
/// samples are its lattice points (SceneBatch::lattice_t), k counted from
/// its entry into the global domain, the last one at or after the run's end
/// (not clamped to it), clamped only to t_stop; adaptive leaps add whole
/// steps to k. Each segment [t_k-1, t_k] is integrated whole, from the same
/// two samples, by the one block whose half-open region holds the high
/// corner of the segment's bounding box (b.owned; every block computes that
/// point alike), so that every segment of the ray is integrated once
/// however the blocks cut it. The owner's segments lie below its region's
/// high faces and at most a step below its low ones: at a step of at most a
/// voxel, one low ghost layer and the gap node hold what they sample.
template <class O, bool kLattice, class I, class T, std::size_t N>
VISMO_INLINE std::size_t scene_step(const ::vismo::detail::SceneGrids<T>& grids, const ::vismo::detail::SceneParams& p,
                                    ::vismo::detail::SceneBatch<N>& b) noexcept {
  using F = typename O::F;
  using M = typename O::M;
  const std::size_t n = b.size;
  std::size_t events = 0, run_ends = 0;
  const ::vismo::detail::GridAccess<T>& own = grids.field[p.volume_field];
  // The axes along which the block's region ends somewhere (along the
  // others every segment is the block's: no test).
  int bounded[3], bounded_count = 0;
  if (kLattice)
    for (int a = 0; a < 3; ++a)
      if (own.own_lo[a] > -::std::numeric_limits<float>::infinity() ||
          own.own_hi[a] < ::std::numeric_limits<float>::infinity())
        bounded[bounded_count++] = a;
  for (std::size_t i = 0; i < n; i += O::kLanes) {
    const F f_old = O::load(b.f + i);
    // A fresh lane's f is NaN. Ordered comparisons are false for NaN on
    // every backend (x86's "not equal" is not), so `sampled` is the test.
    const M sampled = O::ge(f_old, f_old);
    const F t_end = O::load(b.t_end + i);
    const F dt = O::load(b.dt + i);
    const F ox = O::load(b.ox + i), oy = O::load(b.oy + i), oz = O::load(b.oz + i);
    const F dx = O::load(b.dx + i), dy = O::load(b.dy + i), dz = O::load(b.dz + i);
    F t0 = O::load(b.t + i), t1;
    M owned = O::first_n(n - i);
    if constexpr (kLattice) {
      const F c = O::load(b.lattice_c + i), stop = O::load(b.t_stop + i), zero = O::set(0.0f);
      const auto at = [&](F k) { return O::min(O::max(O::mul_add(k, dt, c), zero), stop); };
      F k = O::load(b.step_index + i) + O::set(1.0f);
      if (p.adaptive) {
        const M leaps = O::mask_and(sampled, O::first_n(n - i));
        k = k + leap_steps<O>(p, b, i, leaps, t0, at(k), dt, O::mul_add(t0, dx, ox), O::mul_add(t0, dy, oy),
                              O::mul_add(t0, dz, oz), dx, dy, dz);
      }
      O::store(k, b.step_index + i);
      t1 = at(k);
      t0 = O::select(sampled, t0, t1);
    } else {
      const F step = O::load(b.next_dt + i);
      F t_next = t0 + step;
      if (p.adaptive) {
        const M leaps = O::mask_and(sampled, O::first_n(n - i));
        t_next = add_whole_steps<O>(t_next, dt,
                                    leap_steps<O>(p, b, i, leaps, t0, t_next, dt, O::mul_add(t0, dx, ox),
                                                  O::mul_add(t0, dy, oy), O::mul_add(t0, dz, oz), dx, dy, dz));
      }
      t1 = O::select(sampled, O::min(t_next, t_end), t0);
      O::store(O::select(sampled, dt, step), b.next_dt + i);
    }
    const F x = O::mul_add(t1, dx, ox), y = O::mul_add(t1, dy, oy), z = O::mul_add(t1, dz, oz);
    if constexpr (kLattice) {
      // The segment's owner: the block whose region holds the high corner
      // of its bounding box (per axis the larger of its ends' coordinates).
      const F o[3] = {ox, oy, oz}, d[3] = {dx, dy, dz}, end[3] = {x, y, z};
      for (int j = 0; j < bounded_count; ++j) {
        const int a = bounded[j];
        const F corner = O::max(O::mul_add(t0, d[a], o[a]), end[a]);
        owned = O::mask_and(owned, O::mask_and(O::ge(corner, O::set(own.own_lo[a])), O::lt(corner, O::set(own.own_hi[a]))));
      }
      O::store(O::select(owned, O::set(1.0f), O::set(0.0f)), b.owned + i);
    }
    F now[::vismo::detail::kMaxSceneFields], before[::vismo::detail::kMaxSceneFields];
    for (int k = 0; k < p.field_count; ++k) {
      now[k] = trilinear<O>(grids.field[k], x, y, z);
      before[k] = O::load(b.value(k) + i);
      O::store(before[k], b.value_prev(k) + i);
      O::store(now[k], b.value(k) + i);
    }
    M flagged = O::mask_false();  // events within the segment
    for (int k = 0; k < p.iso.count; ++k) {
      const F f0 = before[p.iso_field[k]], f1 = now[p.iso_field[k]], level = O::set(p.iso.level[k]);
      flagged = O::mask_or(flagged, crosses<O>(f0, f1, level));
      if (p.near_margin[k] > 0.0f) flagged = O::mask_or(flagged, turns_away<O>(f0, f1, level, O::set(p.near_margin[k])));
    }
    if (p.slice_count > 0) {
      const F x0 = O::mul_add(t0, dx, ox), y0 = O::mul_add(t0, dy, oy), z0 = O::mul_add(t0, dz, oz);
      for (int s = 0; s < p.slice_count; ++s)
        flagged = O::mask_or(flagged, crosses<O>(plane_distance<O>(p.slice[s], x0, y0, z0),
                                                 plane_distance<O>(p.slice[s], x, y, z), O::set(0.0f)));
    }
    // (Another block's segment of a lattice march is not this block's to
    // integrate, nor are its events this block's to resolve.)
    flagged = O::mask_and(flagged, owned);
    M ends = O::ge(t1, t_end);
    if (p.has_volume) {
      // A fresh lane's segment has no length; its value is its own (not
      // the NaN it starts with) so that no NaN enters the integration.
      VolumePoint<O> a = load_point<O, I>(p, b, i, false);
      const VolumePoint<O> c = volume_point<O, I>(grids.field[p.volume_field], p, now[p.volume_field], x, y, z);
      a.value = O::select(sampled, before[p.volume_field], c.value);  // (the batch holds `now` already)
      // Over the sample at t_prev, which no one reads any more: after the
      // loop the buffers swap roles (SceneBatch::swap_volume_samples), and
      // `a`, left where it is, becomes the sample at t_prev.
      store_point<O, I>(p, c, b, i, true);
      const F red = O::load(b.r + i), green = O::load(b.g + i), blue = O::load(b.b + i), alpha = O::load(b.a + i);
      F nr = red, ng = green, nb = blue, na = alpha;
      absorb_segment<O, I>(p, a, c, t1 - t0, nr, ng, nb, na);
      ends = O::mask_or(ends, O::mask_and(owned, O::ge(na, O::set(p.iso.opaque_threshold))));
      const M keep = kLattice ? O::mask_or(flagged, O::mask_not(owned)) : flagged;
      // The depth of a pixel the volume shows first is where it starts to
      // absorb (so that layers composited across ranks keep the nearest).
      const F depth = O::load(b.depth + i);
      const typename O::M first = O::mask_and(O::ge(depth, O::set(::std::numeric_limits<float>::infinity())),
                                              O::gt(na, alpha));
      O::store(O::select(keep, depth, O::select(first, O::load(b.t_base + i) + t0, depth)), b.depth + i);
      O::store(O::select(keep, red, nr), b.r + i);
      O::store(O::select(keep, green, ng), b.g + i);
      O::store(O::select(keep, blue, nb), b.b + i);
      O::store(O::select(keep, alpha, na), b.a + i);
    }
    const M live = O::first_n(n - i);
    flagged = O::mask_and(flagged, live);
    ends = O::mask_and(O::mask_and(ends, O::mask_not(flagged)), live);
    O::store(t0, b.t_prev + i);
    O::store(t1, b.t + i);
    events += O::store_lane_indices(flagged, static_cast<std::int32_t>(i), b.event_lane + events);
    run_ends += O::store_lane_indices(ends, static_cast<std::int32_t>(i), b.run_end_lane + run_ends);
  }
  if (p.has_volume) b.swap_volume_samples();
  b.event_count = events;
  b.run_end_count = run_ends;
  return events + run_ends;
}

/// absorb_segment for one lane from t_from on, recording the depth as the
/// vector step does.
template <std::size_t N>
inline void absorb_lane(const ::vismo::detail::SceneParams& p, ::vismo::detail::SceneBatch<N>& b, std::size_t i,
                        float t_from, const VolumePoint<::vismo::detail::ScalarLaneOps>& a,
                        const VolumePoint<::vismo::detail::ScalarLaneOps>& c, float length) {
  const float before = b.a[i];
  absorb_segment<::vismo::detail::ScalarLaneOps>(p, a, c, length, b.r[i], b.g[i], b.b[i], b.a[i]);
  if (b.depth[i] == ::std::numeric_limits<float>::infinity() && b.a[i] > before) b.depth[i] = b.t_base[i] + t_from;
}

/// Blends translucent slice s, crossed at t, into lane i: the colormap of
/// its field there, with the slice's opacity (unlit).
template <class T, std::size_t N>
inline void blend_slice(const ::vismo::detail::SceneGrids<T>& grids, const ::vismo::detail::SliceParams& s,
                        ::vismo::detail::SceneBatch<N>& b, std::size_t i, float t, ::vismo::detail::MarchCounters& counters) {
  using S = ::vismo::detail::ScalarLaneOps;
  const float value = sample_lane(grids.field[s.field], b, i, t);
  ++counters.samples;
  float red, green, blue;
  table_lookup<S>(s.colors, value, red, green, blue, nullptr);
  const float weight = (1.0f - b.a[i]) * s.opacity;
  b.r[i] += weight * red;
  b.g[i] += weight * green;
  b.b[i] += weight * blue;
  b.a[i] += weight;
  if (b.depth[i] == ::std::numeric_limits<float>::infinity()) b.depth[i] = b.t_base[i] + t;
  ++counters.hits;
}

/// After lane i's step: finishes it when opaque or past its last run
/// (writing it under its pixel), or restarts it on its next active run.
/// Returns true if it finished.
template <std::size_t N>
inline bool finish_or_next_run(const ::vismo::detail::ActiveGrid& active, float opaque_threshold, ::vismo::detail::SceneBatch<N>& b,
                               std::size_t i, const ::vismo::detail::PixelSink& sink) {
  bool done = b.a[i] >= opaque_threshold;
  if (!done && b.t[i] >= b.t_end[i]) {
    float run_start = 0.0f, run_end = 0.0f;
    done = !lane_next_run(active, b, i, run_start, run_end);
    if (!done) {
      b.t_end[i] = run_end;
      b.restart(i, run_start);
    }
  }
  if (done) {
    write_lane(b, i, sink);
    b.state[i] = ::vismo::detail::kLaneFinished;
  }
  return done;
}

/// The lanes of b.run_end_lane (scene_step: the step's integration
/// stands): each finished when opaque or past its last run, else restarted
/// on its next run. Where at least kBatchedAt of them search for their
/// next run, the searches go through find_active_runs together (SIMD where
/// the backend has it; their work added to counters.walk); fewer go one
/// lane at a time, since a vector search for a few lanes costs more than
/// their scalar walks. (At the automatic step a step's resolve holds about
/// 9.5 searches, at step 1 two: docs/performance.md.) Returns how many
/// lanes finished.
template <std::size_t N>
inline std::size_t finish_or_restart_run_ends(const ::vismo::detail::ActiveGrid& active, float opaque_threshold,
                                              ::vismo::detail::SceneBatch<N>& b, const ::vismo::detail::PixelSink& sink,
                                              ::vismo::detail::MarchCounters& counters) {
  const auto searches = [&](std::size_t i) { return searches_next_run(b, i, opaque_threshold); };
  std::size_t searching = 0;
  for (std::size_t e = 0; e < b.run_end_count; ++e) {
    const std::size_t i = static_cast<std::size_t>(b.run_end_lane[e]);
    searching += b.state[i] == ::vismo::detail::kLaneLive && searches(i) ? 1 : 0;
  }
  constexpr std::size_t kBatchedAt = 8;
  std::size_t finished = 0;
  RunSearches batched(
      active, b,
      [&](std::size_t i, float run_start, float run_end) {
        b.t_end[i] = run_end;
        b.restart(i, run_start);
      },
      [&](std::size_t i) {
        finish_lane(b, i, sink);
        ++finished;
      });
  for (std::size_t e = 0; e < b.run_end_count; ++e) {
    const std::size_t i = static_cast<std::size_t>(b.run_end_lane[e]);
    if (b.state[i] != ::vismo::detail::kLaneLive) continue;
    if (searching >= kBatchedAt && searches(i))
      batched.add(i);
    else
      finished += finish_or_next_run(active, opaque_threshold, b, i, sink) ? 1 : 0;
  }
  batched.run();
  counters.walk.add(batched.walk());
  return finished;
}

/// A mixed step's events: isosurface crossings, slice crossings and the
/// corrected surfaces that grazing rays meet, kept in ray order by where
/// they split the step's volume segment.
struct SceneEvents {
  /// Ids: isosurface k's crossing is k, slice s's kMaxIsosurfaces + s, and
  /// graze point j's kGraze + j (graze_t[j] on isosurface graze_k[j]).
  static constexpr int kGraze = ::vismo::detail::kMaxIsosurfaces + ::vismo::detail::kMaxTranslucentSlices;
  static constexpr int kMax = kGraze + 2 * ::vismo::detail::kMaxIsosurfaces;
  float t[kMax];
  int id[kMax];
  int count = 0;
  float graze_t[2 * ::vismo::detail::kMaxIsosurfaces];
  int graze_k[2 * ::vismo::detail::kMaxIsosurfaces];
  int grazes = 0;

  /// A graze point of isosurface k at t_hit, which the search may find a
  /// step or two outside [t0, t1]: the volume is split at the nearest end.
  void add_graze(float t_hit, int k, float t0, float t1) {
    graze_t[grazes] = t_hit;
    graze_k[grazes] = k;
    insert_in_ray_order(t, id, count, ::std::fmin(::std::fmax(t_hit, t0), t1), kGraze + grazes++);
  }
};

/// The isosurface crossings of a step's flagged lanes, refined and given
/// their normals, shades and quadratic corrections O::kLanes at a time
/// (hit_resolution.hpp: the isosurface kernel's arithmetic) before each
/// lane resolves its events in ray order: lane by lane, a crossing's
/// refinement samples and its normal's 32 node reads were most of the
/// resolve of a scene whose rays cross translucent surfaces.
template <std::size_t N>
struct SceneCrossings {
  static constexpr std::size_t kPadded = ::vismo::detail::RayBatch<N>::kPadded;
  HitList<N> hits;  ///< one isosurface's crossings at a time
  /// Per isosurface and lane, the crossing of its step (where the lane's
  /// samples cross the level): t, unit normal, shade and correction.
  alignas(64) float t[::vismo::detail::kMaxIsosurfaces][kPadded];
  alignas(64) float normal[::vismo::detail::kMaxIsosurfaces][3][kPadded];
  alignas(64) float shade[::vismo::detail::kMaxIsosurfaces][kPadded];
  alignas(64) float correction[::vismo::detail::kMaxIsosurfaces][kPadded];
};

/// SceneCrossings of the step's live flagged lanes, every isosurface in turn.
template <class O, class T, std::size_t N>
inline void resolve_scene_crossings(const ::vismo::detail::SceneGrids<T>& grids, const ::vismo::detail::SceneParams& p,
                                    const ::vismo::detail::SceneBatch<N>& b, SceneCrossings<N>& c,
                                    ::vismo::detail::MarchCounters& counters) {
  using S = ::vismo::detail::ScalarLaneOps;
  const ::vismo::detail::IsoParams& iso = p.iso;
  const std::size_t per_hit = iso.normals == 2 ? 0 : (iso.normals == 1 ? 3 : 6);
  for (int k = 0; k < iso.count; ++k) {
    const int field = p.iso_field[k];
    const float level = iso.level[k];
    HitList<N>& hits = c.hits;
    hits.count = 0;
    for (std::size_t e = 0; e < b.event_count; ++e) {
      const std::size_t i = static_cast<std::size_t>(b.event_lane[e]);
      if (b.state[i] != ::vismo::detail::kLaneLive) continue;
      const float f0 = b.value_prev(field)[i], f1 = b.value(field)[i];
      if (crosses<S>(f0, f1, level)) hits.add(b, i, k, level, f0, f1);
    }
    if (hits.count == 0) continue;
    const ::vismo::detail::GridAccess<T>& g = grids.field[field];
    const std::size_t padded = refine_hit_list<O>(g, iso, hits, counters);
    for (std::size_t h = 0; h < padded; h += O::kLanes) {
      const FinishedHits<O> f = finish_hits<O>(g, iso, hits, h);
      alignas(64) float out[6][O::kLanes];
      O::store(f.t, out[0]);
      for (int a = 0; a < 3; ++a) O::store(f.n[a], out[1 + a]);
      O::store(f.shade, out[4]);
      O::store(f.correction, out[5]);
      const std::size_t real = hits.count - h < O::kLanes ? hits.count - h : O::kLanes;
      for (std::size_t l = 0; l < real; ++l) {
        const std::size_t i = static_cast<std::size_t>(hits.lane[h + l]);
        c.t[k][i] = out[0][l];
        for (int a = 0; a < 3; ++a) c.normal[k][a][i] = out[1 + a][l];
        c.shade[k][i] = out[4][l];
        c.correction[k][i] = out[5][l];
      }
      counters.samples += per_hit * real;
    }
  }
}

/// Accumulates lane i's crossing of isosurface k (SceneCrossings) into the
/// lane, as shade_hit would: unless it is another block's (a lattice march).
template <class T, std::size_t N>
inline void shade_crossing(const ::vismo::detail::GridAccess<T>& g, const ::vismo::detail::IsoParams& iso,
                           ::vismo::detail::SceneBatch<N>& b, std::size_t i, int k, const SceneCrossings<N>& c,
                           ::vismo::detail::MarchCounters& counters) {
  const float t = c.t[k][i];
  if (!owns_lane_point(g, b, i, t)) return;
  const ::vismo::Vec3f normal{c.normal[k][0][i], c.normal[k][1][i], c.normal[k][2][i]};
  accumulate_hit(g, iso, b, i, t, k, normal, c.shade[k][i], c.correction[k][i], counters.samples);
  ++counters.hits;
}

/// Lists lane i's isosurface events of its step [t0, t1]: each crossing
/// (refined in `crossings`), and where the samples turn away from a level within its
/// near-miss margin (p.near_margin), the isosurface step's search for the
/// corrected interpolant's dip across it (find_graze), which gives a
/// grazing ray's entry and exit: a step of a voxel or more otherwise misses
/// both crossings of a ray that enters and leaves a translucent surface
/// within it.
template <class T, std::size_t N>
inline void list_isosurface_events(const ::vismo::detail::SceneGrids<T>& grids, const ::vismo::detail::SceneParams& p,
                                   ::vismo::detail::SceneBatch<N>& b, std::size_t i, const SceneCrossings<N>& crossings,
                                   SceneEvents& events, ::vismo::detail::MarchCounters& counters) {
  using S = ::vismo::detail::ScalarLaneOps;
  const float t0 = b.t_prev[i], t1 = b.t[i];
  for (int k = 0; k < p.iso.count; ++k) {
    const int field = p.iso_field[k];
    const float f0 = b.value_prev(field)[i], f1 = b.value(field)[i], level = p.iso.level[k];
    if (crosses<S>(f0, f1, level)) {
      const float t = crossings.t[k][i];
      insert_in_ray_order(events.t, events.id, events.count, t, k);
      // A dip the samples cross is not also a graze (a fine step's samples
      // cross where the corrected surface bulges past the trilinear one).
      if (p.near_margin[k] > 0.0f) b.grazed_to[i] = ::std::fmax(b.grazed_to[i], t);
      continue;
    }
    Graze graze;
    if (!(p.near_margin[k] > 0.0f) || !(b.a[i] < p.iso.opaque_threshold) ||
        !turns_away<S>(f0, f1, level, p.near_margin[k]) ||
        !find_graze(grids.field[field], level, p.near_margin[k], b, i, t0, f0, t1, p.iso.opacity[k] < 1.0f, graze,
                    counters))
      continue;
    // A ray rising away from the level within the margin turns away from it
    // at every step until it leaves the margin (at a fine step, many; in
    // flat stretches float rounding makes several turns): each finds the
    // same dip, taken once, up to its exit (or, without one, the window's
    // end, which the search reached: graze.end).
    if (!(graze.entry > b.grazed_to[i])) continue;
    b.grazed_to[i] = graze.exit >= 0.0f ? graze.exit : graze.end;
    events.add_graze(graze.entry, k, t0, t1);
    if (graze.exit >= 0.0f) events.add_graze(graze.exit, k, t0, t1);
  }
}

/// Lists lane i's translucent slice crossings of its step.
template <std::size_t N>
inline void list_slice_events(const ::vismo::detail::SceneParams& p, const ::vismo::detail::SceneBatch<N>& b, std::size_t i,
                              SceneEvents& events) {
  using S = ::vismo::detail::ScalarLaneOps;
  const float t0 = b.t_prev[i], t1 = b.t[i];
  const float x0 = S::mul_add(t0, b.dx[i], b.ox[i]), y0 = S::mul_add(t0, b.dy[i], b.oy[i]),
              z0 = S::mul_add(t0, b.dz[i], b.oz[i]);
  const float x1 = S::mul_add(t1, b.dx[i], b.ox[i]), y1 = S::mul_add(t1, b.dy[i], b.oy[i]),
              z1 = S::mul_add(t1, b.dz[i], b.oz[i]);
  for (int s = 0; s < p.slice_count; ++s) {
    const float d0 = plane_distance<S>(p.slice[s], x0, y0, z0), d1 = plane_distance<S>(p.slice[s], x1, y1, z1);
    if (!crosses<S>(d0, d1, 0.0f)) continue;
    const float t = ::std::fmin(::std::fmax(t0 + (t1 - t0) * (d0 / (d0 - d1)), t0), t1);
    insert_in_ray_order(events.t, events.id, events.count, t, ::vismo::detail::kMaxIsosurfaces + s);
  }
}

/// The flagged lanes of a step, one at a time: the step's isosurface and
/// slice events in ray order, the volume integrated from event to event
/// (each sub-segment sampled at its ends), then finish or next run; then
/// the lanes that only reached their run's end or turned opaque, whose
/// integration the step did: finish or next run. Returns how many lanes
/// finished.
template <class O, class T, std::size_t N>
inline std::size_t resolve_scene_events(const ::vismo::detail::SceneGrids<T>& grids, const ::vismo::detail::ActiveGrid& active,
                                        const ::vismo::detail::SceneParams& p, ::vismo::detail::SceneBatch<N>& b,
                                        SceneCrossings<N>& crossings, const ::vismo::detail::PixelSink& sink,
                                        ::vismo::detail::MarchCounters& counters) noexcept {
  using S = ::vismo::detail::ScalarLaneOps;
  const float threshold = p.iso.opaque_threshold;
  std::size_t finished = 0;
  resolve_scene_crossings<O>(grids, p, b, crossings, counters);
  for (std::size_t e = 0; e < b.event_count; ++e) {
    const std::size_t i = static_cast<std::size_t>(b.event_lane[e]);
    if (b.state[i] != ::vismo::detail::kLaneLive) continue;
    const float t0 = b.t_prev[i], t1 = b.t[i];
    SceneEvents events;
    list_isosurface_events(grids, p, b, i, crossings, events, counters);
    if (p.slice_count > 0) list_slice_events(p, b, i, events);
    float at = t0;
    VolumePoint<S> from{};
    if (p.has_volume) {
      from = load_point<S>(p, b, i, true);
      if (!(from.value == from.value)) from.value = b.value(p.volume_field)[i];  // a fresh lane's NaN
    }
    for (int h = 0; h < events.count && b.a[i] < threshold; ++h) {
      const float t = events.t[h];
      if (p.has_volume) {
        const float x = S::mul_add(t, b.dx[i], b.ox[i]), y = S::mul_add(t, b.dy[i], b.oy[i]),
                    z = S::mul_add(t, b.dz[i], b.oz[i]);
        const ::vismo::detail::GridAccess<T>& g = grids.field[p.volume_field];
        const VolumePoint<S> to = volume_point<S>(g, p, trilinear<S>(g, x, y, z), x, y, z);
        counters.samples += p.shading ? 7 : 1;
        absorb_lane(p, b, i, at, from, to, t - at);
        from = to;
        at = t;
        if (b.a[i] >= threshold) break;
      }
      const int id = events.id[h];
      if (id >= SceneEvents::kGraze) {
        const int j = id - SceneEvents::kGraze, k = events.graze_k[j];
        shade_hit<O>(grids.field[p.iso_field[k]], p.iso, b, i, events.graze_t[j], k, counters,
                     /*on_corrected_surface=*/true);
      } else if (id < ::vismo::detail::kMaxIsosurfaces) {
        shade_crossing(grids.field[p.iso_field[id]], p.iso, b, i, id, crossings, counters);
      } else {
        blend_slice(grids, p.slice[id - ::vismo::detail::kMaxIsosurfaces], b, i, t, counters);
      }
    }
    if (p.has_volume && b.a[i] < threshold)
      absorb_lane(p, b, i, at, from, load_point<S>(p, b, i, false), t1 - at);
    finished += finish_or_next_run(active, threshold, b, i, sink) ? 1 : 0;
  }
  return finished + finish_or_restart_run_ends(active, threshold, b, sink, counters);
}

/// The mixed scene's step for march_block: every lane one step of the
/// volume, slices and isosurfaces (scene_step) and its events resolved in
/// ray order (resolve_scene_events).
template <class O, class T, std::size_t N>
class SceneSteps {
 public:
  SceneSteps(const ::vismo::detail::SceneGrids<T>& grids, const ::vismo::detail::ActiveGrid& active, const ::vismo::detail::SceneParams& p,
             const ::vismo::detail::PixelSink& sink)
      : grids_(grids),
        active_(active),
        p_(p),
        sink_(sink),
        samples_per_step_(static_cast<std::uint64_t>(p.field_count) + (p.has_volume && p.shading ? 6u : 0u)),
        unshaded_trapezoid_(!p.preintegrated && !p.shading) {}

  /// The new lanes' first samples sit on the jittered lattice when asked.
  void start(::vismo::detail::SceneBatch<N>& b) const {
    b.jitter = p_.jitter;
    b.preintegrated = p_.preintegrated;
    b.near_misses = false;
    for (int k = 0; k < p_.iso.count; ++k) b.near_misses = b.near_misses || p_.near_margin[k] > 0.0f;
    b.lattice = p_.lattice;
    b.field_count = p_.field_count;
  }
  std::uint64_t samples_per_lane_step() const { return samples_per_step_; }

  std::size_t step(::vismo::detail::SceneBatch<N>& b, ::vismo::detail::MarchCounters& counters) noexcept {
    std::size_t events;
    if constexpr (kOwnUnshadedStep)
      events = unshaded_trapezoid_ ? step_lanes<UnshadedTrapezoid>(b) : step_lanes<AnyIntegration>(b);
    else
      events = step_lanes<AnyIntegration>(b);
    return events > 0 ? resolve_scene_events<O>(grids_, active_, p_, b, *crossings_, sink_, counters) : 0;
  }

 private:
  // The unshaded trapezoidal rule's own step in the default batch storage
  // only (every batch size up to the default's): each step is another
  // instantiation per field type, lattice and SIMD target, much of the
  // backends' compile time, and the larger sizes, which give the same
  // images, are there to be measured against it.
  static constexpr bool kOwnUnshadedStep = N == static_cast<std::size_t>(::vismo::detail::kDefaultBatchSize);

  template <class I>
  std::size_t step_lanes(::vismo::detail::SceneBatch<N>& b) const noexcept {
    return p_.lattice ? scene_step<O, true, I>(grids_, p_, b) : scene_step<O, false, I>(grids_, p_, b);
  }

  const ::vismo::detail::SceneGrids<T>& grids_;
  const ::vismo::detail::ActiveGrid& active_;
  const ::vismo::detail::SceneParams& p_;
  const ::vismo::detail::PixelSink& sink_;
  const std::uint64_t samples_per_step_;
  const bool unshaded_trapezoid_;  ///< the step's integration fixed at compile time (UnshadedTrapezoid)
  /// The resolve's batched crossings, for every step (on the heap: with
  /// the larger batch sizes, too large for the caller's stack).
  ::std::unique_ptr<SceneCrossings<N>> crossings_{new SceneCrossings<N>};
};

VISMO_KERNEL_END

#endif  // per-target include guard
