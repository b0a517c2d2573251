// The automatic step's rule alone (src/frame/volume_step.cpp): its colour
// term reads the colormap over the values with extinction and the optical
// depth of one step, and shaded the shade's change too.
#include <gtest/gtest.h>

#include <vector>

#include "frame/volume_step.hpp"

namespace {

using vismo::detail::automatic_volume_step;
using vismo::detail::AutomaticStepInputs;

// A Gaussian bump around 1 (width 0.4) under two colours over 1 +- range/2.
vismo::TransferFunction bump(double peak, double range) {
  const vismo::Colormap colors({{0.0, {0.9f, 0.5f, 0.2f}}, {1.0, {0.2f, 0.6f, 1.0f}}});
  return vismo::TransferFunction::gaussian(1.0, 0.4, peak, colors, 1.0 - range / 2, 1.0 + range / 2);
}

vismo::TransferFunction one_colour(vismo::TransferFunction tf) {
  tf.colormap = vismo::Colormap(std::vector<vismo::ColorStop>{{0.0, {0.5f, 0.5f, 0.5f}}});
  return tf;
}

// A field of gradient 1/30 per voxel, 96 voxels to the unit length.
constexpr AutomaticStepInputs kInputs{1.0 / 30, 1.0 / 96, false, 0.0};

TEST(AutomaticVolumeStepRule, NarrowerColoursShortenAnOpaqueBumpsStep) {
  EXPECT_LT(automatic_volume_step(bump(60, 0.4), kInputs), automatic_volume_step(bump(60, 3.2), kInputs));
  EXPECT_LT(automatic_volume_step(bump(60, 3.2), kInputs), automatic_volume_step(one_colour(bump(60, 3.2)), kInputs));
}

// Of two bumps under the same colours, the less opaque one's steps have the
// smaller optical depth, so the colour term lets it step farther.
TEST(AutomaticVolumeStepRule, TheStepsOpticalDepthBoundsIt) {
  EXPECT_LT(automatic_volume_step(bump(60, 0.4), kInputs), automatic_volume_step(bump(6, 0.4), kInputs));
}

// Colours that change only beyond the values with extinction (1 +- 1.6)
// leave the step to the extinction.
TEST(AutomaticVolumeStepRule, ColoursBeyondTheVisibleValuesDoNotCount) {
  vismo::TransferFunction tf = bump(60, 3.2);
  tf.colormap = vismo::Colormap({{0.0, {0.5f, 0.5f, 0.5f}}, {0.5, {0.5f, 0.5f, 0.5f}}, {1.0, {1, 1, 1}}});
  tf.range_lo = -1.0, tf.range_hi = 6.0;  // the colours change over 2.5 .. 6
  EXPECT_EQ(automatic_volume_step(tf, kInputs), automatic_volume_step(one_colour(tf), kInputs));
}

// Shaded, the shade's change per voxel adds to the colour's: a translucent
// bump under wide colours, which the extinction bounds unshaded, is stepped
// closer the faster the normals turn.
TEST(AutomaticVolumeStepRule, TheShadesChangeShortensTheStep) {
  AutomaticStepInputs in = kInputs;
  const float unshaded = automatic_volume_step(bump(6, 3.2), in);
  in.shade_change = 0.5;
  const float shaded = automatic_volume_step(bump(6, 3.2), in);
  EXPECT_LT(shaded, unshaded);
  in.shade_change = 1.0;
  EXPECT_LT(automatic_volume_step(bump(6, 3.2), in), shaded);
}

}  // namespace
