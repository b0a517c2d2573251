// The automatic volume step (RenderOptions::volume_step =
// kAutomaticVolumeStep): per frame, the longest step that keeps a volume
// within the accuracy budget of docs/accuracy.md ("The automatic step"),
// from how many voxels the transfer function's steepest feature spans
// along a ray and how opaque it is, and from how fast the colour (and,
// shaded, the shade) changes where a ray ends inside the volume.
#pragma once

#include "vismo/detail/visible_gradient_row.hpp"
#include "vismo/field.hpp"
#include "vismo/scene.hpp"
#include "vismo/transfer_function.hpp"

namespace vismo::detail {

/// The longest gradient of `field` (forward differences from each cell's
/// first node: value units per voxel) over the cells with a value in
/// [lo, hi]; 0 where none has. The same however blocks cut the grid.
/// Cells with a non-finite value are skipped (the survey reports them).
/// Float rows of unit stride go through `rows` (a backend's
/// BackendOps::visible_gradient_row; null: the reference fold), which
/// gives the reference's bits.
double visible_gradient(const AnyField& field, double lo, double hi, int threads, VisibleGradientRowFloat rows);

/// The values where `tf` has extinction: from the first stop to the last
/// (lo > hi when it has none).
void extinction_support(const TransferFunction& tf, double& lo, double& hi);

/// What the automatic step reads besides the transfer function: the
/// field's largest gradient over the visible values (value units per
/// voxel), the voxels' world length, the integration, and with shading the
/// shade's largest change per voxel (the diffuse light times the normals'
/// turn across a cell, visible_normal_turn; 0 unshaded).
struct AutomaticStepInputs {
  double gradient = 0.0;
  double voxel_length = 0.0;
  bool preintegrated = false;
  double shade_change = 0.0;
};

/// The step, in voxels, for a volume of transfer function `tf` (docs/accuracy.md,
/// "The automatic step"), the shortest of: the voxels its steepest extinction
/// feature spans (its peak over its steepest slope, in value units, over the
/// gradient), divided by 1 plus a share of its optical depth across that span
/// (an opaque ray stops inside the feature, where the errors of a whole
/// crossing no longer cancel); the step whose colour error where a ray ends
/// inside the volume (the colormap's steepest slope over the visible values
/// times the gradient, plus the shade's change, per voxel, times a share of
/// one step's optical depth) stays within kColourErrorBudget. Within
/// [kSmallestAutomaticStep, 8].
float automatic_volume_step(const TransferFunction& tf, const AutomaticStepInputs& in);

/// The colour error (of 1) the automatic step allows where a ray ends
/// inside the volume.
inline constexpr double kColourErrorBudget = 0.75 / 255.0;

/// The automatic step's floor, in voxels: a steeper feature is stepped at
/// this and drawn less accurately than the budget, rather than at an
/// unbounded cost.
inline constexpr float kSmallestAutomaticStep = 0.25f;

}  // namespace vismo::detail
