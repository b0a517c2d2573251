// WalkCounters: the work of the batched searches for runs of active macro
// cells, counted for RenderStats (counted work compares across runs on a
// machine whose speed drifts).
#pragma once

#include <cstdint>

namespace vismo {

/// What the batched searches cost, for RenderStats: the queries asked and,
/// from a SIMD search, the vector steps of its walk and the live lanes
/// summed over them (vector_steps * lanes - lane_steps is lockstep waste).
/// The scalar reference search adds no steps.
struct WalkCounters {
  std::uint64_t queries = 0;
  std::uint64_t vector_steps = 0;
  std::uint64_t lane_steps = 0;

  void add(const WalkCounters& o) {
    queries += o.queries;
    vector_steps += o.vector_steps;
    lane_steps += o.lane_steps;
  }
};

}  // namespace vismo
