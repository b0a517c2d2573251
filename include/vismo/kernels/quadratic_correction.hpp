// The quadratic correction of the trilinear interpolant (one point, scalar
// code): what makes hit depths of small, curved features accurate.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "vismo/grid_access.hpp"

namespace vismo {

/// C(x) with trilinear(x) + C(x) exact for quadratic fields: C = -1/2 sum
/// over axes a of w_a (1 - w_a) D_aa(x), where w is x's position in its cell
/// and D_aa is the node second difference f(i+1) - 2 f(i) + f(i-1) along a,
/// interpolated trilinearly from the cell's corners (so the corrected field
/// stays continuous across faces: the term of axis a vanishes on faces
/// normal to a and matches on the others). Trilinear interpolation
/// overestimates convex fields by C's size, about h^2 / (4 rho) in distance
/// for a sphere of radius rho, which shrinks small spheres; the corrected
/// interpolant's error is third order. At the grid's last nodes the second
/// difference of the neighbour inward stands in (exact for quadratics); axes
/// of two nodes contribute nothing. Reads the 32 nodes around the cell.
template <class T>
float quadratic_correction(const GridAccess<T>& g, float x, float y, float z) {
  const float p[3] = {x, y, z};
  const std::ptrdiff_t stride[3] = {g.sx, g.sy, g.sz};
  int cell[3];
  float w[3];
  for (int a = 0; a < 3; ++a) {
    // The cell trilinear() samples: floor(x) clamped to the grid's cells.
    float c = std::floor(p[a]);
    c = c < g.cell_lo[a] ? g.cell_lo[a] : (c > g.cell_hi[a] ? g.cell_hi[a] : c);
    cell[a] = static_cast<int>(c);
    w[a] = p[a] - c;
  }
  const T* base = g.corner[0] + cell[0] * stride[0] + cell[1] * stride[1] + cell[2] * stride[2];
  float correction = 0.0f;
  for (int a = 0; a < 3; ++a) {
    // Nodes along a: cell_lo .. cell_hi + 1.
    const int first = static_cast<int>(g.cell_lo[a]), last = static_cast<int>(g.cell_hi[a]) + 1;
    const float weight = w[a] * (1.0f - w[a]);
    if (last - first < 2 || weight == 0.0f) continue;
    const bool low_edge = cell[a] == first, high_edge = cell[a] + 1 == last;
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const std::ptrdiff_t sa = stride[a];
    float sum = 0.0f;
    // The four lines of the cell along a: second differences at both of
    // their cell nodes, interpolated along a, then bilinearly across.
    for (int ob = 0; ob < 2; ++ob)
      for (int oc = 0; oc < 2; ++oc) {
        const T* line = base + ob * stride[b] + oc * stride[c];
        const float f0 = static_cast<float>(line[0]), f1 = static_cast<float>(line[sa]);
        const float before = low_edge ? 0.0f : static_cast<float>(line[-sa]);
        const float after = high_edge ? 0.0f : static_cast<float>(line[2 * sa]);
        const float at_0 = f1 - 2.0f * f0 + before, at_1 = after - 2.0f * f1 + f0;
        const float d0 = low_edge ? at_1 : at_0, d1 = high_edge ? at_0 : at_1;
        const float across = (ob ? w[b] : 1.0f - w[b]) * (oc ? w[c] : 1.0f - w[c]);
        sum += across * (d0 + w[a] * (d1 - d0));
      }
    correction -= 0.5f * weight * sum;
  }
  return correction;
}

}  // namespace vismo
