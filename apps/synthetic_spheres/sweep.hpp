// The speed/accuracy sweep: renders one scene over a grid of ray-caster
// settings and prints, per setting, time per image beside its errors.
#pragma once

#include <vector>

#include "spheres.hpp"
#include "vismo/render.hpp"

namespace vismo::spheres {

/// Prints a Markdown table (one row per setting, one knob varied at a time
/// around scene.options) and the Pareto front of time against depth error.
/// Each time is the median of `repeat` renders after a warm-up.
void run_sweep(const std::vector<AnyField>& blocks, const Scene& scene, const Params& params, int repeat);

}  // namespace vismo::spheres
