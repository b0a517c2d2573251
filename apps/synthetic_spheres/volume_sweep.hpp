// The step/accuracy sweep of volume and mixed scenes: time per image and
// colour difference from a converged reference per step and integration.
#pragma once

#include <vector>

#include "distributed.hpp"
#include "vismo/render.hpp"

namespace vismo::spheres {

/// Renders `scene` at steps 8 down to 0.5 voxels (options.step and
/// volume_step together) with each VolumeIntegration, against a reference
/// at step 1/16 with the trapezoidal rule, and prints a Markdown table: per
/// setting the median time of `repeat` renders (the settings interleaved,
/// each round rendering every setting once, after a warm-up round, so that
/// a shared machine's load falls on all alike), its ratio to the
/// trapezoidal rule at step 1, the samples, the largest and RMS colour
/// difference (of 255 levels) and whether it lies on the Pareto front of
/// time against largest difference. One process only. `steps` (when not
/// empty; kAutomaticVolumeStep for the automatic step) replaces the steps.
void run_volume_sweep(ProcessGroup& group, const std::vector<AnyField>& blocks, Scene scene,
                      const CompositeOptions& composite, int repeat, const std::vector<float>& steps);

}  // namespace vismo::spheres
