// A global analytic field cut into blocks the way simulations hold them:
// each block owns disjoint nodes (uneven splits along any axes) and keeps
// ghost layers (widths per side) filled from the global field, with periodic
// axes wrapping; and the one-process reference over the assembled grid.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "vismo/detail/ray_queue.hpp"
#include "vismo/vismo.hpp"

namespace vismo::testing {

/// A cut of one axis: owned node ranges [begin[p], begin[p + 1]).
using AxisCuts = std::vector<int>;

/// `parts` ranges over `nodes` nodes, the first ones one node longer when
/// the split is uneven (97 over 3: 33, 32, 32).
inline AxisCuts even_cuts(int nodes, int parts) {
  AxisCuts begin{0};
  for (int p = 0; p < parts; ++p) begin.push_back(begin.back() + nodes / parts + (p < nodes % parts ? 1 : 0));
  return begin;
}

/// How the blocks are cut and what they keep.
struct BlockShape {
  std::array<AxisCuts, 3> cuts;
  GhostWidths ghosts;
  std::array<bool, 3> periodic{false, false, false};
  Centring centring = Centring::node;
};

/// Nodes n[a] on [0, 2] x [0, 1] x [0, 1] (spacing from the node count; a
/// periodic axis has period n * spacing): min over a few spheres of
/// |p - c| / r, with periodic images on periodic axes, so level 1 is their
/// union, crossing block faces and the periodic faces.
class DecomposedField {
 public:
  DecomposedField(std::array<int, 3> nodes, const BlockShape& shape) : n_(nodes), shape_(shape) {
    for (int a = 0; a < 3; ++a) {
      const double extent = a == 0 ? 2.0 : 1.0;
      h_[a] = extent / (shape.periodic[a] ? n_[a] : n_[a] - 1);
    }
    // The reference holds the whole grid with the blocks' widest ghosts.
    int pad = 0;
    for (int a = 0; a < 3; ++a) pad = std::max({pad, shape.ghosts.lo[a], shape.ghosts.hi[a]});
    GhostWidths whole;
    for (int a = 0; a < 3; ++a) whole.lo[a] = whole.hi[a] = pad;
    std::array<int, 3> lo{0, 0, 0};
    std::array<int, 3> count = n_;
    reference_ = make_block(lo, count, whole, "assembled");
    const auto& c = shape.cuts;
    for (std::size_t k = 0; k + 1 < c[2].size(); ++k)
      for (std::size_t j = 0; j + 1 < c[1].size(); ++j)
        for (std::size_t i = 0; i + 1 < c[0].size(); ++i) {
          const std::array<int, 3> first{c[0][i], c[1][j], c[2][k]};
          const std::array<int, 3> owned{c[0][i + 1] - c[0][i], c[1][j + 1] - c[1][j], c[2][k + 1] - c[2][k]};
          blocks_.push_back(make_block(first, owned, shape.ghosts, "block[" + std::to_string(blocks_.size()) + "]"));
        }
  }

  double value(double x, double y, double z) const {
    struct Ball {
      double x, y, z, r;
    };
    // One ball sits across x = 0 (the periodic face when x is periodic).
    const Ball balls[] = {{0.45, 0.5, 0.5, 0.33}, {1.0, 0.35, 0.6, 0.22}, {1.5, 0.62, 0.42, 0.3},
                          {1.85, 0.2, 0.8, 0.15}, {0.05, 0.8, 0.2, 0.16}};
    const double p[3] = {x, y, z};
    double f = 1e30;
    for (const Ball& b : balls) {
      const double c[3] = {b.x, b.y, b.z};
      double d2 = 0;
      for (int a = 0; a < 3; ++a) {
        double d = std::fabs(p[a] - c[a]);
        if (shape_.periodic[a]) d = std::min(d, period(a) - d);
        d2 += d * d;
      }
      f = std::min(f, std::sqrt(d2) / b.r);
    }
    return f;
  }

  double period(int axis) const { return n_[axis] * h_[axis]; }
  double spacing(int axis) const { return h_[axis]; }
  int nodes(int axis) const { return n_[axis]; }
  const AnyField& reference() const { return reference_.view; }
  std::vector<AnyField> blocks() const {
    std::vector<AnyField> out;
    for (const Block& b : blocks_) out.push_back(b.view);
    return out;
  }
  std::vector<Box3> block_boxes() const {
    std::vector<Box3> out;
    for (const Block& b : blocks_) out.push_back(field_bounds(b.view));
    return out;
  }

 private:
  struct Block {
    std::vector<float> values;
    AnyField view;
  };

  // Owned nodes [first, first + owned) with `g` ghosts, filled from the
  // analytic field (its own array, as a rank holds it).
  Block make_block(std::array<int, 3> first, std::array<int, 3> owned, const GhostWidths& g, const std::string& name) {
    Block b;
    Dims3 alloc{owned[0] + g.lo[0] + g.hi[0], owned[1] + g.lo[1] + g.hi[1], owned[2] + g.lo[2] + g.hi[2]};
    b.values.resize(static_cast<std::size_t>(alloc.x * alloc.y * alloc.z));
    const double half = shape_.centring == Centring::cell ? 0.5 : 0.0;
    std::size_t at = 0;
    for (int k = -g.lo[2]; k < owned[2] + g.hi[2]; ++k)
      for (int j = -g.lo[1]; j < owned[1] + g.hi[1]; ++j)
        for (int i = -g.lo[0]; i < owned[0] + g.hi[0]; ++i)
          b.values[at++] = static_cast<float>(
              value((first[0] + i + half) * h_[0], (first[1] + j + half) * h_[1], (first[2] + k + half) * h_[2]));
    FieldLayout layout;
    layout.ghosts = g;
    layout.allocated = alloc;
    layout.centring = shape_.centring;
    GridPlacement place;
    place.offset = {first[0], first[1], first[2]};
    place.global = {n_[0], n_[1], n_[2]};
    for (int a = 0; a < 3; ++a) place.periodic[a] = shape_.periodic[a];
    layout.placement = place;
    b.view = FieldView<float>(b.values.data(), {owned[0], owned[1], owned[2]},
                              {first[0] * h_[0], first[1] * h_[1], first[2] * h_[2]}, {h_[0], h_[1], h_[2]},
                              layout, name);
    return b;
  }

  std::array<int, 3> n_;
  BlockShape shape_;
  double h_[3];
  Block reference_;
  std::vector<Block> blocks_;
};

/// Pixels whose ray (from the pixel centre) passes through two or more of
/// `boxes`: the band where a seam would show.
inline std::vector<bool> crossing_band(const Camera& camera, int width, int height, const std::vector<Box3>& boxes) {
  std::vector<bool> band(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), false);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const Ray ray = camera.ray(x + 0.5, y + 0.5, width, height);
      int met = 0;
      for (const Box3& b : boxes) {
        double t0 = 0, t1 = 0;
        if (detail::intersect_box(ray, b, t0, t1) && t1 > t0) ++met;
      }
      band[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] = met > 1;
    }
  return band;
}

/// How two images differ, over the whole image and over a band of pixels.
struct SeamDifference {
  std::size_t pixels = 0, band_pixels = 0;
  std::size_t differing = 0, band_differing = 0;  ///< pixels with any 8-bit RGBA channel apart
  int max_levels = 0, band_max_levels = 0;        ///< largest 8-bit channel difference
  int rest_max_levels = 0;                        ///< the same outside the band
  std::size_t coverage = 0;                       ///< pixels covered (8-bit alpha > 0) in one image only
};

inline int to_8bit(float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

inline SeamDifference seam_difference(const Image& got, const Image& want, const std::vector<bool>& band) {
  SeamDifference d;
  d.pixels = want.pixel_count();
  for (std::size_t p = 0; p < want.pixel_count(); ++p) {
    int worst = 0;
    for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(to_8bit(got.rgba()[4 * p + c]) - to_8bit(want.rgba()[4 * p + c])));
    d.max_levels = std::max(d.max_levels, worst);
    d.differing += worst > 0 ? 1 : 0;
    d.coverage += (to_8bit(got.rgba()[4 * p + 3]) > 0) != (to_8bit(want.rgba()[4 * p + 3]) > 0) ? 1 : 0;
    if (!band[p]) {
      d.rest_max_levels = std::max(d.rest_max_levels, worst);
      continue;
    }
    ++d.band_pixels;
    d.band_max_levels = std::max(d.band_max_levels, worst);
    d.band_differing += worst > 0 ? 1 : 0;
  }
  return d;
}

}  // namespace vismo::testing
