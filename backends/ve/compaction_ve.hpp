// Dynamic loop reconstruction as two long loops the NEC compiler vectorises:
// a compress of the live lane numbers, then one indexed copy per field.
#pragma once

#include <cstddef>
#include <cstdint>

#include "vismo/detail/macros.hpp"
#include "vismo/detail/ray_batch.hpp"

namespace vismo::detail::ve {

/// RayBatch::remove_finished() with the loops in the shape of the paper's
/// section 2.1.2 step 3: same result, lanes [0, size) in order.
/// Batch: RayBatch<N> or a batch extending it (SceneBatch<N>).
template <class Batch>
std::size_t remove_finished_long_loops(Batch& b) {
  std::int32_t source[Batch::kPadded];
  std::size_t kept = 0;
  // The conditional append is the compress idiom ("list vector") that the
  // NEC compiler turns into a vector compress instruction.
  for (std::size_t i = 0; i < b.size; ++i)
    if (b.state[i] == kLaneLive) source[kept++] = static_cast<std::int32_t>(i);
  const std::size_t removed = b.size - kept;
  if (removed == 0) return 0;
  b.for_each_field([&](auto* field) {
    // source[j] >= j and increases: each lane is read before any write can
    // reach it, so the copy has no dependence a vector gather could break.
    VISMO_IVDEP
    for (std::size_t j = 0; j < kept; ++j) field[j] = field[source[j]];
  });
  b.size = kept;
  return removed;
}

}  // namespace vismo::detail::ve
