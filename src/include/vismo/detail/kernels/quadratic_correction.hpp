// The quadratic correction of the trilinear interpolant, over a lane-ops
// policy: what makes hit depths of small, curved features accurate
// (per-target header: see kernel_namespace.hpp).
#if defined(VISMO_KERNELS_QUADRATIC_CORRECTION_HPP_) == defined(VISMO_TARGET_TOGGLE)
#ifdef VISMO_KERNELS_QUADRATIC_CORRECTION_HPP_
#undef VISMO_KERNELS_QUADRATIC_CORRECTION_HPP_
#else
#define VISMO_KERNELS_QUADRATIC_CORRECTION_HPP_
#endif

#include <cstdint>

#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/kernels/kernel_namespace.hpp"
#include "vismo/detail/macros.hpp"

VISMO_KERNEL_BEGIN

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
/// of two nodes contribute nothing. Reads the 32 nodes around each lane's
/// cell: its 8 corners as trilinear() fetches them, and the nodes before and
/// after each of its 12 edges (24 gathers). Edge cells select rather than
/// branch, so lanes of a vector may lie in different cells.
///
/// With kDifferences, also `difference[a]` = trilinear(x + e_a) -
/// trilinear(x - e_a), the central difference one voxel either side that a
/// hit's normal takes, from the same 32 nodes instead of six more trilinear
/// samples (48 node reads): it is the node central differences f(i+1) -
/// f(i-1) of the cell's corners interpolated trilinearly, with the nodes
/// past the grid's edge extrapolated linearly as trilinear() extrapolates
/// beyond its edge cells. Equal up to rounding for points of the grid
/// (hits are; beyond it, where x +- e_a may share x's cell, they differ).
template <class O, bool kDifferences, class T>
VISMO_INLINE typename O::F correction_and_differences(const ::vismo::detail::GridAccess<T>& g, typename O::F x,
                                                      typename O::F y, typename O::F z,
                                                      typename O::F (&difference)[3]) {
  using F = typename O::F;
  using I = typename O::I;
  using M = typename O::M;
  // Exact: see GridAccess::node_offset (0 in a block's own frame).
  const F p[3] = {x - O::set(g.node_offset[0]), y - O::set(g.node_offset[1]), z - O::set(g.node_offset[2])};
  const std::int32_t stride[3] = {g.sx, g.sy, g.sz};
  const F zero = O::set(0.0f), one = O::set(1.0f), two = O::set(2.0f);
  F cell[3], w[3];
  for (int a = 0; a < 3; ++a) {
    // The cell trilinear() samples: floor(x) clamped to the grid's cells.
    cell[a] = O::min(O::max(O::floor(p[a]), O::set(g.cell_lo[a])), O::set(g.cell_hi[a]));
    w[a] = p[a] - cell[a];
  }
  const I index = O::to_int(cell[0]) * O::set_int(g.sx) + O::to_int(cell[1]) * O::set_int(g.sy) +
                  O::to_int(cell[2]) * O::set_int(g.sz);
  F corner[8];  // x bit 0, y bit 1, z bit 2 of the corner number
  O::gather_corners(g, index, corner);
  F correction = zero;
  for (int a = 0; a < 3; ++a) {
    // Axes of two nodes have no second difference.
    const bool seconds = g.cell_hi[a] - g.cell_lo[a] >= 1.0f;
    if (!seconds && !kDifferences) continue;
    const F weight = w[a] * (one - w[a]);
    const M low_edge = O::mask_not(O::ne(cell[a], O::set(g.cell_lo[a])));
    const M high_edge = O::mask_not(O::ne(cell[a], O::set(g.cell_hi[a])));
    // Offsets of the nodes before and after each line along a; at the
    // grid's edge they fall back on nodes that exist, whose values the
    // edge rules below discard.
    const F before_cells = O::max(cell[a] - one, O::set(g.cell_lo[a])) - cell[a];
    const F after_cells = O::min(cell[a] + one, O::set(g.cell_hi[a])) - cell[a] + one;
    const I before_offset = index + O::to_int(before_cells) * O::set_int(stride[a]);
    const I after_offset = index + O::to_int(after_cells) * O::set_int(stride[a]);
    const int bit_a = 1 << a, bit_b = 1 << ((a + 1) % 3), bit_c = 1 << ((a + 2) % 3);
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    F sum = zero, central = zero;
    // The four lines of the cell along a: second (and central) differences
    // at both of their cell nodes, interpolated along a, then bilinearly
    // across.
    for (int ob = 0; ob < 2; ++ob)
      for (int oc = 0; oc < 2; ++oc) {
        const int start = (ob ? bit_b : 0) | (oc ? bit_c : 0);
        const F f0 = corner[start], f1 = corner[start | bit_a];
        const F before_node = O::gather(g.corner[start], before_offset);
        const F after_node = O::gather(g.corner[start], after_offset);
        const F across = (ob ? w[b] : one - w[b]) * (oc ? w[c] : one - w[c]);
        if (seconds) {
          const F before = O::select(low_edge, zero, before_node);
          const F after = O::select(high_edge, zero, after_node);
          const F at_0 = f1 - two * f0 + before, at_1 = after - two * f1 + f0;
          const F d0 = O::select(low_edge, at_1, at_0), d1 = O::select(high_edge, at_0, at_1);
          sum = sum + across * (d0 + w[a] * (d1 - d0));
        }
        if (kDifferences) {
          const F before = O::select(low_edge, two * f0 - f1, before_node);
          const F after = O::select(high_edge, two * f1 - f0, after_node);
          const F c0 = f1 - before, c1 = after - f0;
          central = central + across * (c0 + w[a] * (c1 - c0));
        }
      }
    if (kDifferences) difference[a] = central;
    // A lane on a node plane of a adds nothing (not even a rounded zero).
    if (seconds)
      correction = O::select(O::ne(weight, zero), correction - O::set(0.5f) * weight * sum, correction);
  }
  return correction;
}

/// C(x) alone (correction_and_differences).
template <class O, class T>
VISMO_INLINE typename O::F quadratic_correction(const ::vismo::detail::GridAccess<T>& g, typename O::F x,
                                                typename O::F y, typename O::F z) {
  typename O::F unused[3];
  return correction_and_differences<O, false>(g, x, y, z, unused);
}

VISMO_KERNEL_END

#endif  // per-target include guard
