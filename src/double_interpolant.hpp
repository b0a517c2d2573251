// A block's trilinear interpolant, its quadratic correction and its central
// differences in double precision, from the field's own values: what
// HitArithmetic::float64 solves hits on (src/hit_polish.cpp). The formulas
// are the float kernels' (kernels/trilinear.hpp, kernels/quadratic_correction.hpp),
// written again for one point at a time in double.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "vismo/field.hpp"
#include "vismo/vec3.hpp"

namespace vismo::detail {

/// Samples one block at index-space points (node (i, j, k) at (i, j, k)).
/// Keeps what the 32 nodes around the last cell it sampled give (its 8
/// corners and their second and central differences along each axis), so
/// the many samples a root search takes inside one cell read the field once.
template <class T>
class DoubleInterpolant {
 public:
  explicit DoubleInterpolant(const FieldView<T>& view) : view_(view) {
    for (int a = 0; a < 3; ++a) {
      // The cells the float kernels sample (GridAccess::cell_lo, cell_hi).
      cell_lo_[a] = -view.ghost_below(a);
      cell_hi_[a] = view.dims()[a] - 2 + view.ghost_above(a);
    }
  }

  /// The trilinear interpolant at p; beyond the grid it extrapolates the
  /// nearest cell, as the kernels' trilinear() does.
  double value(const Vec3d& p) {
    const Vec3d w = enter_cell(p);
    return trilinear(corner_, w);
  }

  /// value(p) plus the quadratic correction C(p) (HitCorrection::quadratic):
  /// C = -1/2 sum over axes a of w_a (1 - w_a) D_aa, with w p's position in
  /// its cell and D_aa the node second differences f(i+1) - 2 f(i) + f(i-1)
  /// along a interpolated trilinearly from the cell's corners; at the grid's
  /// first and last nodes the second difference of the neighbour inward
  /// stands in, and axes of two nodes contribute nothing
  /// (correction_and_differences in kernels/quadratic_correction.hpp).
  double corrected(const Vec3d& p) {
    const Vec3d w = enter_cell(p);
    double correction = 0.0;
    for (int a = 0; a < 3; ++a)
      if (cell_hi_[a] - cell_lo_[a] >= 1) correction -= 0.5 * w[a] * (1.0 - w[a]) * trilinear(second_[a], w);
    return trilinear(corner_, w) + correction;
  }

  /// value(p + e_a) - value(p - e_a) for each axis a, the central-difference
  /// gradient a hit's normal takes (NormalMode::central), from the same 32
  /// nodes: the node central differences f(i+1) - f(i-1) interpolated
  /// trilinearly, nodes past the grid's edge extrapolated linearly.
  Vec3d central_differences(const Vec3d& p) {
    const Vec3d w = enter_cell(p);
    return {trilinear(central_[0], w), trilinear(central_[1], w), trilinear(central_[2], w)};
  }

 private:
  static double lerp(double from, double to, double w) { return from + w * (to - from); }

  // Corner values v (x bit 0, y bit 1, z bit 2) at cell position w.
  static double trilinear(const double (&v)[8], const Vec3d& w) {
    const double c00 = lerp(v[0], v[1], w.x), c10 = lerp(v[2], v[3], w.x);
    const double c01 = lerp(v[4], v[5], w.x), c11 = lerp(v[6], v[7], w.x);
    return lerp(lerp(c00, c10, w.y), lerp(c01, c11, w.y), w.z);
  }

  double node(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<double>(view_.first_node()[view_.offset(i, j, k)]);
  }

  // p's position in the cell trilinear() samples (floor(p) clamped to the
  // grid's cells), reading that cell's 32 nodes when it is not the last one.
  Vec3d enter_cell(const Vec3d& p) {
    const Vec3d w = p - cell_origin_;
    // Most samples of a root search fall in the cell of the one before.
    if (loaded_ && w.x >= 0.0 && w.x < 1.0 && w.y >= 0.0 && w.y < 1.0 && w.z >= 0.0 && w.z < 1.0) return w;
    std::int64_t cell[3];
    for (int a = 0; a < 3; ++a) {
      // Clamped first, so that the conversion to an integer is defined.
      const double x = std::clamp(p[a], static_cast<double>(cell_lo_[a]), static_cast<double>(cell_hi_[a]));
      cell[a] = static_cast<std::int64_t>(x);  // x >= cell_lo_: truncation is floor except below 0
      if (static_cast<double>(cell[a]) > x) --cell[a];
    }
    if (!loaded_ || cell[0] != cell_[0] || cell[1] != cell_[1] || cell[2] != cell_[2]) load(cell);
    return p - cell_origin_;
  }

  // The corners, and each corner's second and central differences along
  // every axis from the node before and after it on its line.
  void load(const std::int64_t (&cell)[3]) {
    for (int a = 0; a < 3; ++a) {
      cell_[a] = cell[a];
      cell_origin_[a] = static_cast<double>(cell[a]);
    }
    loaded_ = true;
    const auto at = [&](int corner, int axis, std::int64_t shift) {
      std::int64_t n[3] = {cell[0] + (corner & 1), cell[1] + ((corner >> 1) & 1),
                           cell[2] + ((corner >> 2) & 1)};
      n[axis] += shift;
      return node(n[0], n[1], n[2]);
    };
    for (int c = 0; c < 8; ++c) corner_[c] = at(c, 0, 0);
    for (int a = 0; a < 3; ++a) {
      // The node before the cell's first and after its last along a exist
      // unless the cell is the grid's first or last along a.
      const bool low_edge = cell[a] == cell_lo_[a], high_edge = cell[a] == cell_hi_[a];
      const int bit = 1 << a;
      for (int c = 0; c < 8; ++c) {
        if (c & bit) continue;
        const double f0 = corner_[c], f1 = corner_[c | bit];
        const double before = low_edge ? 2.0 * f0 - f1 : at(c, a, -1);
        const double after = high_edge ? 2.0 * f1 - f0 : at(c | bit, a, 1);
        const double second_0 = f1 - 2.0 * f0 + before, second_1 = after - 2.0 * f1 + f0;
        second_[a][c] = low_edge ? second_1 : second_0;
        second_[a][c | bit] = high_edge ? second_0 : second_1;
        central_[a][c] = f1 - before;
        central_[a][c | bit] = after - f0;
      }
    }
  }

  FieldView<T> view_;
  std::int64_t cell_lo_[3] = {}, cell_hi_[3] = {};
  bool loaded_ = false;
  std::int64_t cell_[3] = {};
  Vec3d cell_origin_;
  double corner_[8] = {};
  double second_[3][8] = {}, central_[3][8] = {};
};

}  // namespace vismo::detail
