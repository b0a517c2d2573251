// Every check of a frame's scene and blocks, made once, by the plan.
#include "frame/validation.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <variant>

#include "mixed_scene.hpp"
#include "require.hpp"
#include "vismo/detail/common_grid.hpp"
#include "vismo/detail/float_bits.hpp"
#include "vismo/detail/scene_settings.hpp"
#include "vismo/error.hpp"
#include "vismo/field_set.hpp"
#include "vismo/detail/kernels/scene_types.hpp"

namespace vismo {
namespace detail {
namespace {

// A ray of a few thousand voxels takes a few million steps at the smallest
// step, and stays far from steps that float positions cannot advance by.
constexpr float kSmallestStep = 1.0f / 1024.0f;

// The image, the isosurfaces, the options and the lighting.
void validate_scene(const Scene& scene) {
  require(scene.width > 0 && scene.height > 0,
          "scene.width/height: image size must be positive, got " + std::to_string(scene.width) + "x" +
              std::to_string(scene.height));
  require(static_cast<int>(scene.isosurfaces.size()) <= kMaxIsosurfaces,
          "scene.isosurfaces: at most " + std::to_string(kMaxIsosurfaces) + " per scene");
  for (std::size_t k = 0; k < scene.isosurfaces.size(); ++k) {
    const Isosurface& s = scene.isosurfaces[k];
    const std::string key = "scene.isosurfaces[" + std::to_string(k) + "]";
    // Levels are marched in float: one beyond it would become an infinity
    // (FE_OVERFLOW in a host that traps it), and no node float holds lies there.
    require(holds_in_float(s.level), key + ".level must be finite and within float's range (|level| <= 3.4e38)");
    require(std::isfinite(s.opacity) && s.opacity >= 0.0f && s.opacity <= 1.0f, key + ".opacity must lie in [0, 1]");
    for (float c : {s.color.r, s.color.g, s.color.b})
      require(std::isfinite(c) && c >= 0.0f && c <= 1e15f, key + ".color: each channel must lie in [0, 1e15]");
  }
  const RenderOptions& o = scene.options;
  require(std::isfinite(o.step) && o.step >= kSmallestStep && o.step <= 8.0f,
          "options.step must lie in [1/1024, 8] voxels (the smallest step that works is 1/1024 = 0.0009765625)");
  require(o.volume_step == kAutomaticVolumeStep ||
              (std::isfinite(o.volume_step) && o.volume_step >= kSmallestStep && o.volume_step <= 8.0f),
          "options.volume_step must lie in [1/1024, 8] voxels (the smallest step that works is 1/1024 = 0.0009765625), "
          "or be 0 (kAutomaticVolumeStep: chosen per frame)");
  require(o.refine_iterations >= 0 && o.refine_iterations <= 16, "options.refine_iterations must lie in [0, 16]");
  require(std::isfinite(o.opaque_threshold) && o.opaque_threshold > 0.0f && o.opaque_threshold <= 1.0f, "options.opaque_threshold must lie in (0, 1]");
  require(o.threads >= 0 && o.threads <= 4096, "options.threads must lie in [0, 4096]");
  require(o.block_size == kAutomaticBlockSize || (o.block_size >= 0 && o.block_size <= 1024),
          "options.block_size must lie in [0, 1024] cells, or be kAutomaticBlockSize (-1)");
  require(o.band_rows >= 0 && o.band_rows <= 65536, "options.band_rows must lie in [0, 65536] rows");
  // Colours and lighting multiply each other and sums of samples: bounded
  // far below float's maximum so no product or sum can overflow.
  constexpr float kLargestTerm = 1e15f;
  // isfinite first: comparing a NaN raises FE_INVALID in a host that traps it.
  const auto term = [&](float v) { return std::isfinite(v) && v >= 0.0f && v <= kLargestTerm; };
  require(term(scene.lighting.ambient) && term(scene.lighting.diffuse),
          "scene.lighting.ambient/diffuse must lie in [0, 1e15]");
  require(term(scene.background.r) && term(scene.background.g) && term(scene.background.b),
          "scene.background: each channel must lie in [0, 1e15]");
}

// Opaque slices (translucent ones: validate_volume_and_slices).
void validate_slices(const Scene& scene) {
  for (std::size_t k = 0; k < scene.slices.size(); ++k) {
    const Slice& s = scene.slices[k];
    const std::string key = "scene.slices[" + std::to_string(k) + "]";
    require(is_finite(s.plane.point), key + ".plane.point must be finite");
    require(is_finite(s.plane.normal) && (s.plane.normal.x != 0.0 || s.plane.normal.y != 0.0 || s.plane.normal.z != 0.0),
            key + ".plane.normal must be finite and non-zero");
    require(s.opacity >= 0.0f && s.opacity <= 1.0f, key + ".opacity must lie in [0, 1]");
    if (s.range)
      require(std::isfinite(s.range->lo) && std::isfinite(s.range->hi) && s.range->lo <= s.range->hi,
              key + ".range must be finite with lo <= hi");
  }
}

// The volume and the translucent slices the mixed-scene marcher meets.
void validate_volume_and_slices(const Scene& scene) {
  int translucent_count = 0;
  for (std::size_t k = 0; k < scene.slices.size(); ++k) {
    const Slice& s = scene.slices[k];
    const std::string key = "scene.slices[" + std::to_string(k) + "]";
    require(s.opacity >= 0.0f && s.opacity <= 1.0f, key + ".opacity must lie in [0, 1]");
    if (!translucent(s)) continue;
    ++translucent_count;
    const Vec3d n = s.plane.normal, p = s.plane.point;
    require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z), key + ".plane.point must be finite");
    require(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) && length(n) > 0.0,
            key + ".plane.normal must be finite and non-zero");
    // Its colour table starts at lo in float (the field's values are floats).
    if (s.range)
      require(holds_in_float(s.range->lo) && holds_in_float(s.range->hi) && s.range->lo <= s.range->hi,
              key + ".range must be finite, within float's range (|lo|, |hi| <= 3.4e38), with lo <= hi");
  }
  require(translucent_count <= kMaxTranslucentSlices,
          "scene.slices: at most " + std::to_string(kMaxTranslucentSlices) + " translucent slices (opacity < 1)");
  if (!scene.volume) return;
  const TransferFunction& tf = scene.volume->transfer;
  const std::string key = "scene.volume.transfer";
  require(std::isfinite(tf.unit_distance) && tf.unit_distance >= 1e-15 && tf.unit_distance <= 1e15, key + ".unit_distance must lie in [1e-15, 1e15]");
  require(std::isfinite(tf.range_lo) && std::isfinite(tf.range_hi) && tf.range_lo < tf.range_hi,
          key + ".range_lo/range_hi must be finite with range_lo < range_hi");
  for (std::size_t k = 0; k < tf.extinction.size(); ++k) {
    const ExtinctionStop& s = tf.extinction[k];
    const std::string stop = key + ".extinction[" + std::to_string(k) + "]";
    // The value table starts at the first stop's value in float.
    require(holds_in_float(s.value), stop + ".value must be finite and within float's range (|value| <= 3.4e38)");
    // Held in float and multiplied by colours, segment lengths and
    // 1 / unit_distance: each factor at most 1e15 keeps every product finite
    // (a segment at an optical depth of 1e15 is opaque to float anyway).
    require(std::isfinite(s.extinction) && s.extinction >= 0.0 && s.extinction <= 1e15, stop + ".extinction must lie in [0, 1e15]");
    require(k == 0 || s.value >= tf.extinction[k - 1].value, stop + ".value must not be below the stop before it");
  }
  if (!tf.extinction.empty())
    // The value table's nodes per unit value, 255 / span, is held in float.
    require(tf.extinction.back().value - tf.extinction.front().value >= kSmallestTableSpan,
            key + ".extinction: the stops must span a value range of at least 1e-30 (last value above the first)");
  require(scene.options.refinement != HitRefinement::exact,
          "options.refinement: exact is for isosurface-only scenes; a volume marches with fixed steps");
}

// HitArithmetic::float64 applies to opaque isosurfaces of one field only.
void validate_hit_arithmetic(const Scene& scene) {
  const HitArithmetic arithmetic = scene.options.hit_arithmetic;
  require(arithmetic == HitArithmetic::float32 || arithmetic == HitArithmetic::float64,
          "options.hit_arithmetic must be float32 or float64");
  if (arithmetic == HitArithmetic::float32) return;
  const std::string why =
      "options.hit_arithmetic: float64 re-solves the first hit of opaque isosurfaces only; ";
  require(!scene.volume, why + "scene.volume blends a volume in (use float32)");
  for (std::size_t k = 0; k < scene.slices.size(); ++k)
    require(scene.slices[k].opacity >= 1.0f,
            why + "scene.slices[" + std::to_string(k) + "] is translucent (use float32)");
  for (std::size_t k = 0; k < scene.isosurfaces.size(); ++k) {
    const Isosurface& s = scene.isosurfaces[k];
    const std::string key = "scene.isosurfaces[" + std::to_string(k) + "]";
    require(s.opacity >= 1.0f, why + key + " is translucent (use float32)");
    require(s.field == scene.isosurfaces.front().field,
            why + key + " names another field than scene.isosurfaces[0] (use float32)");
  }
}

}  // namespace

void validate_scene_settings(const Scene& scene) {
  validate_scene(scene);
  validate_slices(scene);
  validate_volume_and_slices(scene);
  validate_hit_arithmetic(scene);
}

void validate_frame(const Scene& scene, const std::vector<FieldSet>& blocks) {
  validate_scene_settings(scene);
  require(!blocks.empty(), "render: no blocks to render");
  for (const FieldSet& set : blocks) require_common_grid(set);
}

}  // namespace detail
}  // namespace vismo
