// The automatic volume step (RenderOptions::volume_step =
// kAutomaticVolumeStep): per frame, the longest step that keeps a volume
// within the accuracy budget of docs/accuracy.md ("The automatic step"),
// from how many voxels the transfer function's steepest feature spans
// along a ray and how opaque it is.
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

/// The step, in voxels, for a volume of transfer function `tf` whose field
/// changes by at most `gradient` per voxel, with voxels of world length
/// `voxel_length`, pre-integrated or by the trapezoidal rule: the voxels its steepest feature spans (its peak
/// extinction over its steepest slope, in value units, over `gradient`),
/// divided by 1 plus a share of its optical depth across that span (an
/// opaque ray stops inside the feature, where the errors of a whole
/// crossing no longer cancel), within [kSmallestAutomaticStep, 8].
float automatic_volume_step(const TransferFunction& tf, bool preintegrated, double gradient, double voxel_length);

/// The automatic step's floor, in voxels: a steeper feature is stepped at
/// this and drawn less accurately than the budget, rather than at an
/// unbounded cost.
inline constexpr float kSmallestAutomaticStep = 0.25f;

}  // namespace vismo::detail
