// Exact crossings of the trilinear interpolant inside one grid cell: along
// a ray the interpolant is a cubic in t, so its roots can be found without
// sampling (the "exact" refinement mode; docs/accuracy.md measures it).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "vismo/grid_access.hpp"
#include "vismo/vec3.hpp"

namespace vismo {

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
    const float p = o[a] + t0 * d[a];
    float c = std::floor(p);
    if (d[a] < 0.0f && c == p) c -= 1.0f;
    c = std::clamp(c, g.cell_lo[a], g.cell_hi[a]);
    s.cell[a] = static_cast<int>(c);
    if (d[a] != 0.0f) {
      const float face = d[a] > 0.0f ? c + 1.0f : c;
      t1 = std::min(t1, (face - o[a]) / d[a]);
    }
  }
  // Float rounding can put the face at or before t0: always make progress.
  if (!(t1 > t0)) t1 = std::min(t_end, std::nextafter(t0, std::numeric_limits<float>::infinity()));
  s.t1 = std::max(t1, t0);
  return s;
}

/// The earliest t in the span, later than `taken`, where the interpolant
/// passes `level` (below -> at/above or above -> at/below; a value exactly
/// at the level at t0 counts only for a `fresh` ray). Splits the cubic at
/// its extrema into monotone pieces, so two crossings in one cell are both
/// found; bisects each piece in double.
template <class T>
bool first_cell_crossing(const GridAccess<T>& g, const CellSpan& s, float level, bool fresh, float taken,
                         float& t_hit) {
  const std::ptrdiff_t index = static_cast<std::ptrdiff_t>(s.cell[0]) * g.sx +
                               static_cast<std::ptrdiff_t>(s.cell[1]) * g.sy +
                               static_cast<std::ptrdiff_t>(s.cell[2]) * g.sz;
  double c[8];
  for (int k = 0; k < 8; ++k) c[k] = static_cast<double>(g.corner[k][index]) - level;
  const double span = static_cast<double>(s.t1) - s.t0;
  // The interpolant at x in [0, 3] (x = 3 (t - t0) / span).
  const auto value = [&](double x) {
    const double t = s.t0 + span * x / 3.0;
    const double u = s.o.x + t * s.d.x - s.cell[0], v = s.o.y + t * s.d.y - s.cell[1],
                 w = s.o.z + t * s.d.z - s.cell[2];
    const double c00 = c[0] + u * (c[1] - c[0]), c10 = c[2] + u * (c[3] - c[2]);
    const double c01 = c[4] + u * (c[5] - c[4]), c11 = c[6] + u * (c[7] - c[6]);
    const double c0 = c00 + v * (c10 - c00), c1 = c01 + v * (c11 - c01);
    return c0 + w * (c1 - c0);
  };
  const double y0 = value(0), y1 = value(1), y2 = value(2), y3 = value(3);
  // Newton forward differences on x = 0, 1, 2, 3; the derivative's roots
  // are the cubic's extrema.
  const double d1 = y1 - y0, d2 = y2 - 2 * y1 + y0, d3 = y3 - 3 * y2 + 3 * y1 - y0;
  const double qa = d3 / 2, qb = d2 - d3, qc = d1 - d2 / 2 + d3 / 3;
  double cuts[4] = {0, 3, 3, 3};
  int n_cuts = 1;
  const auto add_cut = [&](double x) {
    if (x > 0 && x < 3) cuts[n_cuts++] = x;
  };
  if (std::fabs(qa) > 1e-14 * (std::fabs(qb) + std::fabs(qc) + 1e-300)) {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc > 0) {
      const double r = std::sqrt(disc);
      const double q = -0.5 * (qb + std::copysign(r, qb));
      add_cut(q / qa);
      if (q != 0) add_cut(qc / q);
    }
  } else if (qb != 0) {
    add_cut(-qc / qb);
  }
  if (n_cuts == 3 && cuts[2] < cuts[1]) std::swap(cuts[1], cuts[2]);
  cuts[n_cuts] = 3;
  double xa = 0, ga = y0;
  if (fresh && ga == 0 && s.t0 > taken) {
    t_hit = s.t0;
    return true;
  }
  for (int piece = 1; piece <= n_cuts; ++piece) {
    const double xb = cuts[piece], gb = piece == n_cuts ? y3 : value(xb);
    if ((ga < 0 && gb >= 0) || (ga > 0 && gb <= 0)) {
      double lo = xa, hi = xb, glo = ga;
      for (int it = 0; it < 60 && hi - lo > 1e-12; ++it) {
        const double mid = 0.5 * (lo + hi), gm = value(mid);
        if ((gm < 0) == (glo < 0) && gm != 0) {
          lo = mid;
          glo = gm;
        } else {
          hi = mid;
        }
      }
      const float t = static_cast<float>(s.t0 + span * hi / 3.0);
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

/// Crossings at or before this t were taken already: a little past the hit,
/// so the same root, recomputed from the hit point, is not counted twice.
inline float crossing_guard(const CellSpan& s, float t_hit) {
  return t_hit + std::max(1e-4f * (s.t1 - s.t0), 1e-6f * std::fabs(t_hit));
}

}  // namespace vismo
