// The batched traversal of the active macro cells (next_active_runs) over
// Highway vectors, one target per CPU family and dispatched at run time.
// Each lane walks next_active_run's state machine (search, leap, run)
// under masks until every lane of its vector is done; every face time is
// the reference's expression in the same order, without fused
// multiply-adds, so the two agree bit for bit and the image does not
// depend on which one ran.
#include <cstddef>
#include <cstdint>
#include <limits>

#include "backends/highway/backend_highway.hpp"
#include "vismo/detail/active_run_search.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "backends/highway/active_runs.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using MF = hn::Mask<DF>;

// std::min and std::max as the reference takes them (the first argument on
// ties), where hn::Min and hn::Max may return either of +0 and -0.
HWY_INLINE VF first_min(VF a, VF b) { return hn::IfThenElse(hn::Lt(b, a), b, a); }
HWY_INLINE VF first_max(VF a, VF b) { return hn::IfThenElse(hn::Lt(a, b), b, a); }

// One axis of the walk for a vector of rays (next_active_run's Axis).
struct AxisLanes {
  VF o, d, inv_d, face_step, face, next;
  VI step, cell, last, stride;
  MF moving;   // step != 0
  VI forward;  // 1 where step > 0, else 0
};

HWY_INLINE AxisLanes make_axis(VF o, VF d, int cells, std::int32_t stride, float B) {
  const DF df;
  const DI di;
  const MF up = hn::Gt(d, hn::Zero(df)), down = hn::Lt(d, hn::Zero(df));
  AxisLanes a{};
  a.o = o;
  a.d = d;
  a.moving = hn::Or(up, down);
  a.forward = hn::IfThenElseZero(hn::RebindMask(di, up), hn::Set(di, 1));
  a.step = hn::IfThenElse(hn::RebindMask(di, down), hn::Set(di, -1), a.forward);
  // away_from_zero's reciprocal, and no division by 0 for axes not moving.
  const VF tiny = hn::Set(df, 1e-30f);
  const VF away = hn::IfThenElse(hn::Lt(hn::Abs(d), tiny), hn::CopySign(tiny, d), d);
  a.inv_d = hn::IfThenElseZero(a.moving, hn::Div(hn::Set(df, 1.0f), hn::IfThenElse(a.moving, away, hn::Set(df, 1.0f))));
  a.face_step = hn::Mul(hn::ConvertTo(df, a.step), hn::Set(df, B));
  a.last = hn::Set(di, cells - 1);
  a.stride = hn::Set(di, stride);
  a.cell = hn::Zero(di);
  a.face = hn::Zero(df);
  a.next = hn::Set(df, std::numeric_limits<float>::infinity());
  return a;
}

// The cell of the lanes in `m` at t (next_active_run's locate_on); returns
// its offset along the axis, cell * stride (for every lane).
HWY_INLINE VI locate_on(AxisLanes& a, VF t, MF m, float B, float inv_B) {
  const DF df;
  const DI di;
  const VF p = hn::Add(a.o, hn::Mul(t, a.d));
  // Clamped to [-1, 1e9] as floats first: converting a float beyond int32
  // raises FE_INVALID.
  const VF scaled = first_max(first_min(hn::Mul(p, hn::Set(df, inv_B)), hn::Set(df, 1e9f)), hn::Set(df, -1.0f));
  const VI cell = hn::Min(hn::Max(hn::ConvertTo(di, scaled), hn::Zero(di)), a.last);
  const VF face = hn::Mul(hn::ConvertTo(df, hn::Add(cell, a.forward)), hn::Set(df, B));
  const VF next = hn::IfThenElse(a.moving, hn::Mul(hn::Sub(face, a.o), a.inv_d),
                                 hn::Set(df, std::numeric_limits<float>::infinity()));
  a.cell = hn::IfThenElse(hn::RebindMask(di, m), cell, a.cell);
  a.face = hn::IfThenElse(m, face, a.face);
  a.next = hn::IfThenElse(m, next, a.next);
  return hn::Mul(a.cell, a.stride);
}

// Moves the lanes in `m` across their face along a: returns those that
// leave the grid (next_active_run's cross).
HWY_INLINE MF cross(AxisLanes& a, MF m, VI& offset) {
  const DI di;
  const hn::Mask<DI> mi = hn::RebindMask(di, m);
  a.cell = hn::IfThenElse(mi, hn::Add(a.cell, a.step), a.cell);
  const hn::Mask<DI> outside = hn::Or(hn::Lt(a.cell, hn::Zero(di)), hn::Gt(a.cell, a.last));
  offset = hn::IfThenElse(mi, hn::Add(offset, hn::Mul(a.step, a.stride)), offset);
  a.face = hn::IfThenElse(m, hn::Add(a.face, a.face_step), a.face);
  a.next = hn::IfThenElse(m, hn::Mul(hn::Sub(a.face, a.o), a.inv_d), a.next);
  return hn::And(m, hn::RebindMask(DF(), outside));
}

// When the ray leaves the cell `cells` further on along a.
HWY_INLINE VF leap_end(const AxisLanes& a, VF cells) {
  return hn::IfThenElse(a.moving,
                        hn::Mul(hn::Sub(hn::Add(a.face, hn::Mul(cells, a.face_step)), a.o), a.inv_d),
                        hn::Set(DF(), std::numeric_limits<float>::infinity()));
}

// One vector of queries on its walk: next_active_run's state per lane.
struct Walk {
  AxisLanes ax, ay, az;
  VF t, t_exit, t_start, t_end;
  VI m;
  MF done, running, found;
  MF column;  // lanes moving along the column runs' axis their way
};

struct GridConstants {
  float B, inv_B;
  const std::int32_t* skip_words;
  int run_axis, run_sign;
};

HWY_INLINE MF along_columns(const GridConstants& c, const Walk& w) {
  const AxisLanes& a = c.run_axis == 0 ? w.ax : (c.run_axis == 1 ? w.ay : w.az);
  return hn::RebindMask(DF(), hn::Eq(a.step, hn::Set(DI(), c.run_sign)));
}

HWY_INLINE void start_walk(const ActiveGrid& grid, const GridConstants& c, const RunQueries& q, std::size_t k,
                           std::size_t valid, Walk& w) {
  const DF df;
  const MF all = hn::FirstN(df, valid);
  // Padding lanes hold whatever the queue's arrays hold there: zeros
  // instead, so no arithmetic on them can raise a floating-point exception.
  const auto load = [&](const float* from) { return hn::IfThenElseZero(all, hn::LoadU(df, from + k)); };
  w.ax = make_axis(load(q.ox), load(q.dx), grid.cells[0], 1, c.B);
  w.ay = make_axis(load(q.oy), load(q.dy), grid.cells[1], grid.cells[0], c.B);
  w.az = make_axis(load(q.oz), load(q.dz), grid.cells[2], grid.cells[0] * grid.cells[1], c.B);
  w.t_exit = load(q.t_exit);
  w.t = load(q.t_from);
  w.m = hn::Add(hn::Add(locate_on(w.ax, w.t, all, c.B, c.inv_B), locate_on(w.ay, w.t, all, c.B, c.inv_B)),
                locate_on(w.az, w.t, all, c.B, c.inv_B));
  // Padding lanes and empty intervals are done before they start.
  w.done = hn::Not(hn::And(all, hn::Le(w.t, w.t_exit)));
  w.column = along_columns(c, w);
  w.running = hn::FirstN(df, 0);
  w.found = w.running;
  w.t_start = hn::Zero(df);
  w.t_end = hn::Zero(df);
}

// When the lanes leave the stretch of run - 1 cells beyond their own along
// the column axis, or `across` cells beside it (next_active_run's
// column_leap_end).
HWY_INLINE VF column_leap_end(const GridConstants& c, const Walk& w, VI run, VF across) {
  const VF along = hn::ConvertTo(DF(), hn::Sub(run, hn::Set(DI(), 1)));
  return first_min(first_min(leap_end(w.ax, c.run_axis == 0 ? along : across),
                             leap_end(w.ay, c.run_axis == 1 ? along : across)),
                   leap_end(w.az, c.run_axis == 2 ? along : across));
}

// One iteration of next_active_run's loops for every lane not done; with
// kFullLeaps, runs leap by the full distances (bits 24-31 of the words)
// and along the active cells' column runs (bits 8-15 and 16-23 of theirs).
template <bool kFullLeaps>
HWY_INLINE void step_walk(const GridConstants& c, Walk& w) {
  const DF df;
  const DI di;
  const MF live = hn::Not(w.done);
  // Lanes that left the grid keep an offset outside it: they read cell 0.
  const VI code = hn::GatherIndex(di, c.skip_words, hn::IfThenElseZero(hn::RebindMask(di, live), w.m));
  const VF t_face = first_min(first_min(w.ax.next, w.ay.next), w.az.next);
  // Only cells the ray spends positive length in count.
  const MF positive = hn::Gt(hn::Min(t_face, w.t_exit), w.t);
  // The skip distance `empty` is 0 exactly in active cells (whose words
  // hold nothing else but the full distance).
  const VI empty = hn::And(code, hn::Set(di, 0xff));
  const MF active = hn::RebindMask(df, hn::Eq(kFullLeaps ? empty : code, hn::Zero(di)));
  const MF searching = hn::AndNot(w.running, live);
  // A search meeting an active cell starts the run there, and goes on
  // walking it in the same iteration.
  const MF starts = hn::And(hn::And(searching, positive), active);
  w.t_start = hn::IfThenElse(starts, w.t, w.t_start);
  w.running = hn::Or(w.running, starts);
  // A search in a cell whose skip distance `empty` is at least 3 leaps
  // out of the cube of cells within empty - 1, all inactive; one whose
  // column run `run` is at least 3 out of the run - 1 cells after it along
  // its column; whichever is further, if beyond this cell. A run in a cell
  // whose `full` distance is at least 3 leaps out of the cube of cells
  // within full - 1, all active, and with kFullLeaps one whose active
  // column run `run` (or `wide`) is at least 3 out of that stretch of
  // active cells (run and wide mean inactive stretches in inactive cells,
  // active ones in active cells; without kFullLeaps active cells hold 0).
  const VI run = hn::And(hn::ShiftRight<8>(code), hn::Set(di, 0xff));
  const VI wide = hn::And(hn::ShiftRight<16>(code), hn::Set(di, 0xff));
  const MF cube = hn::RebindMask(df, hn::Gt(empty, hn::Set(di, 2)));
  const MF stretch = hn::And(w.column, hn::RebindMask(df, hn::Gt(run, hn::Set(di, 2))));
  const MF wide_stretch = hn::And(w.column, hn::RebindMask(df, hn::Gt(wide, hn::Set(di, 2))));
  MF leaps =
      hn::And(hn::AndNot(active, hn::And(searching, positive)), hn::Or(hn::Or(cube, stretch), wide_stretch));
  MF in_full = hn::FirstN(df, 0);
  VI full = hn::Zero(di);
  if (kFullLeaps) {
    const MF in_run = hn::And(w.running, live);
    full = hn::ShiftRight<24>(code);
    in_full = hn::And(in_run, hn::RebindMask(df, hn::Gt(full, hn::Set(di, 2))));
    leaps = hn::Or(leaps, hn::Or(in_full, hn::And(hn::And(in_run, active), hn::Or(stretch, wide_stretch))));
  }
  if (!hn::AllFalse(df, leaps)) {
    const VF never = hn::Set(df, -std::numeric_limits<float>::infinity());
    const VF reach = hn::ConvertTo(
        df, hn::Sub(kFullLeaps ? hn::IfThenElse(hn::RebindMask(di, in_full), full, empty) : empty, hn::Set(di, 1)));
    const VF t_cube = hn::IfThenElse(
        kFullLeaps ? hn::Or(cube, in_full) : cube,
        first_min(first_min(leap_end(w.ax, reach), leap_end(w.ay, reach)), leap_end(w.az, reach)), never);
    VF t_leap = t_cube;
    if (!hn::AllFalse(df, stretch)) {
      const VF t_column = hn::IfThenElse(stretch, column_leap_end(c, w, run, hn::Zero(df)), never);
      t_leap = hn::IfThenElse(hn::Lt(t_cube, t_column), t_column, t_cube);
    }
    if (!hn::AllFalse(df, wide_stretch)) {
      const VF t_columns =
          hn::IfThenElse(wide_stretch, column_leap_end(c, w, wide, hn::Set(df, 1.0f)), never);
      t_leap = hn::IfThenElse(hn::Lt(t_leap, t_columns), t_columns, t_leap);
    }
    leaps = hn::And(leaps, hn::Gt(t_leap, t_face));
    // A search leaping past the exit finds nothing; a run ends at the exit.
    const MF beyond = hn::And(leaps, hn::Ge(t_leap, w.t_exit));
    if (kFullLeaps) {
      const MF run_beyond = hn::And(beyond, w.running);
      w.t_end = hn::IfThenElse(run_beyond, w.t_exit, w.t_end);
      w.found = hn::Or(w.found, run_beyond);
    }
    w.done = hn::Or(w.done, beyond);
    const MF go = hn::AndNot(beyond, leaps);
    w.t = hn::IfThenElse(go, t_leap, w.t);
    const VI moved =
        hn::Add(hn::Add(locate_on(w.ax, w.t, go, c.B, c.inv_B), locate_on(w.ay, w.t, go, c.B, c.inv_B)),
                locate_on(w.az, w.t, go, c.B, c.inv_B));
    w.m = hn::IfThenElse(hn::RebindMask(di, go), moved, w.m);
  }
  // A run ends at its first inactive cell of positive length.
  const MF ends = hn::And(hn::And(hn::And(w.running, live), positive), hn::Not(active));
  w.t_end = hn::IfThenElse(ends, w.t, w.t_end);
  w.found = hn::Or(w.found, ends);
  w.done = hn::Or(w.done, ends);
  // The others move to the neighbour across the nearest face, unless that
  // is past the exit; a run then ends at the exit.
  const MF moves = hn::AndNot(hn::Or(leaps, ends), live);
  const MF past = hn::And(moves, hn::Ge(t_face, w.t_exit));
  const MF steps = hn::AndNot(past, moves);
  w.t = hn::IfThenElse(steps, first_max(w.t, t_face), w.t);
  // Ties: the lower axis.
  const MF on_x = hn::And(steps, hn::Eq(w.ax.next, t_face));
  const MF on_y = hn::AndNot(on_x, hn::And(steps, hn::Eq(w.ay.next, t_face)));
  const MF on_z = hn::AndNot(hn::Or(on_x, on_y), steps);
  const MF left = hn::Or(hn::Or(cross(w.ax, on_x, w.m), cross(w.ay, on_y, w.m)), cross(w.az, on_z, w.m));
  const MF stops = hn::Or(past, left);
  const MF run_stops = hn::And(stops, w.running);
  w.t_end = hn::IfThenElse(run_stops, w.t_exit, w.t_end);
  w.found = hn::Or(w.found, run_stops);
  w.done = hn::Or(w.done, stops);
}

HWY_INLINE void store_walk(const Walk& w, RunQueries& q, std::size_t k) {
  const DF df;
  const DI di;
  hn::StoreU(w.t_start, df, q.t_start + k);
  hn::StoreU(w.t_end, df, q.t_end + k);
  hn::StoreU(hn::IfThenElseZero(hn::RebindMask(di, w.found), hn::Set(di, 1)), di, q.found + k);
}

}  // namespace

void next_active_runs_simd(const ActiveGrid& grid, std::size_t count, RunQueries& q) {
  const std::size_t lanes = hn::Lanes(DF());
  // Cell offsets are int32 lanes.
  const double cells = static_cast<double>(grid.cells[0]) * grid.cells[1] * grid.cells[2];
  if (cells > static_cast<double>(std::numeric_limits<std::int32_t>::max())) {
    next_active_runs(grid, count, q);
    return;
  }
  const GridConstants c{grid.block_size, 1.0f / grid.block_size, grid.skip_words,
                        grid.column_run != nullptr ? grid.run_axis : 0,
                        grid.column_run != nullptr ? grid.run_sign : 2};
  const bool full_leaps = grid.full != nullptr;
  Walk w;
  std::uint64_t vector_steps = 0, lane_steps = 0;
  for (std::size_t k = 0; k < count; k += lanes) {
    start_walk(grid, c, q, k, count - k < lanes ? count - k : lanes, w);
    while (!hn::AllTrue(DF(), w.done)) {
      ++vector_steps;
      lane_steps += hn::CountTrue(DF(), hn::Not(w.done));
      if (full_leaps)
        step_walk<true>(c, w);
      else
        step_walk<false>(c, w);
    }
    store_walk(w, q, k);
  }
  q.walk.vector_steps += vector_steps;
  q.walk.lane_steps += lane_steps;
}

}  // namespace HWY_NAMESPACE
}  // namespace vismo::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vismo::detail {

HWY_EXPORT(next_active_runs_simd);

namespace {

void dispatch_next_active_runs(const ActiveGrid& grid, std::size_t count, RunQueries& q) {
  HWY_DYNAMIC_DISPATCH(next_active_runs_simd)(grid, count, q);
}

}  // namespace

ActiveRunSearch highway_active_run_search() { return &dispatch_next_active_runs; }

}  // namespace vismo::detail
#endif  // HWY_ONCE
