// Trilinear sampling of a block at index-space points, written once over a
// lane-ops policy (per-target header: see kernel_namespace.hpp).
#if defined(VISMO_KERNELS_TRILINEAR_HPP_) == defined(VISMO_TARGET_TOGGLE)
#ifdef VISMO_KERNELS_TRILINEAR_HPP_
#undef VISMO_KERNELS_TRILINEAR_HPP_
#else
#define VISMO_KERNELS_TRILINEAR_HPP_
#endif

#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/kernels/kernel_namespace.hpp"
#include "vismo/detail/macros.hpp"

VISMO_KERNEL_BEGIN

/// The cell trilinear() interpolates at index-space (x, y, z) (in global
/// grid units in a lattice march: GridAccess::node_offset): the nearest
/// (clamped) cell's eight corner values, x bit 0, y bit 1, z bit 2 of the
/// corner number, and the point's weights along x, y and z in it.
template <class O, class T>
VISMO_INLINE void trilinear_cell(const ::vismo::detail::GridAccess<T>& g, typename O::F x_global, typename O::F y_global,
                                 typename O::F z_global, typename O::F (&corner)[8], typename O::F (&w)[3]) {
  using F = typename O::F;
  using I = typename O::I;
  // Exact: see GridAccess::node_offset (0 in a block's own frame).
  const F x = x_global - O::set(g.node_offset[0]), y = y_global - O::set(g.node_offset[1]),
          z = z_global - O::set(g.node_offset[2]);
  const F cx = O::min(O::max(O::floor(x), O::set(g.cell_lo[0])), O::set(g.cell_hi[0]));
  const F cy = O::min(O::max(O::floor(y), O::set(g.cell_lo[1])), O::set(g.cell_hi[1]));
  const F cz = O::min(O::max(O::floor(z), O::set(g.cell_lo[2])), O::set(g.cell_hi[2]));
  w[0] = x - cx;
  w[1] = y - cy;
  w[2] = z - cz;
  const I index = O::to_int(cx) * O::set_int(g.sx) + O::to_int(cy) * O::set_int(g.sy) +
                  O::to_int(cz) * O::set_int(g.sz);
  O::gather_corners(g, index, corner);  // the backend may fetch x-neighbours together (Highway: 64-bit pairs)
}

/// A cell's corner values (trilinear_cell) blended at weights w.
template <class O>
VISMO_INLINE typename O::F blend_corners(const typename O::F (&corner)[8], const typename O::F (&w)[3]) {
  using F = typename O::F;
  const F v000 = corner[0], v100 = corner[1], v010 = corner[2], v110 = corner[3];
  const F v001 = corner[4], v101 = corner[5], v011 = corner[6], v111 = corner[7];
  const F c00 = O::mul_add(w[0], v100 - v000, v000), c10 = O::mul_add(w[0], v110 - v010, v010);
  const F c01 = O::mul_add(w[0], v101 - v001, v001), c11 = O::mul_add(w[0], v111 - v011, v011);
  const F c0 = O::mul_add(w[1], c10 - c00, c00), c1 = O::mul_add(w[1], c11 - c01, c01);
  return O::mul_add(w[2], c1 - c0, c0);
}

/// The trilinear interpolant at index-space (x, y, z), one value per lane
/// (in global grid units in a lattice march: GridAccess::node_offset).
/// Points outside the grid extrapolate the nearest (clamped) cell.
template <class O, class T>
VISMO_INLINE typename O::F trilinear(const ::vismo::detail::GridAccess<T>& g, typename O::F x_global, typename O::F y_global,
                                     typename O::F z_global) {
  typename O::F corner[8], w[3];
  trilinear_cell<O>(g, x_global, y_global, z_global, corner, w);
  return blend_corners<O>(corner, w);
}

VISMO_KERNEL_END

#endif  // per-target include guard
