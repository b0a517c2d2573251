// Exact crossings of the trilinear interpolant inside one grid cell: along
// a ray the interpolant is a cubic in t, so its roots can be found without
// sampling (the "exact" refinement mode; docs/accuracy.md measures it).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "vismo/detail/grid_access.hpp"
#include "vismo/vec3.hpp"

namespace vismo::detail {

/// The part [t0, t1] of a ray that lies in grid cell (ix, iy, iz).
struct CellSpan {
  int cell[3] = {0, 0, 0};
  float t0 = 0, t1 = 0;
  Vec3f o, d;  ///< the ray, index space
};

/// The cell the ray o + t d occupies just after t0 (ties on a face go to the
/// cell ahead), and where it leaves it, capped at t_end.
template <class T>
CellSpan cell_span(const GridAccess<T>& g, Vec3f o, Vec3f d, float t0, float t_end) {
  CellSpan s;
  s.o = o;
  s.d = d;
  s.t0 = t0;
  float t1 = t_end;
  for (int a = 0; a < 3; ++a) {
    const float p = o[a] + t0 * d[a] - g.node_offset[a];
    float c = std::floor(p);
    if (d[a] < 0.0f && c == p) c -= 1.0f;
    c = std::clamp(c, g.cell_lo[a], g.cell_hi[a]);
    s.cell[a] = static_cast<int>(c);
    if (d[a] != 0.0f) {
      const float face = (d[a] > 0.0f ? c + 1.0f : c) + g.node_offset[a];
      t1 = std::min(t1, (face - o[a]) / d[a]);
    }
  }
  // Float rounding can put the face at or before t0: always make progress.
  if (!(t1 > t0)) t1 = std::min(t_end, std::nextafter(t0, std::numeric_limits<float>::infinity()));
  s.t1 = std::max(t1, t0);
  return s;
}

/// The trilinear interpolant minus a level along a cell span, as a cubic
/// in x = 3 (t - t0) / (t1 - t0) on [0, 3], with the points where it
/// turns: cuts[0] = 0, its extrema inside the span in order, and
/// cuts[n_cuts] = 3.
struct CellCubic {
  double c[8];
  double span = 0;
  float t0 = 0;
  int cell[3] = {0, 0, 0};
  Vec3f o, d;
  double y[4] = {0, 0, 0, 0};     ///< at x = 0, 1, 2, 3
  double qa = 0, qb = 0, qc = 0;  ///< the derivative, qa x^2 + qb x + qc
  double cuts[4] = {0, 3, 3, 3};
  int n_cuts = 1;

  /// The interpolant minus the level at x in [0, 3].
  double value(double x) const {
    const double t = t0 + span * x / 3.0;
    const double u = o.x + t * d.x - cell[0], v = o.y + t * d.y - cell[1], w = o.z + t * d.z - cell[2];
    const double c00 = c[0] + u * (c[1] - c[0]), c10 = c[2] + u * (c[3] - c[2]);
    const double c01 = c[4] + u * (c[5] - c[4]), c11 = c[6] + u * (c[7] - c[6]);
    const double c0 = c00 + v * (c10 - c00), c1 = c01 + v * (c11 - c01);
    return c0 + w * (c1 - c0);
  }
  /// The t of x.
  float t_at(double x) const { return static_cast<float>(t0 + span * x / 3.0); }
};

/// The cubic of span s for `level`, split at its extrema.
template <class T>
CellCubic cell_cubic(const GridAccess<T>& g, const CellSpan& s, float level) {
  CellCubic q;
  const std::ptrdiff_t index = static_cast<std::ptrdiff_t>(s.cell[0]) * g.sx +
                               static_cast<std::ptrdiff_t>(s.cell[1]) * g.sy +
                               static_cast<std::ptrdiff_t>(s.cell[2]) * g.sz;
  for (int k = 0; k < 8; ++k) q.c[k] = static_cast<double>(g.corner[k][index]) - level;
  q.span = static_cast<double>(s.t1) - s.t0;
  q.t0 = s.t0;
  // The cubic's cell in the rays' frame (global grid units in a lattice march).
  for (int a = 0; a < 3; ++a) q.cell[a] = s.cell[a] + static_cast<int>(g.node_offset[a]);
  q.o = s.o;
  q.d = s.d;
  for (int k = 0; k < 4; ++k) q.y[k] = q.value(k);
  // Newton forward differences on x = 0, 1, 2, 3; the derivative's roots
  // are the cubic's extrema.
  const double d1 = q.y[1] - q.y[0], d2 = q.y[2] - 2 * q.y[1] + q.y[0],
               d3 = q.y[3] - 3 * q.y[2] + 3 * q.y[1] - q.y[0];
  q.qa = d3 / 2;
  q.qb = d2 - d3;
  q.qc = d1 - d2 / 2 + d3 / 3;
  const auto add_cut = [&](double x) {
    if (x > 0 && x < 3) q.cuts[q.n_cuts++] = x;
  };
  if (std::fabs(q.qa) > 1e-14 * (std::fabs(q.qb) + std::fabs(q.qc) + 1e-300)) {
    const double disc = q.qb * q.qb - 4 * q.qa * q.qc;
    if (disc > 0) {
      const double r = std::sqrt(disc);
      const double root = -0.5 * (q.qb + std::copysign(r, q.qb));
      add_cut(root / q.qa);
      if (root != 0) add_cut(q.qc / root);
    }
  } else if (q.qb != 0) {
    add_cut(-q.qc / q.qb);
  }
  if (q.n_cuts == 3 && q.cuts[2] < q.cuts[1]) std::swap(q.cuts[1], q.cuts[2]);
  q.cuts[q.n_cuts] = 3;
  return q;
}

/// The earliest t in the span, later than `taken`, where the interpolant
/// passes `level` (below -> at/above or above -> at/below; a value exactly
/// at the level at t0 counts only for a `fresh` ray). Splits the cubic at
/// its extrema into monotone pieces, so two crossings in one cell are both
/// found; bisects each piece in double.
/// `q` is the span's cell_cubic for that level.
inline bool first_cell_crossing(const CellCubic& q, const CellSpan& s, bool fresh, float taken,
                                float& t_hit) {
  double xa = 0, ga = q.y[0];
  if (fresh && ga == 0 && s.t0 > taken) {
    t_hit = s.t0;
    return true;
  }
  for (int piece = 1; piece <= q.n_cuts; ++piece) {
    const double xb = q.cuts[piece], gb = piece == q.n_cuts ? q.y[3] : q.value(xb);
    if ((ga < 0 && gb >= 0) || (ga > 0 && gb <= 0)) {
      double lo = xa, hi = xb, glo = ga;
      for (int it = 0; it < 60 && hi - lo > 1e-12; ++it) {
        const double mid = 0.5 * (lo + hi), gm = q.value(mid);
        if ((gm < 0) == (glo < 0) && gm != 0) {
          lo = mid;
          glo = gm;
        } else {
          hi = mid;
        }
      }
      const float t = q.t_at(hi);
      if (t > taken) {
        t_hit = std::min(std::max(t, s.t0), s.t1);
        return true;
      }
    }
    xa = xb;
    ga = gb;
  }
  return false;
}

/// Where in the span the interpolant, staying on one side of `level`,
/// comes closest to it and turns away: an extremum inside the span, or the
/// entry t0 where it moves away from the level from there (along a ray the
/// trilinear interpolant is nearest a level at a cell face about as often
/// as inside a cell, and a face is the entry of the cell after it).
/// `gap` is the interpolant minus the level there. False where it meets or
/// crosses the level in the span, or does not turn away from it. `q` is
/// the span's cell_cubic for that level.
inline bool closest_turn(const CellCubic& q, float& t_turn, float& gap) {
  const double side = q.y[0] > 0 ? 1.0 : -1.0;
  double best = std::numeric_limits<double>::infinity(), x_best = -1;
  if (side * q.y[0] > 0 && side * q.qc > 0) {
    best = side * q.y[0];
    x_best = 0;
  }
  for (int k = 1; k <= q.n_cuts; ++k) {
    const double v = side * (k == q.n_cuts ? q.y[3] : q.value(q.cuts[k]));
    if (!(v > 0)) return false;  // at or across the level: a crossing, not a graze
    if (k < q.n_cuts && v < best) {
      best = v;
      x_best = q.cuts[k];
    }
  }
  if (x_best < 0) return false;
  t_turn = q.t_at(x_best);
  gap = static_cast<float>(side * best);
  return true;
}

/// Crossings at or before this t were taken already: a little past the hit,
/// so the same root, recomputed from the hit point, is not counted twice.
inline float crossing_guard(const CellSpan& s, float t_hit) {
  return t_hit + std::max(1e-4f * (s.t1 - s.t0), 1e-6f * std::fabs(t_hit));
}

}  // namespace vismo::detail
