// Plain data that the mixed-scene marcher (kernels/volume.hpp) shares with
// its callers: the fields it samples, the transfer function and translucent
// slices in kernel form, in one block's index space.
#pragma once

#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/kernels/march_types.hpp"

namespace vismo::detail {

/// Distinct fields one mixed scene may sample at once (isosurfaces, the
/// volume and translucent slices together).
inline constexpr int kMaxSceneFields = 4;
/// Translucent slices (opacity < 1) a scene may hold at once.
inline constexpr int kMaxTranslucentSlices = 4;
/// Nodes of the tables that resample transfer functions and colormaps.
/// Linear interpolation between them reproduces a piecewise linear function
/// exactly except in the table cells holding one of its stops, where the
/// error is at most |slope change| * h / 4 (h = table span / (size - 1)).
inline constexpr int kValueTableSize = 4096;

/// Floats per node of a ValueTable: red, green, blue and extinction, each
/// as its value at the node and its difference to the next node.
inline constexpr int kValueTableRow = 8;

/// A function of the field value resampled on kValueTableSize equidistant
/// nodes: node k holds the value at lo + k / nodes_per_value. Row k holds
/// every channel's value at node k and its difference to node k + 1 (0 at
/// the last node), so that one lookup fetches all four channels at both
/// ends of a table cell as one contiguous row (kernels/volume.hpp,
/// table_lookup).
struct ValueTable {
  /// size rows of kValueTableRow floats: red, d red, green, d green, blue,
  /// d blue, extinction per unit distance, d extinction (colormaps: 0).
  const float* rows = nullptr;
  int size = 0;
  float lo = 0.0f;
  float nodes_per_value = 1.0f;
};

/// A translucent slice in one block's index space: the plane is
/// dot(normal, p) = offset for index-space p (normal = world normal times
/// spacing, so the distance stays in world units along each axis).
struct SliceParams {
  float normal[3] = {0, 0, 1};
  float offset = 0.0f;
  int field = 0;  ///< index into SceneGrids
  ValueTable colors;
  float opacity = 0.5f;
};

/// Everything the mixed-scene marcher draws.
struct SceneParams {
  /// Isosurfaces, shading and early termination (iso.opaque_threshold).
  IsoParams iso;
  int iso_field[kMaxIsosurfaces] = {};  ///< SceneGrids index of each isosurface's field
  int field_count = 1;
  bool has_volume = false;
  int volume_field = 0;
  ValueTable transfer;
  float inv_unit_distance = 1.0f;  ///< 1 / TransferFunction::unit_distance (world)
  /// VolumeIntegration::preintegrated: segments integrate the transfer
  /// function by `integrals` (same nodes as `transfer`: the running
  /// integrals over the table position, in table cells, of extinction times
  /// red, green and blue, and of extinction, in the channels of red, green,
  /// blue and extinction; in cells rather than in value, so that they stay
  /// within float whatever the values' span), and by the trapezoidal rule
  /// where their ends' values differ by at most preintegration_span.
  /// A segment's value difference is clamped to preintegration_limit
  /// before it is taken to table cells (at most 1e30 cells, beyond which
  /// the mean extinction rounds to nothing anyway), so the product stays
  /// finite.
  bool preintegrated = false;
  ValueTable integrals;
  float preintegration_span = 0.0f;
  float preintegration_limit = 0.0f;
  bool shading = false;            ///< gradient (headlight) shading of volume samples
  int slice_count = 0;
  SliceParams slice[kMaxTranslucentSlices];
  bool jitter = false;
  /// The block has a disjoint GridPlacement and marches the global lattice
  /// (global_frame.hpp; kernels/volume.hpp, scene_step): set per block by
  /// the survey for every scene of a placed block this marcher draws.
  bool lattice = false;
  /// Values outside [volume_lo, volume_hi] have no extinction (the hull of
  /// the transfer function's visible values).
  float volume_lo = 0.0f;
  float volume_hi = 0.0f;
  /// Adaptive stepping (Stepping::adaptive), set per block by the survey
  /// when every bound it needs is finite: lanes leap over samples that
  /// cannot change the image (kernels/volume.hpp, leap_steps).
  bool adaptive = false;
  /// With adaptive stepping, the whole steps past the next one that a lane
  /// may leap where the volume absorbs and no isosurface or slice is within
  /// reach: the volume's own step over the scene's, less one (a scene whose
  /// isosurfaces set the step marches the volume's stretches away from them
  /// at the volume's step); 0: no leap where the volume absorbs.
  float volume_leap_steps = 0.0f;
  /// Per field, the largest |difference| of neighbouring nodes along x, y,
  /// z over the block's active macro cells (active_max_difference).
  float max_difference[kMaxSceneFields][3] = {};
  /// Per isosurface, how close above or below its level a ray must pass for
  /// a near-miss check (HitCorrection::quadratic: the bound of the
  /// correction of its field over the macro cells holding its field's
  /// levels, quadratic_correction_bound); 0: no checks.
  float near_margin[kMaxIsosurfaces] = {};
};

/// The fields a mixed scene samples in one block (same grid, same element type).
template <class T>
struct SceneGrids {
  GridAccess<T> field[kMaxSceneFields];
  int count = 0;
};

/// The first sample's offset, as a fraction of a step, of the ray through
/// `pixel` when jitter is on: a fixed hash, so every run, thread and rank
/// gets the same image.
inline float jitter_fraction(std::int32_t pixel) {
  std::uint32_t h = static_cast<std::uint32_t>(pixel) * 0x9E3779B1u;
  h ^= h >> 16;
  h *= 0x85EBCA6Bu;
  h ^= h >> 13;
  h *= 0xC2B2AE35u;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

}  // namespace vismo::detail
