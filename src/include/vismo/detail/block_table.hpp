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
#include <cstring>
#include <limits>
#include <thread>
#include <type_traits>
#include <string>
#include <vector>

#include "vismo/detail/block_cache.hpp"
#include "vismo/detail/float_bits.hpp"
#include "vismo/error.hpp"
#include "vismo/field.hpp"
#include "vismo/detail/macros.hpp"

namespace vismo::detail {

/// Value ranges of a field over macro cells of `block_size`^3 grid cells.
/// Macro cell (a, b, c) spans index-space [a*B, (a+1)*B] x ... and its range
/// covers every node of that span, so neighbouring macro cells overlap by one
/// node (the shared face) and no cell is missed. Values are taken as the
/// kernels see them (converted to float).
struct BlockTable {
  /// Recycled across frames: at small macro cells the tables pass the
  /// size where fresh pages would be faulted in on every survey.
  using Values = std::vector<float, detail::UninitializedCachedAllocator<float>>;
  int block_size = 0;
  int cells[3] = {0, 0, 0};  ///< macro cells per axis
  Values min, max;

  std::size_t index(int a, int b, int c) const {
    return static_cast<std::size_t>(a) +
           static_cast<std::size_t>(cells[0]) * (static_cast<std::size_t>(b) + static_cast<std::size_t>(cells[1]) * c);
  }
  std::size_t size() const { return min.size(); }
};

/// One byte per macro cell (active marks, skip distances), recycled across
/// frames as BlockTable::Values are. The functions that take or return
/// marks accept std::vector<std::uint8_t> as well.
using CellMarks = std::vector<std::uint8_t, detail::UninitializedCachedAllocator<std::uint8_t>>;

/// The largest magnitude of a value the kernels read: the quadratic
/// correction's second differences f(i+1) - 2 f(i) + f(i-1) reach four
/// times it (a margin of two for rounding), which must stay in float.
inline constexpr double kLargestNodeMagnitude = std::numeric_limits<float>::max() / 8.0;

/// `v` in float when its magnitude is at most kLargestNodeMagnitude, else 0,
/// tested on its bits so that a NaN, an infinity or a double beyond float
/// raises nothing. For nodes a survey step reads before their own slab has
/// been checked: a value this replaces makes that slab's check throw, so
/// what the step computes from the 0 is never used.
template <class T>
inline float accepted_or_zero(T v) {
  using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  constexpr T largest = static_cast<T>(kLargestNodeMagnitude);
  constexpr Bits magnitude = static_cast<Bits>(~Bits(0) >> 1);
  Bits bits, largest_bits;
  std::memcpy(&bits, &v, sizeof bits);
  std::memcpy(&largest_bits, &largest, sizeof largest_bits);
  return (bits & magnitude) <= largest_bits ? static_cast<float>(v) : 0.0f;
}

/// Whether a cell whose values span [lo, hi] (floats) interpolates in
/// float arithmetic without leaving it: kernels take differences of
/// neighbouring values, and the gradients' samples a voxel beyond an edge
/// cell extrapolate (weights in [-1, 2]), so values reach
/// [lo - width, hi + width] and differences 3 widths; second differences
/// reach 4 magnitudes. Beyond float that is inf - inf: NaN pixels (fuzzer
/// seed 108082: a 3e38 node beside values near 1), FE_OVERFLOW in a host
/// that traps it. Taken in double, where it cannot overflow.
inline bool extrapolates_in_float(double lo, double hi) {
  const double width = hi - lo, largest = std::numeric_limits<float>::max();
  return std::islessequal(3.0 * width, largest) && std::islessequal(hi + width, largest) &&
         std::isgreaterequal(lo - width, -largest) && std::islessequal(hi, kLargestNodeMagnitude) &&
         std::isgreaterequal(lo, -kLargestNodeMagnitude);
}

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
        if (!holds_in_float(v))
          throw_non_finite_node(field, i, j, k, " (" + std::to_string(v) + " in float arithmetic)");
      }
}

/// Throws InvalidArgument naming the field and its first ghost node (the
/// layers around the interior, which samples and gradients near the
/// block's faces read) whose value is NaN or infinite in float arithmetic,
/// or beyond kLargestNodeMagnitude (the survey's spread rule covers the
/// interior only). Reads the shell only: a few layers against the survey's
/// whole block.
template <class T>
void throw_if_non_finite_ghost_nodes(const FieldView<T>& field) {
  const Dims3 n = field.dims();
  const std::int64_t lo[3] = {field.ghost_below(0), field.ghost_below(1), field.ghost_below(2)};
  const std::int64_t hi[3] = {field.ghost_above(0), field.ghost_above(1), field.ghost_above(2)};
  if (lo[0] + lo[1] + lo[2] + hi[0] + hi[1] + hi[2] == 0) return;
  const auto check = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    const T v = field(i, j, k);
    if (!holds_in_float(v))
      throw_non_finite_node(field, i, j, k, " (a ghost node: " + std::to_string(v) + " in float arithmetic)");
    if (!(std::fabs(static_cast<double>(v)) <= kLargestNodeMagnitude))
      throw InvalidArgument("field '" + field.name() + "' has a value beyond 4.2e37 in magnitude at " +
                            field.node_text(i, j, k) + " (a ghost node: " + std::to_string(v) + "); rescale it");
  };
  for (std::int64_t k = -lo[2]; k < n.z + hi[2]; ++k)
    for (std::int64_t j = -lo[1]; j < n.y + hi[1]; ++j) {
      const bool ghost_row = k < 0 || k >= n.z || j < 0 || j >= n.y;
      if (ghost_row) {
        for (std::int64_t i = -lo[0]; i < n.x + hi[0]; ++i) check(i, j, k);
      } else {  // an interior row: only its x ghosts
        for (std::int64_t i = -lo[0]; i < 0; ++i) check(i, j, k);
        for (std::int64_t i = n.x; i < n.x + hi[0]; ++i) check(i, j, k);
      }
    }
}

/// The survey found a value the kernels cannot use: names the first
/// non-finite node, or else the overflow of float differences.
template <class T>
[[noreturn]] void throw_first_non_finite(const FieldView<T>& field) {
  throw_if_non_finite_nodes(field);
  throw InvalidArgument("field '" + field.name() +
                        "' has neighbouring values whose difference, extrapolated a voxel beyond the grid, overflows float arithmetic, or values beyond 4.2e37 in magnitude; rescale it");
}

/// Per-column accumulators of one macro-cell row of the survey.
struct SurveyColumns {
  float* VISMO_RESTRICT lo;
  float* VISMO_RESTRICT hi;
  float* VISMO_RESTRICT poison;  ///< non-zero where a value is one float cannot hold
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
  // A value float cannot hold is folded as 0 and flagged in its column's
  // poison: compares and differences with it would raise FE_INVALID or
  // FE_OVERFLOW in a host that traps them (detail/float_bits.hpp).
  for (std::size_t i = 0; i < nx; ++i) {
    const T node = row[static_cast<std::ptrdiff_t>(i) * stride];
    const float v = float_or_zero(node);
    lo[i] = v < lo[i] ? v : lo[i];
    hi[i] = v > hi[i] ? v : hi[i];
    poison[i] += holds_in_float(node) ? 0.0f : 1.0f;
  }
}

/// The portable fold of one unit-stride row of float nodes.
inline void survey_row_float(const float* row, std::size_t nx, const SurveyColumns& col) {
  survey_row(row, std::integral_constant<std::ptrdiff_t, 1>{}, nx, col);
}

/// Folds `rows` unit-stride rows of float nodes, `row_stride` apart, into
/// the columns as survey_row_float does one row after another: lo and hi
/// bit for bit, poison non-zero in the same columns. Backends supply SIMD
/// implementations (detail::BackendOps::survey_rows) that take the rows' range in
/// registers and touch the columns once; the result cannot differ, since
/// the first least value of a sequence is the first least of its parts'
/// first least values (and likewise for the greatest).
using SurveyRowsFloat = void (*)(const float* first, std::ptrdiff_t row_stride, std::size_t rows, std::size_t nx,
                                 const SurveyColumns& col);

/// The portable SurveyRowsFloat.
inline void survey_rows_float(const float* first, std::ptrdiff_t row_stride, std::size_t rows, std::size_t nx,
                              const SurveyColumns& col) {
  for (std::size_t r = 0; r < rows; ++r) survey_row_float(first + static_cast<std::ptrdiff_t>(r) * row_stride, nx, col);
}

/// A box of nodes, spans inclusive per axis, in a field whose last node
/// along each axis is `last`: one run of active macro cells along x.
struct DifferenceBox {
  std::int64_t lo[3], hi[3];
  std::int64_t last[3];
};

/// Raises maxima[0..2] to the largest |difference| of neighbouring nodes
/// along x, y, z inside `box`, and with `seconds` maxima[3..5] to the
/// largest |second difference| f(i+1) - 2 f(i) + f(i-1) along each axis at
/// the box's nodes that have both neighbours in the field. Node i of row
/// (j, k) is origin[i * sx + j * sy + k * sz].
template <class T, class Stride>
void fold_box_differences(const T* origin, Stride sx, std::ptrdiff_t sy, std::ptrdiff_t sz, const DifferenceBox& box,
                          bool seconds, float* maxima) {
  const auto at = [&](const T* row, std::int64_t i) { return static_cast<float>(row[i * sx]); };
  // The planes just outside the box along z belong to the neighbouring
  // slabs of macro cells, which may not have been checked yet.
  const auto outside = [&](const T* row, std::int64_t i) { return accepted_or_zero(row[i * sx]); };
  const std::int64_t i0 = box.lo[0], i1 = box.hi[0];
  // Second differences along x only where both x neighbours exist.
  const std::int64_t inner0 = std::max<std::int64_t>(i0, 1), inner1 = std::min(i1, box.last[0] - 1);
  float d[6];
  std::copy(maxima, maxima + 6, d);
  for (std::int64_t k = box.lo[2]; k <= box.hi[2]; ++k)
    for (std::int64_t j = box.lo[1]; j <= box.hi[1]; ++j) {
      const T* row = origin + j * sy + k * sz;
      for (std::int64_t i = i0; i < i1; ++i) d[0] = std::max(d[0], std::fabs(at(row, i + 1) - at(row, i)));
      if (j < box.hi[1])
        for (std::int64_t i = i0; i <= i1; ++i) d[1] = std::max(d[1], std::fabs(at(row + sy, i) - at(row, i)));
      if (k < box.hi[2])
        for (std::int64_t i = i0; i <= i1; ++i) d[2] = std::max(d[2], std::fabs(at(row + sz, i) - at(row, i)));
      if (!seconds) continue;
      for (std::int64_t i = inner0; i <= inner1; ++i)
        d[3] = std::max(d[3], std::fabs(at(row, i + 1) - 2.0f * at(row, i) + at(row, i - 1)));
      if (j > 0 && j < box.last[1])
        for (std::int64_t i = i0; i <= i1; ++i)
          d[4] = std::max(d[4], std::fabs(at(row + sy, i) - 2.0f * at(row, i) + at(row - sy, i)));
      if (k > 0 && k < box.last[2]) {
        const bool edge = k == box.lo[2] || k == box.hi[2];
        for (std::int64_t i = i0; i <= i1; ++i) {
          const float above = edge ? outside(row + sz, i) : at(row + sz, i);
          const float below = edge ? outside(row - sz, i) : at(row - sz, i);
          d[5] = std::max(d[5], std::fabs(above - 2.0f * at(row, i) + below));
        }
      }
    }
  std::copy(d, d + 6, maxima);
}

/// fold_box_differences over float nodes with unit x stride. SIMD
/// implementations (detail::BackendOps::box_differences) must agree with it bit for
/// bit; they can, since a maximum does not depend on the order it is taken in.
using BoxDifferencesFloat = void (*)(const float* origin, std::ptrdiff_t sy, std::ptrdiff_t sz,
                                     const DifferenceBox& box, bool seconds, float* maxima);

/// The portable BoxDifferencesFloat.
inline void box_differences_float(const float* origin, std::ptrdiff_t sy, std::ptrdiff_t sz, const DifferenceBox& box,
                                  bool seconds, float* maxima) {
  fold_box_differences(origin, std::integral_constant<std::ptrdiff_t, 1>{}, sy, sz, box, seconds, maxima);
}

/// The block table's macro-cell counts for `field`, its ranges unset
/// (survey_slabs writes every one).
template <class T>
BlockTable unfilled_block_table(const FieldView<T>& field, int block_size) {
  BlockTable table;
  const Dims3 n = field.dims();
  table.block_size = std::max(1, block_size);
  const std::int64_t B = table.block_size;
  for (int axis = 0; axis < 3; ++axis)
    table.cells[axis] = static_cast<int>(std::max<std::int64_t>(1, (n[axis] - 2) / B + 1));
  const std::size_t count = static_cast<std::size_t>(table.cells[0]) * table.cells[1] * table.cells[2];
  table.min.resize(count);
  table.max.resize(count);
  return table;
}

/// Fills `table` (from unfilled_block_table) one slab of macro cells (the
/// planes k0..k1 of macro layer c) at a time, slabs taken by `threads`
/// workers in turn; then calls slab_done(c, worker) on the same thread,
/// while the slab's nodes are still in cache. Throws as build_block_table.
template <class T, class SlabDone>
void survey_slabs(const FieldView<T>& field, BlockTable& table, int threads, SurveyRowsFloat float_rows,
                  const SlabDone& slab_done) {
  (void)float_rows;  // read for float fields only
  const Dims3 n = field.dims();
  const std::int64_t B = table.block_size;
  const int my = table.cells[1], mz = table.cells[2];
  std::atomic<bool> bad{false};
  std::atomic<int> next_slab{0};
  // A slab's planes are read front to back: a slab is contiguous in the
  // common layout, so the reads stream. The rows a macro row spans in a
  // plane (the last is the next one's first) fold element by element into
  // its per-column min / max; the macro cells then take their x-range of
  // columns.
  const auto survey = [&](int worker) {
    const std::size_t nx = static_cast<std::size_t>(n.x);
    // Per macro row b: lo, hi and poison columns, side by side.
    std::vector<float> accumulators(3 * nx * static_cast<std::size_t>(my));
    const auto columns = [&](std::int64_t b) {
      float* lo = accumulators.data() + 3 * nx * static_cast<std::size_t>(b);
      return SurveyColumns{lo, lo + nx, lo + 2 * nx};
    };
    const std::ptrdiff_t sx = field.strides().x, sy = field.strides().y;
    // Folds the rows j0..j1 of plane k into `col`.
    const auto fold = [&](std::int64_t j0, std::int64_t j1, std::int64_t k, const SurveyColumns& col) {
      const T* first = field.first_node() + field.offset(0, j0, k);
      if constexpr (std::is_same_v<T, float>) {
        if (sx == 1 && float_rows != nullptr) {
          float_rows(first, sy, static_cast<std::size_t>(j1 - j0 + 1), nx, col);
          return;
        }
      }
      for (std::int64_t j = j0; j <= j1; ++j) {
        const T* row = first + (j - j0) * sy;
        // A compile-time unit stride lets the common layout vectorise.
        if (sx == 1)
          survey_row(row, std::integral_constant<std::ptrdiff_t, 1>{}, nx, col);
        else
          survey_row(row, sx, nx, col);
      }
    };
    for (int c = next_slab++; c < mz; c = next_slab++) {
      for (std::int64_t b = 0; b < my; ++b) {
        const SurveyColumns col = columns(b);
        std::fill(col.lo, col.lo + nx, std::numeric_limits<float>::infinity());
        std::fill(col.hi, col.hi + nx, -std::numeric_limits<float>::infinity());
        std::fill(col.poison, col.poison + nx, 0.0f);
      }
      const std::int64_t k0 = c * B, k1 = std::min(k0 + B, n.z - 1);
      for (std::int64_t k = k0; k <= k1; ++k)
        for (std::int64_t b = 0; b < my; ++b) fold(b * B, std::min(b * B + B, n.y - 1), k, columns(b));
      for (int b = 0; b < my; ++b) {
        const SurveyColumns col = columns(b);
        for (int a = 0; a < table.cells[0]; ++a) {
          const std::size_t i0 = static_cast<std::size_t>(a * B);
          const std::size_t i1 = std::min(i0 + static_cast<std::size_t>(B), nx - 1);
          float cell_lo = col.lo[i0], cell_hi = col.hi[i0], cell_poison = col.poison[i0];
          for (std::size_t i = i0 + 1; i <= i1; ++i) {
            cell_lo = std::min(cell_lo, col.lo[i]);
            cell_hi = std::max(cell_hi, col.hi[i]);
            cell_poison += col.poison[i];
          }
          table.min[table.index(a, b, c)] = cell_lo;
          table.max[table.index(a, b, c)] = cell_hi;
          // A value float cannot hold, or a spread whose extrapolation leaves it.
          if (cell_poison != 0.0f || !extrapolates_in_float(cell_lo, cell_hi))
            bad.store(true, std::memory_order_relaxed);
        }
      }
      // A slab with a bad cell makes the survey throw: its differences
      // (which overflow float) are not read, nor any slab's after it.
      if (!bad.load(std::memory_order_relaxed)) slab_done(c, worker);
    }
  };
  const int workers = std::max(1, std::min(threads, mz));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(survey, w);
  survey(0);
  for (auto& t : pool) t.join();
  if (bad.load()) throw_first_non_finite(field);
  throw_if_non_finite_ghost_nodes(field);
}

/// Whether some level lies in [lo, hi].
inline bool holds_a_level(float lo, float hi, const float* levels, int level_count) {
  for (int k = 0; k < level_count; ++k)
    if (levels[k] >= lo && levels[k] <= hi) return true;
  return false;
}

/// The runs of consecutive active cells along x in macro layer c, one box of
/// nodes each: neighbouring cells share their face nodes, so a run's nodes
/// are the union of its cells' spans, read row by row in long contiguous
/// spans instead of many short ones. `cells_before` gets the active cells
/// of the boxes before each one.
template <class T>
void append_active_runs(const FieldView<T>& field, const BlockTable& table, const std::uint8_t* active, int c,
                        std::vector<DifferenceBox>& boxes, std::vector<std::size_t>& cells_before,
                        std::size_t& cell_count) {
  const Dims3 n = field.dims();
  const std::int64_t B = table.block_size;
  for (int b = 0; b < table.cells[1]; ++b)
    for (int a = 0; a < table.cells[0];) {
      if (active[table.index(a, b, c)] == 0) {
        ++a;
        continue;
      }
      const int run_begin = a;
      while (a < table.cells[0] && active[table.index(a, b, c)] != 0) ++a;
      const std::int64_t i0 = run_begin * B, j0 = b * B, k0 = c * B;
      boxes.push_back({{i0, j0, k0},
                       {std::min(a * B, n.x - 1), std::min(j0 + B, n.y - 1), std::min(k0 + B, n.z - 1)},
                       {n.x - 1, n.y - 1, n.z - 1}});
      cells_before.push_back(cell_count);
      cell_count += static_cast<std::size_t>(a - run_begin);
    }
}

/// Raises `maxima` (6 floats, as fold_box_differences) over boxes[begin, end).
template <class T>
void fold_boxes(const FieldView<T>& field, const std::vector<DifferenceBox>& boxes, std::size_t begin,
                std::size_t end, bool seconds, BoxDifferencesFloat float_boxes, float* maxima) {
  (void)float_boxes;  // read for float fields only
  const Strides3 s = field.strides();
  for (std::size_t q = begin; q < end; ++q) {
    if constexpr (std::is_same_v<T, float>) {
      if (s.x == 1 && float_boxes != nullptr) {
        float_boxes(field.first_node(), s.y, s.z, boxes[q], seconds, maxima);
        continue;
      }
    }
    if (s.x == 1)
      fold_box_differences(field.first_node(), std::integral_constant<std::ptrdiff_t, 1>{}, s.y, s.z, boxes[q],
                           seconds, maxima);
    else
      fold_box_differences(field.first_node(), s.x, s.y, s.z, boxes[q], seconds, maxima);
  }
}

/// The largest of each of the first `count` maxima over the workers' partial ones.
inline void merge_maxima(const std::vector<std::array<float, 6>>& partial, int first, int count, float* out) {
  for (int q = 0; q < count; ++q) {
    out[q] = 0.0f;
    for (const auto& p : partial) out[q] = std::max(out[q], p[static_cast<std::size_t>(first + q)]);
  }
}

/// Macro cells of `block_size` cells along each axis; a block size at least
/// as large as the field makes a single macro cell (no skipping). Throws
/// InvalidArgument (see throw_first_non_finite) if the field holds a
/// non-finite value: rendering it would be silent garbage.
/// `float_rows` surveys unit-stride float rows (the common layout) if given.
template <class T>
BlockTable build_block_table(const FieldView<T>& field, int block_size, int threads = 1,
                             SurveyRowsFloat float_rows = nullptr) {
  BlockTable table = detail::unfilled_block_table(field, block_size);
  detail::survey_slabs(field, table, threads, float_rows, [](int, int) {});
  return table;
}

/// Which macro cells a ray must march: 1 where some level lies in [min, max]
/// (the trilinear interpolant never leaves its corners' range, so no other
/// cell can hold a crossing).
inline std::vector<std::uint8_t> active_blocks(const BlockTable& table, const float* levels, int level_count) {
  std::vector<std::uint8_t> active(table.size(), 0);
  for (std::size_t m = 0; m < table.size(); ++m)
    active[m] = detail::holds_a_level(table.min[m], table.max[m], levels, level_count) ? 1 : 0;
  return active;
}

struct ActiveGrid;
struct RunQueries;
/// A batched next_active_run (active_run_search.hpp).
using ActiveRunSearch = void (*)(const ActiveGrid& grid, std::size_t count, RunQueries& queries);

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
  /// A bound of |quadratic_correction| over the active cells
  /// (quadratic_correction_bound), how close above or below a level a ray
  /// must pass for a near-miss check; 0: no checks.
  float correction_bound = 0.0f;
  /// Optional (may be null): column_runs() of `active` along
  /// `run_axis` towards `run_sign`: a ray moving that way from an empty
  /// cell leaps to where it leaves that stretch of empty cells of its
  /// column, where the cube of `skip` is at most a cell wide (narrow gaps
  /// between features, along the view).
  const std::uint8_t* column_run = nullptr;
  /// Optional (may be null, and is when column_run is): the same over the
  /// 3x3 columns around each (wide_column_runs): a ray leaps to where it
  /// leaves that stretch of them, a cell further across than its own.
  const std::uint8_t* wide_run = nullptr;
  int run_axis = 2;
  int run_sign = -1;
  /// Optional (may be null): full_distances() of `active`, also in
  /// `skip_words`. The batched (SIMD) search then leaps, inside a run, out
  /// of the cube of active cells within full - 1 of its cell instead of
  /// walking it cell by cell (a volume's shell is tens of cells deep): the
  /// cube's exit is a face time as the cell by cell walk computes it, so
  /// the run ends where next_active_run, which walks runs cell by cell,
  /// ends it. (Leaps in next_active_run itself, one lane, cost more in
  /// mispredicted branches than the steps they saved.)
  const std::uint8_t* full = nullptr;
  /// Optional: `skip` widened to int32 with column_run in bits 8-15,
  /// wide_run in bits 16-23 and full in bits 24-31 (pack_skip_words),
  /// which SIMD traversals gather (Highway gathers no bytes). Needed by
  /// `search_runs`. With `full`, an active cell's bits 8-15 and 16-23 may
  /// hold its active_column_runs instead (its column_run and wide_run are
  /// 0): the batched search then also leaps, inside a run, to where the
  /// ray leaves that stretch of active cells of its column (or of its 3x3
  /// columns), which is again a face time of the cell by cell walk. Across
  /// a shell seen face on (a volume's, tens of cells deep along the view)
  /// that is one or two leaps, where its cubes are a few cells wide.
  const std::int32_t* skip_words = nullptr;
  /// A lattice march's rays have their origins in global grid units: the
  /// block's first node is here (GridAccess::node_offset); 0 otherwise.
  float node_offset[3] = {0, 0, 0};
  /// The isosurface march steps on the global lattice (global_frame.hpp).
  bool lattice = false;
  /// Optional: a batched next_active_run that agrees with it bit for bit
  /// (a SIMD one); find_active_runs() runs it when `skip_words` is set.
  ActiveRunSearch search_runs = nullptr;
};

/// ActiveGrid::skip_words for `count` cells from the byte tables (either
/// run table and `full` may be null: their bits stay 0). `full` is capped
/// at 127 here, so that words stay non-negative. With `full`, the active
/// cells' (skip 0) run bits come from `active_run` and `active_wide`
/// (active_column_runs; null: 0).
inline void pack_skip_words(const std::uint8_t* skip, const std::uint8_t* column_run,
                            const std::uint8_t* wide_run, std::size_t count, std::int32_t* words,
                            const std::uint8_t* full = nullptr, const std::uint8_t* active_run = nullptr,
                            const std::uint8_t* active_wide = nullptr) {
  const auto byte = [](const std::uint8_t* table, std::size_t m) {
    return table != nullptr ? static_cast<std::int32_t>(table[m]) : 0;
  };
  for (std::size_t m = 0; m < count; ++m) {
    const bool active_runs = full != nullptr && skip[m] == 0;
    words[m] = static_cast<std::int32_t>(skip[m]) |
               (active_runs ? byte(active_run, m) : byte(column_run, m)) << 8 |
               (active_runs ? byte(active_wide, m) : byte(wide_run, m)) << 16 |
               (full != nullptr ? static_cast<std::int32_t>(std::min<int>(full[m], 127)) << 24 : 0);
  }
}

/// ActiveGrid::correction_bound from the largest |second differences| along
/// x, y, z over the active cells: |C| <= 1/2 sum w (1 - w) |D_aa| <= 1/8 sum |D_aa|.
inline float quadratic_correction_bound(const float (&second)[3]) {
  return 0.125f * (second[0] + second[1] + second[2]);
}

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
/// `float_boxes` reads unit-stride float fields if given.
template <class T, class Marks>
void active_max_difference(const FieldView<T>& field, const BlockTable& table, const Marks& active,
                           float (&out)[3], int threads = 1, float* second = nullptr,
                           BoxDifferencesFloat float_boxes = nullptr) {
  std::vector<DifferenceBox> boxes;
  std::vector<std::size_t> cells_before;
  std::size_t cell_count = 0;
  for (int c = 0; c < table.cells[2]; ++c)
    detail::append_active_runs(field, table, active.data(), c, boxes, cells_before, cell_count);
  const bool seconds = second != nullptr;
  const std::size_t workers = std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(threads),
                                                                           cell_count / 64 + 1));
  // Worker w takes the boxes that start in its share of the active cells.
  const auto first_box = [&](std::size_t w) {
    return static_cast<std::size_t>(std::lower_bound(cells_before.begin(), cells_before.end(),
                                                     cell_count * w / workers) -
                                    cells_before.begin());
  };
  std::vector<std::array<float, 6>> partial(workers, std::array<float, 6>{});
  const auto scan = [&](std::size_t w) {
    detail::fold_boxes(field, boxes, first_box(w), first_box(w + 1), seconds, float_boxes, partial[w].data());
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(scan, w);
  scan(0);
  for (std::thread& t : pool) t.join();
  detail::merge_maxima(partial, 0, 3, out);
  if (seconds) detail::merge_maxima(partial, 3, 3, second);
}

/// The block survey of a scene's isosurfaces in one pass over the field:
/// the block table (as build_block_table), the macro cells holding one of
/// the levels (as active_blocks), and with `max_difference` (3 floats) the
/// largest neighbour differences over those cells, with `second` also the
/// second differences (both as active_max_difference). Each slab's active
/// cells are read right after its range survey, while its nodes are still
/// in cache.
template <class T, class Marks>
BlockTable survey_active_cells(const FieldView<T>& field, int block_size, const float* levels,
                               int level_count, Marks& active, float* max_difference, float* second = nullptr,
                               int threads = 1, SurveyRowsFloat float_rows = nullptr,
                               BoxDifferencesFloat float_boxes = nullptr) {
  BlockTable table = detail::unfilled_block_table(field, block_size);
  active.resize(table.size());  // every mark is written below, slab by slab
  const std::size_t workers = static_cast<std::size_t>(std::max(1, std::min(threads, table.cells[2])));
  std::vector<std::array<float, 6>> partial(workers, std::array<float, 6>{});
  struct Boxes {
    std::vector<DifferenceBox> boxes;
    std::vector<std::size_t> cells_before;
  };
  std::vector<Boxes> scratch(workers);
  const std::size_t layer = static_cast<std::size_t>(table.cells[0]) * static_cast<std::size_t>(table.cells[1]);
  detail::survey_slabs(field, table, threads, float_rows, [&](int c, int worker) {
    for (std::size_t m = layer * static_cast<std::size_t>(c); m < layer * static_cast<std::size_t>(c + 1); ++m)
      active[m] = detail::holds_a_level(table.min[m], table.max[m], levels, level_count) ? 1 : 0;
    if (max_difference == nullptr) return;
    Boxes& mine = scratch[static_cast<std::size_t>(worker)];
    mine.boxes.clear();
    mine.cells_before.clear();
    std::size_t cell_count = 0;
    detail::append_active_runs(field, table, active.data(), c, mine.boxes, mine.cells_before, cell_count);
    detail::fold_boxes(field, mine.boxes, 0, mine.boxes.size(), second != nullptr, float_boxes,
                       partial[static_cast<std::size_t>(worker)].data());
  });
  if (max_difference == nullptr) return table;
  detail::merge_maxima(partial, 0, 3, max_difference);
  if (second != nullptr) detail::merge_maxima(partial, 3, 3, second);
  return table;
}

/// `d` moved out to at least 1e-30 in magnitude, keeping its sign: the
/// reciprocal of a direction component then stays below 1e30, and face
/// times (at most a grid's extent times that) finite, so a ray nearly along
/// a face raises no overflow; it meets that face at 1e30 per cell rather
/// than later, far beyond any ray's exit.
inline float away_from_zero(float d) {
  constexpr float kSmallest = 1e-30f;
  return std::fabs(d) >= kSmallest ? d : std::copysign(kSmallest, d);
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
    return Axis{oa, da, step != 0 ? 1.0f / away_from_zero(da) : 0.0f, static_cast<float>(step) * B, step,
                cells - 1, stride};
  };
  Axis ax = make_axis(o.x, d.x, grid.cells[0], 1);
  Axis ay = make_axis(o.y, d.y, grid.cells[1], grid.cells[0]);
  Axis az = make_axis(o.z, d.z, grid.cells[2], static_cast<std::ptrdiff_t>(grid.cells[0]) * grid.cells[1]);
  const auto locate_on = [&](Axis& a, float t) {
    // Truncation is floor for p >= 0; a p slightly below 0 clamps to 0 either way.
    const float p = a.o + t * a.d;
    a.cell = std::clamp(static_cast<int>(std::clamp(p * inv_B, -1.0f, 1e9f)), 0, a.last);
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
  const Axis* run_along = grid.run_axis == 0 ? &ax : (grid.run_axis == 1 ? &ay : &az);
  const bool runs_apply = grid.column_run != nullptr && run_along->step == grid.run_sign;
  // Searching. Only cells the ray spends positive length in count: a
  // restart on a face must not reopen the run it just left.
  for (;;) {
    const float t_face = std::min({ax.next, ay.next, az.next});
    if (std::min(t_face, t_exit) > t) {
      if (grid.active[m] != 0) break;
      const int empty = grid.skip != nullptr ? grid.skip[m] : 0;
      const int run = runs_apply ? grid.column_run[m] : 0;
      // Every cell within chessboard distance empty - 1 is inactive: leap
      // to where the ray leaves that cube of cells around this one. (Not at
      // 2: a restart costs more than the cell or two it would save.) Or the
      // run - 1 cells after this one along its column (or its 3x3 columns,
      // `wide`) are: leap to where the ray leaves that stretch, whichever
      // is furthest.
      float t_leap = -kNever;
      if (empty >= 3) {
        const float reach = static_cast<float>(empty - 1);
        t_leap = std::min({leap_end(ax, reach), leap_end(ay, reach), leap_end(az, reach)});
      }
      // Leaving `along` cells beyond its own along the column axis, or
      // `across` cells beside it.
      const auto column_leap_end = [&](int along_cells, float across) {
        const float along = static_cast<float>(along_cells);
        return std::min({leap_end(ax, &ax == run_along ? along : across),
                         leap_end(ay, &ay == run_along ? along : across),
                         leap_end(az, &az == run_along ? along : across)});
      };
      if (run >= 3) {
        const float t_column = column_leap_end(run - 1, 0.0f);
        t_leap = t_leap < t_column ? t_column : t_leap;
      }
      const int wide = runs_apply && grid.wide_run != nullptr ? grid.wide_run[m] : 0;
      if (wide >= 3) {
        const float t_columns = column_leap_end(wide - 1, 1.0f);
        t_leap = t_leap < t_columns ? t_columns : t_leap;
      }
      // (A column the ray leaves by this cell's own faces gives no leap.)
      if ((empty >= 3 || run >= 3 || wide >= 3) && t_leap > t_face) {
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

/// For every macro cell, how many cells from it on along `axis` towards
/// `sign` (+1 or -1) are inactive before an active one or the grid's end,
/// itself included (0 for an active cell), capped at 255.
template <class Marks>
Marks column_runs(const Marks& active, const int cells[3], int axis, int sign) {
  const std::size_t nx = static_cast<std::size_t>(cells[0]), ny = static_cast<std::size_t>(cells[1]);
  const std::size_t nz = static_cast<std::size_t>(cells[2]);
  Marks run(active.size());
  // Each cell's run is the one of the cell ahead of it (towards `sign`)
  // plus one, so the cells ahead go first: along x cell by cell within a
  // row, along y or z whole rows of x at a time (independent lanes, which
  // vectorise; every frame pays for this in the block survey).
  const auto in_order = [&](int a, std::size_t step, std::size_t n) {
    return a == axis && sign > 0 ? n - 1 - step : step;
  };
  const std::ptrdiff_t ahead = axis == 0 ? 0 : sign * static_cast<std::ptrdiff_t>(axis == 1 ? nx : nx * ny);
  for (std::size_t sk = 0; sk < nz; ++sk) {
    const std::size_t k = in_order(2, sk, nz);
    for (std::size_t sj = 0; sj < ny; ++sj) {
      const std::size_t j = in_order(1, sj, ny);
      const std::size_t row = (k * ny + j) * nx;
      const std::uint8_t* VISMO_RESTRICT marks = active.data() + row;
      std::uint8_t* VISMO_RESTRICT out = run.data() + row;
      if (axis == 0) {
        int count = 0;
        for (std::size_t si = 0; si < nx; ++si) {
          const std::size_t i = in_order(0, si, nx);
          count = marks[i] != 0 ? 0 : (count < 255 ? count + 1 : 255);
          out[i] = static_cast<std::uint8_t>(count);
        }
        continue;
      }
      const std::size_t along = axis == 1 ? j : k, last = axis == 1 ? ny - 1 : nz - 1;
      const bool at_end = sign > 0 ? along == last : along == 0;
      if (at_end) {
        for (std::size_t i = 0; i < nx; ++i) out[i] = marks[i] != 0 ? 0 : 1;
        continue;
      }
      const std::uint8_t* VISMO_RESTRICT next = out + ahead;
      for (std::size_t i = 0; i < nx; ++i) {
        const std::uint8_t longer = static_cast<std::uint8_t>(next[i] < 255 ? next[i] + 1 : 255);
        out[i] = marks[i] != 0 ? 0 : longer;
      }
    }
  }
  return run;
}

/// out = `in` grown by one cell both ways along `axis`: each cell ORs its
/// neighbours along it that lie within the grid. One pass, x fastest.
inline void grow_along(const std::uint8_t* VISMO_RESTRICT in, std::uint8_t* VISMO_RESTRICT out,
                       const int cells[3], int axis) {
  const std::size_t nx = static_cast<std::size_t>(cells[0]), ny = static_cast<std::size_t>(cells[1]);
  const std::size_t nz = static_cast<std::size_t>(cells[2]), count = nx * ny * nz;
  if (axis == 0) {
    // The whole block as one line whose neighbours are one apart; then the
    // cells at the ends of rows take their own row's only.
    for (std::size_t m = 1; m + 1 < count; ++m)
      out[m] = static_cast<std::uint8_t>(in[m - 1] | in[m] | in[m + 1]);
    for (std::size_t row = 0; row < count; row += nx) {
      out[row] = nx > 1 ? static_cast<std::uint8_t>(in[row] | in[row + 1]) : in[row];
      out[row + nx - 1] =
          nx > 1 ? static_cast<std::uint8_t>(in[row + nx - 2] | in[row + nx - 1]) : in[row + nx - 1];
    }
    return;
  }
  // Lines of `stride` contiguous cells (a row of x for y, a plane for z),
  // `stride` apart along the axis, in `planes` independent groups (y: one
  // plane per z; z: the whole block).
  const std::size_t stride = axis == 1 ? nx : nx * ny, length = axis == 1 ? ny : nz;
  const std::size_t planes = axis == 1 ? nz : 1, plane_size = nx * ny;
  for (std::size_t c = 0; c < planes; ++c)
    for (std::size_t p = 0; p < length; ++p) {
      const std::uint8_t* VISMO_RESTRICT here = in + c * plane_size + p * stride;
      const std::uint8_t* VISMO_RESTRICT lower = p > 0 ? here - stride : here;
      const std::uint8_t* VISMO_RESTRICT upper = p + 1 < length ? here + stride : here;
      std::uint8_t* VISMO_RESTRICT to = out + c * plane_size + p * stride;
      for (std::size_t a = 0; a < stride; ++a)
        to[a] = static_cast<std::uint8_t>(here[a] | lower[a] | upper[a]);
    }
}

/// The axis and way (+1 or -1) column runs best take for a view looking
/// along `forward` (world) over a grid of `spacing`: the axis it moves along
/// fastest in index space, where most of its rays do too.
struct ColumnDirection {
  int axis = 2;
  int sign = -1;
};
inline ColumnDirection column_direction(Vec3d forward, Vec3d spacing) {
  ColumnDirection c{0, 1};
  double best = -1.0;
  for (int a = 0; a < 3; ++a) {
    const double along = forward[a] / spacing[a];
    if (std::fabs(along) > best) {
      best = std::fabs(along);
      c = {a, along > 0.0 ? 1 : -1};
    }
  }
  return c;
}

/// column_runs of the cells whose 3x3 neighbourhood across `axis` (within
/// the grid) holds no active cell.
template <class Marks>
Marks wide_column_runs(const Marks& active, const int cells[3], int axis, int sign) {
  // The 3x3 neighbourhood across the axis is a grow along each of the other
  // two axes in turn.
  CellMarks across(active.size());
  Marks grown(active.size());
  detail::grow_along(active.data(), across.data(), cells, (axis + 1) % 3);
  detail::grow_along(across.data(), grown.data(), cells, (axis + 2) % 3);
  return column_runs(grown, cells, axis, sign);
}

/// For every active macro cell, how many cells from it on along `axis`
/// towards `sign` are active before an inactive one or the grid's end,
/// itself included (0 for an inactive cell), capped at 255: column_runs of
/// the inactive cells. With `wide`, the same over the 3x3 columns around
/// each cell across `axis`, where a column outside the grid counts as
/// inactive (so that a leap through them never leaves the grid sideways).
template <class Marks>
Marks active_column_runs(const Marks& active, const int cells[3], int axis, int sign, bool wide) {
  Marks inactive(active.size());
  for (std::size_t m = 0; m < active.size(); ++m) inactive[m] = active[m] != 0 ? 0 : 1;
  if (!wide) return column_runs(inactive, cells, axis, sign);
  CellMarks across(active.size());
  Marks grown(active.size());
  detail::grow_along(inactive.data(), across.data(), cells, (axis + 1) % 3);
  detail::grow_along(across.data(), grown.data(), cells, (axis + 2) % 3);
  for (int c = 0; c < cells[2]; ++c)
    for (int b = 0; b < cells[1]; ++b)
      for (int a = 0; a < cells[0]; ++a) {
        const int at[3] = {a, b, c};
        bool border = false;
        for (int k = 1; k < 3; ++k) {
          const int lateral = (axis + k) % 3;
          border = border || at[lateral] == 0 || at[lateral] == cells[lateral] - 1;
        }
        if (border) grown[(static_cast<std::size_t>(c) * cells[1] + b) * cells[0] + a] = 1;
      }
  return column_runs(grown, cells, axis, sign);
}

/// Chessboard (L-infinity) distance, in macro cells, from every macro cell
/// to the nearest active one, capped at `cap` (<= 255); the traversal leaps
/// over that many empty cells at once.
template <class Marks>
Marks skip_distances(const Marks& active, const int cells[3], int cap = 16) {
  const std::size_t count = active.size();
  Marks dist(count);
  CellMarks reach(count), along_x(count), along_xy(count);  // scratch, each written whole before it is read
  for (std::size_t m = 0; m < count; ++m) {
    reach[m] = active[m] != 0 ? 1 : 0;
    dist[m] = active[m] != 0 ? 0 : static_cast<std::uint8_t>(cap);
  }
  // The cells within distance r of an active one are the active cells grown
  // r times by a 3x3x3 cube, and a cube grows axis by axis: each growth is
  // three passes of neighbour ORs over the block (independent lanes:
  // vectorises), cheaper than minimising over offsets row by row. It stops
  // once every cell is reached.
  for (int r = 1; r < cap; ++r) {
    detail::grow_along(reach.data(), along_x.data(), cells, 0);
    detail::grow_along(along_x.data(), along_xy.data(), cells, 1);
    detail::grow_along(along_xy.data(), reach.data(), cells, 2);
    const std::uint8_t distance = static_cast<std::uint8_t>(r);
    std::uint8_t all = 1, any = 0;  // of the cells reached
    // Byte stores may alias anything: restrict-qualified locals keep the
    // vectors' data pointers out of the loop.
    std::uint8_t* VISMO_RESTRICT d = dist.data();
    const std::uint8_t* VISMO_RESTRICT reached = reach.data();
    for (std::size_t m = 0; m < count; ++m) {
      const std::uint8_t reached_now = reached[m] != 0 ? distance : 0xFF;
      d[m] = reached_now < d[m] ? reached_now : d[m];
      all &= reached[m];
      any |= reached[m];
    }
    if (all != 0 || any == 0) break;
  }
  return dist;
}

/// For every active macro cell, the chessboard (L-infinity) distance, in
/// macro cells, to the nearest inactive cell or the outside of the grid,
/// capped at `cap` (<= 127, what pack_skip_words keeps); 0 for inactive
/// cells. A run leaps over the cube of cells within that distance - 1, all
/// active.
template <class Marks>
Marks full_distances(const Marks& active, const int cells[3], int cap = 16) {
  Marks inactive(active.size());
  for (std::size_t m = 0; m < active.size(); ++m) inactive[m] = active[m] != 0 ? 0 : 1;
  Marks full = skip_distances(inactive, cells, cap);
  // The outside counts as inactive: cell i along an axis of n cells is
  // i + 1 and n - i cells from it.
  for (int c = 0; c < cells[2]; ++c)
    for (int b = 0; b < cells[1]; ++b) {
      const int across = std::min({c + 1, cells[2] - c, b + 1, cells[1] - b});
      std::uint8_t* row = full.data() + (static_cast<std::size_t>(c) * cells[1] + b) * cells[0];
      for (int a = 0; a < cells[0]; ++a) {
        const int reach = std::min({across, a + 1, cells[0] - a});
        row[a] = static_cast<std::uint8_t>(std::min<int>(row[a], reach));
      }
    }
  return full;
}

}  // namespace vismo::detail
