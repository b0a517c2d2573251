// The one march loop of every scene (the paper's section 2.1.2 steps 2 and
// 3): a batch marches a tile's queue, hands its live lanes over to the next
// tile's queue and is compacted as lanes finish. What a step does to the
// lanes (isosurface crossings, a mixed scene's volume, slices and surfaces)
// is the `Steps` policy, separate from this traversal (per-target header:
// see kernel_namespace.hpp).
#if defined(VISMO_KERNELS_MARCH_LOOP_HPP_) == defined(VISMO_TARGET_TOGGLE)
#ifdef VISMO_KERNELS_MARCH_LOOP_HPP_
#undef VISMO_KERNELS_MARCH_LOOP_HPP_
#else
#define VISMO_KERNELS_MARCH_LOOP_HPP_
#endif

#include <cstddef>
#include <cstdint>

#include "vismo/detail/kernels/kernel_namespace.hpp"
#include "vismo/detail/kernels/march_types.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "vismo/detail/ticks.hpp"

VISMO_KERNEL_BEGIN

/// Marches the rays of `queue` from `next` on through one block with batch
/// `b` (which may still hold live lanes from the previous queue of this
/// block). Without `drain`, returns as soon as the queue is used up and the
/// batch has room, handing back only live lanes for the caller's next
/// queue; with `drain`, returns when every ray has finished. Compaction
/// (the paper's dynamic loop reconstruction: O::remove_finished, then the
/// batch's refill) runs once at least capacity/16 lanes finished, or all
/// live ones.
///
/// `steps` does one step of every lane and resolves its events:
///   void start(Batch&)                    before the first refill
///   std::uint64_t samples_per_lane_step() samples a live lane's step takes
///   std::size_t step(Batch&, MarchCounters&)  returns the lanes finished
template <class O, class Steps, class Batch>
void march_block(Steps& steps, const ::vismo::detail::RayQueue& queue, std::size_t& next, Batch& b, bool drain,
                 ::vismo::detail::MarchCounters& counters) noexcept {
  const std::size_t capacity = b.capacity;
  const std::size_t compact_at = capacity / 16 > 0 ? capacity / 16 : 1;
  steps.start(b);
  {
    const std::uint64_t t0 = ::vismo::detail::ticks();
    b.refill(queue, next);
    counters.compaction_ticks += ::vismo::detail::ticks() - t0;
  }
  std::size_t finished = 0;  // finished lanes still occupying the batch
  while (b.size > 0) {
    if (!drain && next == queue.size() && (b.size < capacity || finished > 0)) {
      // Hand the lanes back for the caller's next queue, finished ones removed.
      if (finished > 0) {
        const std::uint64_t t0 = ::vismo::detail::ticks();
        O::remove_finished(b);
        counters.compaction_ticks += ::vismo::detail::ticks() - t0;
        ++counters.compactions;
      }
      return;
    }
    ++counters.batch_steps;
    counters.lane_steps += b.size - finished;
    counters.samples += (b.size - finished) * steps.samples_per_lane_step();
    finished += steps.step(b, counters);
    if (finished >= compact_at || (finished > 0 && finished == b.size)) {
      const std::uint64_t t0 = ::vismo::detail::ticks();
      O::remove_finished(b);
      b.refill(queue, next);
      counters.compaction_ticks += ::vismo::detail::ticks() - t0;
      ++counters.compactions;
      finished = 0;
    }
  }
}

VISMO_KERNEL_END

#endif  // per-target include guard
