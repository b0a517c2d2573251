// VeLaneOps: one lane per loop iteration, like ScalarLaneOps, with masks as
// 0/1 integers so that the batch loops (N = 256) have branch-free bodies the
// NEC compiler vectorises as long vector loops (the paper's section 2.1.2).
#pragma once

#include <cstddef>
#include <cstdint>

#include "backends/ve/compaction_ve.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"
#include "vismo/detail/macros.hpp"

namespace vismo::detail::ve {

/// Arithmetic, loads and gathers as ScalarLaneOps; masks and compaction
/// in the vectoriser's preferred form.
struct VeLaneOps : ScalarLaneOps {
  using M = std::int32_t;  ///< 0 or 1; combined with & and |, not && and ||

  // NaN lanes (a fresh lane's previous sample) must raise no FE_INVALID.
  // Vectorised for SSE, <, <= and even std::isless become its signalling
  // compares, which raise it for any NaN; so the compares see NaN-free
  // copies (NaN read as 0) and a quiet == (false for NaN) clears those
  // lanes: the same masks as IEEE comparisons.
  static VISMO_INLINE F tame(F v) { return v == v ? v : 0.0f; }
  static VISMO_INLINE M ordered(F a, F b) { return static_cast<M>(a == a) & static_cast<M>(b == b); }
  static VISMO_INLINE M lt(F a, F b) { return ordered(a, b) & static_cast<M>(tame(a) < tame(b)); }
  static VISMO_INLINE M le(F a, F b) { return ordered(a, b) & static_cast<M>(tame(a) <= tame(b)); }
  static VISMO_INLINE M gt(F a, F b) { return ordered(a, b) & static_cast<M>(tame(a) > tame(b)); }
  static VISMO_INLINE M ge(F a, F b) { return ordered(a, b) & static_cast<M>(tame(a) >= tame(b)); }
  static VISMO_INLINE F min(F a, F b) { return lt(b, a) != 0 ? b : a; }
  static VISMO_INLINE F max(F a, F b) { return lt(a, b) != 0 ? b : a; }
  static VISMO_INLINE M ne(F a, F b) { return a != b; }
  static VISMO_INLINE M mask_and(M a, M b) { return a & b; }
  static VISMO_INLINE M mask_or(M a, M b) { return a | b; }
  static VISMO_INLINE M mask_not(M a) { return a ^ 1; }
  static VISMO_INLINE M mask_false() { return 0; }
  static VISMO_INLINE M first_n(std::size_t n) { return n > 0; }
  static VISMO_INLINE std::size_t count_true(M m) { return static_cast<std::size_t>(m); }
  static VISMO_INLINE void store_mask(M m, std::int32_t* p) { *p = m; }
  /// The event list: writes first_index unconditionally and advances by the
  /// mask, a compress the NEC compiler turns into its vector compress.
  static VISMO_INLINE std::size_t store_lane_indices(M m, std::int32_t first_index, std::int32_t* out) {
    *out = first_index;
    return static_cast<std::size_t>(m != 0);
  }
  static VISMO_INLINE F select(M m, F yes, F no) { return m != 0 ? yes : no; }
  static VISMO_INLINE M within_magnitude(F v, float bound) {
    return static_cast<M>(within_magnitude_bits(v, bound));
  }

  template <class Batch>
  static std::size_t remove_finished(Batch& b) {
    return remove_finished_long_loops(b);
  }
};

}  // namespace vismo::detail::ve
