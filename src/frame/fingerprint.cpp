// The fingerprint of a distributed frame's scene, and the check that every
// rank passed the same.
#include "frame/fingerprint.hpp"

#include <algorithm>
#include <cstring>
#include <optional>
#include <sstream>

#include "vismo/error.hpp"

namespace vismo::detail {
namespace {

// Compares bit patterns so that NaN equals NaN and -0 differs from 0.
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

Fingerprint fingerprint(const Scene& scene, const CompositeOptions& options) {
  Fingerprint f;
  f.add("scene.width", scene.width);
  f.add("scene.height", scene.height);
  f.add("scene.isosurfaces (count)", static_cast<double>(scene.isosurfaces.size()));
  for (std::size_t k = 0; k < scene.isosurfaces.size(); ++k) {
    const Isosurface& s = scene.isosurfaces[k];
    const std::string key = "scene.isosurfaces[" + std::to_string(k) + "]";
    f.add(key + ".level", s.statistic ? 0.0 : s.level);
    f.add(key + ".opacity", s.opacity);
    f.add(key + ".statistic", s.statistic ? 1.0 : 0.0);
    f.add(key + ".statistic.sigmas", s.statistic ? s.statistic->sigmas : 0.0);
  }
  f.add("scene.volume (set)", scene.volume ? 1.0 : 0.0);
  if (scene.volume) {
    const TransferFunction& tf = scene.volume->transfer;
    f.add("scene.volume.shading", scene.volume->shading ? 1.0 : 0.0);
    f.add("scene.volume.transfer.unit_distance", tf.unit_distance);
    f.add("scene.volume.transfer.range_lo", tf.range_lo);
    f.add("scene.volume.transfer.range_hi", tf.range_hi);
    f.add("scene.volume.transfer.extinction (count)", static_cast<double>(tf.extinction.size()));
    for (std::size_t k = 0; k < tf.extinction.size(); ++k) {
      const std::string key = "scene.volume.transfer.extinction[" + std::to_string(k) + "]";
      f.add(key + ".value", tf.extinction[k].value);
      f.add(key + ".extinction", tf.extinction[k].extinction);
    }
  }
  f.add("scene.options.jitter", scene.options.jitter ? 1.0 : 0.0);
  f.add("scene.options.band_rows", scene.options.band_rows);
  f.add("scene.options.fetch_ghost_layers", scene.options.fetch_ghost_layers ? 1.0 : 0.0);
  f.add("scene.options.volume_step", scene.options.volume_step);
  f.add("scene.options.volume_integration", static_cast<double>(scene.options.volume_integration));
  f.add("scene.slices (count)", static_cast<double>(scene.slices.size()));
  for (std::size_t k = 0; k < scene.slices.size(); ++k) {
    const Slice& s = scene.slices[k];
    const std::string key = "scene.slices[" + std::to_string(k) + "]";
    for (int a = 0; a < 3; ++a) f.add(key + ".plane.point", s.plane.point[a]);
    for (int a = 0; a < 3; ++a) f.add(key + ".plane.normal", s.plane.normal[a]);
    f.add(key + ".opacity", s.opacity);
    f.add(key + ".range (set)", s.range ? 1.0 : 0.0);
    f.add(key + ".range.lo", s.range ? s.range->lo : 0.0);
    f.add(key + ".range.hi", s.range ? s.range->hi : 0.0);
    f.add(key + ".colormap (stops)", static_cast<double>(s.colormap.stops().size()));
  }
  f.add("scene.camera (set)", scene.camera ? 1.0 : 0.0);
  if (scene.camera) {
    const Camera& c = *scene.camera;
    for (int a = 0; a < 3; ++a) f.add("scene.camera.eye", c.eye()[a]);
    for (int a = 0; a < 3; ++a) f.add("scene.camera.forward", c.forward()[a]);
    for (int a = 0; a < 3; ++a) f.add("scene.camera.up", c.up()[a]);
    f.add("scene.camera.projection", static_cast<double>(c.projection()));
    f.add("scene.camera.size", c.half_height());
  }
  f.add("composite options.strategy", static_cast<double>(options.strategy));
  f.add("composite options.mode", static_cast<double>(options.mode));
  f.add("composite options.radix_k", options.radix_k);
  f.add("composite options.image_on_every_rank", options.image_on_every_rank ? 1.0 : 0.0);
  return f;
}

void require_same_scene(const Fingerprint& mine, const std::vector<std::vector<double>>& all) {
  std::size_t length = 0;
  for (const auto& f : all) length = std::max(length, f.size());
  const auto at = [](const std::vector<double>& v, std::size_t i) -> std::optional<double> {
    if (i < v.size()) return v[i];
    return std::nullopt;
  };
  const auto same = [](std::optional<double> a, std::optional<double> b) {
    return a.has_value() == b.has_value() && (!a || same_bits(*a, *b));
  };
  const auto text = [](std::optional<double> v) {
    if (!v) return std::string("(absent)");
    std::ostringstream out;
    out.precision(17);
    out << *v;
    return out.str();
  };
  for (std::size_t i = 0; i < length; ++i) {
    std::size_t majority = 0, majority_count = 0;
    for (std::size_t r = 0; r < all.size(); ++r) {
      std::size_t count = 0;
      for (const auto& f : all) count += same(at(f, i), at(all[r], i)) ? 1 : 0;
      if (count > majority_count) {
        majority = r;
        majority_count = count;
      }
    }
    if (majority_count == all.size()) continue;
    const std::optional<double> expected = at(all[majority], i);
    std::string odd;
    std::size_t first_odd = 0, odd_count = 0;
    for (std::size_t r = 0; r < all.size(); ++r) {
      if (same(at(all[r], i), expected)) continue;
      if (odd.empty()) first_odd = r;
      odd += (odd.empty() ? "" : ", ") + std::to_string(r);
      ++odd_count;
    }
    const std::string key = i < mine.keys.size() ? mine.keys[i] : "the scene";
    throw InvalidArgument("render_distributed: " + std::string(odd_count > 1 ? "ranks " : "rank ") + odd + " of " +
                          std::to_string(all.size()) + " has " + key +
                          " = " + text(at(all[first_odd], i)) + " where rank " + std::to_string(majority) +
                          " has " + text(expected) + "; every rank must pass the same scene and composite options");
  }
}

}  // namespace vismo::detail
