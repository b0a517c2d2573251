// The scalar lane-ops policy: one lane, plain C++ arithmetic. It is the
// reference every other backend is tested against, and, with long batches
// and VISMO_IVDEP loops, the shape the NEC compiler vectorises (backends/ve/).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "vismo/detail/float_bits.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/macros.hpp"

namespace vismo::detail {

/// The operations a kernel may use on lanes. A backend supplies the same
/// names over its own vector types (see backends/highway/lane_ops-inl.h).
struct ScalarLaneOps {
  static constexpr std::size_t kLanes = 1;
  using F = float;         ///< a vector of floats
  using I = std::int32_t;  ///< a vector of int32
  using M = bool;          ///< a lane mask

  static VISMO_INLINE F load(const float* p) { return *p; }
  static VISMO_INLINE I load(const std::int32_t* p) { return *p; }
  static VISMO_INLINE void store(F v, float* p) { *p = v; }
  static VISMO_INLINE void store(I v, std::int32_t* p) { *p = v; }
  static VISMO_INLINE F set(float v) { return v; }
  static VISMO_INLINE I set_int(std::int32_t v) { return v; }

  static VISMO_INLINE F mul_add(F a, F b, F c) { return a * b + c; }
  // Quiet comparisons (std::isless, ...): false for NaN like < and >, but
  // without raising FE_INVALID, which x86's ordered compares do for any NaN
  // (lanes carry NaN on purpose: a fresh lane's previous sample).
  static VISMO_INLINE F min(F a, F b) { return std::isless(b, a) ? b : a; }
  static VISMO_INLINE F max(F a, F b) { return std::isless(a, b) ? b : a; }
  static VISMO_INLINE F floor(F a) { return std::floor(a); }
  static VISMO_INLINE F abs(F a) { return std::fabs(a); }
  static VISMO_INLINE F sqrt(F a) { return std::sqrt(a); }
  /// exp(a) - 1, accurate near 0 (opacity of a thin segment: -expm1(-tau)).
  static VISMO_INLINE F expm1(F a) { return std::expm1(a); }
  /// Exact for the integral values in int32 range that kernels pass.
  static VISMO_INLINE I to_int(F a) { return static_cast<I>(a); }

  static VISMO_INLINE M lt(F a, F b) { return std::isless(a, b); }
  static VISMO_INLINE M le(F a, F b) { return std::islessequal(a, b); }
  static VISMO_INLINE M gt(F a, F b) { return std::isgreater(a, b); }
  static VISMO_INLINE M ge(F a, F b) { return std::isgreaterequal(a, b); }
  static VISMO_INLINE M ne(F a, F b) { return a != b; }
  static VISMO_INLINE M mask_and(M a, M b) { return a && b; }
  static VISMO_INLINE M mask_or(M a, M b) { return a || b; }
  static VISMO_INLINE M mask_not(M a) { return !a; }
  static VISMO_INLINE M mask_false() { return false; }
  /// Lanes [0, n) of the vector starting at lane 0.
  static VISMO_INLINE M first_n(std::size_t n) { return n > 0; }
  static VISMO_INLINE std::size_t count_true(M m) { return m ? 1 : 0; }
  /// Writes the indices first_index + k of the lanes k set in m, ascending,
  /// to out; returns how many. May write up to kLanes entries.
  static VISMO_INLINE std::size_t store_lane_indices(M m, std::int32_t first_index, std::int32_t* out) {
    *out = first_index;
    return m ? 1 : 0;
  }
  static VISMO_INLINE F select(M m, F yes, F no) { return m ? yes : no; }
  /// Lanes whose magnitude is at most `bound` (>= 0), tested on the bits:
  /// NaN and infinity are not, and nothing raises.
  static VISMO_INLINE M within_magnitude(F v, float bound) { return within_magnitude_bits(v, bound); }

  /// base[index] converted to float (fields may be double).
  template <class T>
  static VISMO_INLINE F gather(const T* base, I index) {
    return static_cast<F>(base[index]);
  }
  /// Row `row` of a table of rows of 8 floats, as 4 pairs: pair p's first
  /// float (2p) in even[p], its second (2p + 1) in odd[p].
  static VISMO_INLINE void gather_row_pairs(const float* rows, I row, F (&even)[4], F (&odd)[4]) {
    const float* r = rows + 8 * static_cast<std::ptrdiff_t>(row);
    for (int p = 0; p < 4; ++p) {
      even[p] = r[2 * p];
      odd[p] = r[2 * p + 1];
    }
  }
  /// The field at the 8 corners of each lane's cell (x bit 0, y bit 1, z bit
  /// 2 of the corner number); `index` is the offset of corner 0.
  template <class T>
  static VISMO_INLINE void gather_corners(const GridAccess<T>& g, I index, F (&corner)[8]) {
    for (int c = 0; c < 8; ++c) corner[c] = gather(g.corner[c], index);
  }

  /// Removes a batch's finished lanes, keeping the order of the others
  /// (dynamic loop reconstruction); returns how many were removed.
  template <class Batch>
  static std::size_t remove_finished(Batch& b) {
    return b.remove_finished();
  }
};

}  // namespace vismo::detail
