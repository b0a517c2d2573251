// Block tables: per-block value ranges of a field (the paper's "block
// survey", section 3), the blocks a scene's levels can cross, and the ray
// traversal that skips all other blocks.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <thread>
#include <type_traits>
#include <string>
#include <vector>

#include "vismo/error.hpp"
#include "vismo/field.hpp"
#include "vismo/macros.hpp"

namespace vismo {

/// Value ranges of a field over macro cells of `block_size`^3 grid cells.
/// Macro cell (a, b, c) spans index-space [a*B, (a+1)*B] x ... and its range
/// covers every node of that span, so neighbouring macro cells overlap by one
/// node (the shared face) and no cell is missed. Values are taken as the
/// kernels see them (converted to float).
struct BlockTable {
  int block_size = 0;
  int cells[3] = {0, 0, 0};  ///< macro cells per axis
  std::vector<float> min, max;

  std::size_t index(int a, int b, int c) const {
    return static_cast<std::size_t>(a) +
           static_cast<std::size_t>(cells[0]) * (static_cast<std::size_t>(b) + static_cast<std::size_t>(cells[1]) * c);
  }
  std::size_t size() const { return min.size(); }
};

/// Throws InvalidArgument naming the field and its first interior node
/// (x fastest) whose value is NaN or infinite, or whose float conversion
/// overflows; does nothing when every value is finite.
template <class T>
void throw_if_non_finite_nodes(const FieldView<T>& field) {
  const Dims3 n = field.dims();
  for (std::int64_t k = 0; k < n.z; ++k)
    for (std::int64_t j = 0; j < n.y; ++j)
      for (std::int64_t i = 0; i < n.x; ++i) {
        const T v = field(i, j, k);
        if (!std::isfinite(static_cast<float>(v)))
          throw_non_finite_node(field.name(), i, j, k, " (" + std::to_string(v) + " in float arithmetic)");
      }
}

/// The survey found a value the kernels cannot use: names the first
/// non-finite node, or else the overflow of float differences.
template <class T>
[[noreturn]] void throw_first_non_finite(const FieldView<T>& field) {
  throw_if_non_finite_nodes(field);
  throw InvalidArgument("field '" + field.name() +
                        "' has neighbouring values whose difference overflows float arithmetic; rescale it");
}

/// Per-column accumulators of one macro-cell row of the survey.
struct SurveyColumns {
  float* VISMO_RESTRICT lo;
  float* VISMO_RESTRICT hi;
  float* VISMO_RESTRICT poison;  ///< NaN where a value is NaN or infinite
};

/// Folds one row of nodes into the columns' ranges. Independent lanes:
/// vectorises.
template <class T, class Stride>
void survey_row(const T* row, Stride stride, std::size_t nx, const SurveyColumns& col) {
  // Restrict-qualified locals, not struct members: GCC only trusts these
  // when proving the column arrays apart, which the loop needs to vectorise.
  float* VISMO_RESTRICT lo = col.lo;
  float* VISMO_RESTRICT hi = col.hi;
  float* VISMO_RESTRICT poison = col.poison;
  for (std::size_t i = 0; i < nx; ++i) {
    const float v = static_cast<float>(row[static_cast<std::ptrdiff_t>(i) * stride]);
    lo[i] = v < lo[i] ? v : lo[i];
    hi[i] = v > hi[i] ? v : hi[i];
    poison[i] += v - v;
  }
}

/// Folds one unit-stride row of float nodes into the columns as
/// survey_row does. Implementations must agree with it bit for bit (the
/// block table, and so the image, must not depend on which one runs);
/// backends supply SIMD ones (detail::row_survey()).
using SurveyRowFloat = void (*)(const float* row, std::size_t nx, const SurveyColumns& col);

/// The portable SurveyRowFloat.
inline void survey_row_float(const float* row, std::size_t nx, const SurveyColumns& col) {
  survey_row(row, std::integral_constant<std::ptrdiff_t, 1>{}, nx, col);
}

/// Macro cells of `block_size` cells along each axis; a block size at least
/// as large as the field makes a single macro cell (no skipping). Throws
/// InvalidArgument (see throw_first_non_finite) if the field holds a
/// non-finite value: rendering it would be silent garbage.
/// `float_rows` surveys unit-stride float rows (the common layout) if given.
template <class T>
BlockTable build_block_table(const FieldView<T>& field, int block_size, int threads = 1,
                             SurveyRowFloat float_rows = nullptr) {
  BlockTable table;
  const Dims3 n = field.dims();
  table.block_size = std::max(1, block_size);
  const std::int64_t B = table.block_size;
  for (int axis = 0; axis < 3; ++axis)
    table.cells[axis] = static_cast<int>(std::max<std::int64_t>(1, (n[axis] - 2) / B + 1));
  const std::size_t count = static_cast<std::size_t>(table.cells[0]) * table.cells[1] * table.cells[2];
  table.min.assign(count, std::numeric_limits<float>::infinity());
  table.max.assign(count, -std::numeric_limits<float>::infinity());
  (void)float_rows;  // read for float fields only
  const int mz = table.cells[2];
  std::atomic<bool> bad{false};
  // For each row of macro cells (b, c): first reduce the rows of nodes it
  // spans element by element into per-column min / max (independent
  // lanes: this loop vectorises), then each macro cell's x-range of columns.
  auto survey = [&](int c_begin, int c_end) {
    const std::size_t nx = static_cast<std::size_t>(n.x);
    std::vector<float> col_lo(nx), col_hi(nx), col_poison(nx);
    const std::ptrdiff_t sx = field.strides().x;
    for (int c = c_begin; c < c_end; ++c)
      for (int b = 0; b < table.cells[1]; ++b) {
        const std::int64_t j0 = b * B, k0 = c * B;
        const std::int64_t j1 = std::min(j0 + B, n.y - 1), k1 = std::min(k0 + B, n.z - 1);
        std::fill(col_lo.begin(), col_lo.end(), std::numeric_limits<float>::infinity());
        std::fill(col_hi.begin(), col_hi.end(), -std::numeric_limits<float>::infinity());
        std::fill(col_poison.begin(), col_poison.end(), 0.0f);
        float* VISMO_RESTRICT lo = col_lo.data();
        float* VISMO_RESTRICT hi = col_hi.data();
        float* VISMO_RESTRICT poison = col_poison.data();
        for (std::int64_t k = k0; k <= k1; ++k)
          for (std::int64_t j = j0; j <= j1; ++j) {
            const T* row = field.first_node() + field.offset(0, j, k);
            const SurveyColumns col{lo, hi, poison};
            if constexpr (std::is_same_v<T, float>) {
              if (sx == 1 && float_rows != nullptr) {
                float_rows(row, nx, col);
                continue;
              }
            }
            // A compile-time unit stride lets the common layout vectorise.
            if (sx == 1)
              survey_row(row, std::integral_constant<std::ptrdiff_t, 1>{}, nx, col);
            else
              survey_row(row, sx, nx, col);
          }
        for (int a = 0; a < table.cells[0]; ++a) {
          const std::size_t i0 = static_cast<std::size_t>(a * B);
          const std::size_t i1 = std::min(i0 + static_cast<std::size_t>(B), nx - 1);
          float cell_lo = lo[i0], cell_hi = hi[i0], cell_poison = poison[i0];
          for (std::size_t i = i0 + 1; i <= i1; ++i) {
            cell_lo = std::min(cell_lo, lo[i]);
            cell_hi = std::max(cell_hi, hi[i]);
            cell_poison += poison[i];
          }
          table.min[table.index(a, b, c)] = cell_lo;
          table.max[table.index(a, b, c)] = cell_hi;
          // Kernels interpolate differences of neighbouring values in float:
          // a range wider than float holds would turn them into inf - inf.
          if (cell_poison != 0.0f || !std::isfinite(cell_hi - cell_lo)) bad.store(true, std::memory_order_relaxed);
        }
      }
  };
  const int workers = std::max(1, std::min(threads, mz));
  if (workers == 1) {
    survey(0, mz);
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) pool.emplace_back(survey, mz * w / workers, mz * (w + 1) / workers);
    for (auto& t : pool) t.join();
  }
  if (bad.load()) throw_first_non_finite(field);
  return table;
}

/// Which macro cells a ray must march: 1 where some level lies in [min, max]
/// (the trilinear interpolant never leaves its corners' range, so no other
/// cell can hold a crossing).
inline std::vector<std::uint8_t> active_blocks(const BlockTable& table, const float* levels, int level_count) {
  std::vector<std::uint8_t> active(table.size(), 0);
  for (std::size_t m = 0; m < table.size(); ++m)
    for (int k = 0; k < level_count; ++k)
      if (levels[k] >= table.min[m] && levels[k] <= table.max[m]) {
        active[m] = 1;
        break;
      }
  return active;
}

/// The marks a ray traversal reads: macro cells of `block_size` cells, 1 =
/// march inside. Index space (voxels) of one block.
struct ActiveGrid {
  const std::uint8_t* active = nullptr;
  /// Optional (may be null): skip_distances() of `active`.
  const std::uint8_t* skip = nullptr;
  int cells[3] = {0, 0, 0};
  float block_size = 1;
  /// The largest |difference| of neighbouring nodes along x, y, z over the
  /// active macro cells: inside them the field changes by at most this per
  /// voxel along each axis, so a sample |f - level| away from every level
  /// can safely step that far divided by the slope bound (adaptive
  /// stepping). +inf: unknown, march at the fixed step.
  float max_difference[3] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                             std::numeric_limits<float>::infinity()};
  /// A bound of |quadratic_correction| over the active cells (1/8 of the
  /// sum of the largest |second differences| per axis), how close above or
  /// below a level a ray must pass for a near-miss check; 0: no checks.
  float correction_bound = 0.0f;
};

/// The per-axis largest |difference| of neighbouring nodes inside the spans
/// of the macro cells marked in `active` (0 where none is). The trilinear
/// interpolant's partial derivative along an axis blends those differences,
/// so they bound how fast the field can change there (adaptive stepping).
/// Read after the range survey from the active cells only: a few percent
/// of a block for small features, where surveying every node's
/// differences made the survey half again as long.
/// With `second` (3 floats), also the largest |second difference|
/// f(i+1) - 2 f(i) + f(i-1) along each axis at the spans' nodes that have
/// both neighbours: what bounds the quadratic hit correction.
template <class T>
void active_max_difference(const FieldView<T>& field, const BlockTable& table, const std::vector<std::uint8_t>& active,
                           float (&out)[3], int threads = 1, float* second = nullptr) {
  std::vector<std::size_t> cells;
  for (std::size_t m = 0; m < active.size(); ++m)
    if (active[m] != 0) cells.push_back(m);
  const Dims3 n = field.dims();
  const std::int64_t B = table.block_size;
  const Strides3 s = field.strides();
  const bool seconds = second != nullptr;
  const std::int64_t last[3] = {n.x - 1, n.y - 1, n.z - 1};
  const std::int64_t stride[3] = {s.x, s.y, s.z};
  const auto scan = [&](std::size_t begin, std::size_t end, float (&d)[6]) {
    for (float& x : d) x = 0.0f;
    for (std::size_t q = begin; q < end; ++q) {
      const std::size_t m = cells[q];
      const std::int64_t a = static_cast<std::int64_t>(m % static_cast<std::size_t>(table.cells[0]));
      const std::int64_t b = static_cast<std::int64_t>(m / static_cast<std::size_t>(table.cells[0]) %
                                                       static_cast<std::size_t>(table.cells[1]));
      const std::int64_t c = static_cast<std::int64_t>(m / (static_cast<std::size_t>(table.cells[0]) *
                                                            static_cast<std::size_t>(table.cells[1])));
      const std::int64_t i0 = a * B, j0 = b * B, k0 = c * B;
      const std::int64_t i1 = std::min(i0 + B, n.x - 1), j1 = std::min(j0 + B, n.y - 1), k1 = std::min(k0 + B, n.z - 1);
      for (std::int64_t k = k0; k <= k1; ++k)
        for (std::int64_t j = j0; j <= j1; ++j) {
          const T* row = field.first_node() + field.offset(0, j, k);
          for (std::int64_t i = i0; i <= i1; ++i) {
            const float v = static_cast<float>(row[i * s.x]);
            if (i < i1) d[0] = std::max(d[0], std::fabs(static_cast<float>(row[(i + 1) * s.x]) - v));
            if (j < j1) d[1] = std::max(d[1], std::fabs(static_cast<float>(row[i * s.x + s.y]) - v));
            if (k < k1) d[2] = std::max(d[2], std::fabs(static_cast<float>(row[i * s.x + s.z]) - v));
            if (!seconds) continue;
            const std::int64_t at[3] = {i, j, k};
            for (int axis = 0; axis < 3; ++axis) {
              if (at[axis] == 0 || at[axis] == last[axis]) continue;
              const T* p = row + i * s.x;
              const float d2 = static_cast<float>(p[stride[axis]]) - 2.0f * v + static_cast<float>(p[-stride[axis]]);
              d[3 + axis] = std::max(d[3 + axis], std::fabs(d2));
            }
          }
        }
    }
  };
  const std::size_t workers = std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(threads),
                                                                           cells.size() / 64 + 1));
  std::vector<std::array<float, 6>> partial(workers);
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w)
    pool.emplace_back([&, w] {
      float d[6];
      scan(cells.size() * w / workers, cells.size() * (w + 1) / workers, d);
      std::copy(d, d + 6, partial[w].begin());
    });
  float d[6];
  scan(0, cells.size() / workers, d);
  std::copy(d, d + 6, partial[0].begin());
  for (std::thread& t : pool) t.join();
  for (std::size_t axis = 0; axis < 3; ++axis) {
    out[axis] = 0.0f;
    for (const auto& p : partial) out[axis] = std::max(out[axis], p[axis]);
    if (!seconds) continue;
    second[axis] = 0.0f;
    for (const auto& p : partial) second[axis] = std::max(second[axis], p[3 + axis]);
  }
}

/// Finds the first run of consecutive active macro cells that the ray
/// o + t d (index space, t world) meets in [t_from, t_exit]: returns false if
/// none, else its interval [t_start, t_end]. A 3D DDA over the macro grid;
/// adjacent active cells merge into one run, so marching is continuous
/// across them.
///
/// Every face time is computed afresh from its face's coordinate, never
/// accumulated step by step: a run's ends then depend only on the ray and
/// the marks, not on where the walk started or how it leapt (so leaps and
/// restarts from a run's end give the runs of one walk from the entry).
inline bool next_active_run(const ActiveGrid& grid, Vec3f o, Vec3f d, float t_from, float t_exit,
                            float& t_start, float& t_end) {
  if (!(t_from <= t_exit)) return false;
  constexpr float kNever = std::numeric_limits<float>::infinity();
  const float B = grid.block_size, inv_B = 1.0f / grid.block_size;
  // One axis of the walk: the ray's cell along it, the coordinate of the
  // face the ray leaves that cell by, and when. Three named objects, not an
  // array indexed by the axis, so that the state stays in registers.
  struct Axis {
    float o, d, inv_d, face_step;
    int step, last;
    std::ptrdiff_t stride;
    int cell = 0;
    float face = 0.0f, next = kNever;
  };
  const auto make_axis = [&](float oa, float da, int cells, std::ptrdiff_t stride) {
    const int step = da > 0.0f ? 1 : (da < 0.0f ? -1 : 0);
    return Axis{oa, da, step != 0 ? 1.0f / da : 0.0f, static_cast<float>(step) * B, step, cells - 1, stride};
  };
  Axis ax = make_axis(o.x, d.x, grid.cells[0], 1);
  Axis ay = make_axis(o.y, d.y, grid.cells[1], grid.cells[0]);
  Axis az = make_axis(o.z, d.z, grid.cells[2], static_cast<std::ptrdiff_t>(grid.cells[0]) * grid.cells[1]);
  const auto locate_on = [&](Axis& a, float t) {
    // Truncation is floor for p >= 0; a p slightly below 0 clamps to 0 either way.
    const float p = a.o + t * a.d;
    a.cell = std::clamp(static_cast<int>(std::min(p * inv_B, 1e9f)), 0, a.last);
    a.face = static_cast<float>(a.cell + (a.step > 0 ? 1 : 0)) * B;
    a.next = a.step != 0 ? (a.face - a.o) * a.inv_d : kNever;
    return a.cell * a.stride;
  };
  std::ptrdiff_t m = 0;
  const auto locate = [&](float t) { m = locate_on(ax, t) + locate_on(ay, t) + locate_on(az, t); };
  const auto cross = [&](Axis& a) {
    a.cell += a.step;
    if (a.cell < 0 || a.cell > a.last) return false;
    m += a.step * a.stride;
    a.face += a.face_step;
    a.next = (a.face - a.o) * a.inv_d;
    return true;
  };
  // Moves to the neighbour across the nearest face, at t_face (ties: the
  // lower axis); false when that leaves the grid.
  const auto advance = [&](float& t, float t_face) {
    t = std::max(t, t_face);
    if (ax.next == t_face) return cross(ax);
    if (ay.next == t_face) return cross(ay);
    return cross(az);
  };
  // When the ray leaves the cell `cells` further on along a.
  const auto leap_end = [&](const Axis& a, float cells) {
    return a.step != 0 ? (a.face + cells * a.face_step - a.o) * a.inv_d : kNever;
  };
  float t = t_from;
  locate(t);
  // Searching. Only cells the ray spends positive length in count: a
  // restart on a face must not reopen the run it just left.
  for (;;) {
    const float t_face = std::min({ax.next, ay.next, az.next});
    if (std::min(t_face, t_exit) > t) {
      if (grid.active[m] != 0) break;
      const int empty = grid.skip != nullptr ? grid.skip[m] : 0;
      if (empty >= 3) {
        // Every cell within chessboard distance empty - 1 is inactive: leap
        // to where the ray leaves that cube of cells around this one. (Not
        // at 2: a restart costs more than the cell or two it would save.)
        const float reach = static_cast<float>(empty - 1);
        const float t_leap = std::min({leap_end(ax, reach), leap_end(ay, reach), leap_end(az, reach)});
        if (t_leap >= t_exit) return false;
        t = t_leap;
        locate(t);
        continue;
      }
    }
    if (t_face >= t_exit || !advance(t, t_face)) return false;
  }
  t_start = t;
  // In the run: until the first inactive cell of positive length.
  for (;;) {
    const float t_face = std::min({ax.next, ay.next, az.next});
    if (std::min(t_face, t_exit) > t && grid.active[m] == 0) {
      t_end = t;
      return true;
    }
    if (t_face >= t_exit || !advance(t, t_face)) break;
  }
  t_end = t_exit;
  return true;
}

/// Chessboard (L-infinity) distance, in macro cells, from every macro cell
/// to the nearest active one, capped at `cap` (<= 255); the traversal leaps
/// over that many empty cells at once.
inline std::vector<std::uint8_t> skip_distances(const std::vector<std::uint8_t>& active, const int cells[3],
                                                int cap = 16) {
  const int nx = cells[0], ny = cells[1], nz = cells[2];
  const auto at = [&](int a, int b, int c) {
    return static_cast<std::size_t>(a) + static_cast<std::size_t>(nx) * (static_cast<std::size_t>(b) +
                                                                         static_cast<std::size_t>(ny) * c);
  };
  std::vector<std::uint8_t> dist(active.size());
  // Along x: two sweeps of distance to the nearest active cell in the row.
  for (int c = 0; c < nz; ++c)
    for (int b = 0; b < ny; ++b) {
      int run = cap;
      for (int a = 0; a < nx; ++a) {
        run = active[at(a, b, c)] ? 0 : std::min(run + 1, cap);
        dist[at(a, b, c)] = static_cast<std::uint8_t>(run);
      }
      run = cap;
      for (int a = nx - 1; a >= 0; --a) {
        run = active[at(a, b, c)] ? 0 : std::min(run + 1, cap);
        dist[at(a, b, c)] = static_cast<std::uint8_t>(std::min<int>(dist[at(a, b, c)], run));
      }
    }
  // Along y, then z: d(p) = min over offsets k of max(|k|, d(p + k e)).
  std::vector<std::uint8_t> next(dist.size());
  for (int axis = 1; axis < 3; ++axis) {
    const int n = axis == 1 ? ny : nz;
    for (int c = 0; c < nz; ++c)
      for (int b = 0; b < ny; ++b)
        for (int a = 0; a < nx; ++a) {
          const int here = axis == 1 ? b : c;
          int best = dist[at(a, b, c)];
          for (int k = 1; k < best && k <= cap; ++k) {
            for (int q : {here - k, here + k}) {
              if (q < 0 || q >= n) continue;
              const int dq = axis == 1 ? dist[at(a, q, c)] : dist[at(a, b, q)];
              best = std::min(best, std::max(k, dq));
            }
          }
          next[at(a, b, c)] = static_cast<std::uint8_t>(best);
        }
    dist.swap(next);
  }
  return dist;
}

}  // namespace vismo
