// The opaque-slice kernel, written once over a lane-ops policy O: samples a
// block's field trilinearly at lists of index-space points, the points where
// camera rays meet a slice plane (per-target header: see kernel_namespace.hpp).
#if defined(VISMO_KERNELS_SLICE_HPP_) == defined(VISMO_TARGET_TOGGLE)
#ifdef VISMO_KERNELS_SLICE_HPP_
#undef VISMO_KERNELS_SLICE_HPP_
#else
#define VISMO_KERNELS_SLICE_HPP_
#endif

#include <cstddef>

#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/kernels/kernel_namespace.hpp"
#include "vismo/detail/kernels/trilinear.hpp"
#include "vismo/detail/macros.hpp"

VISMO_KERNEL_BEGIN

/// out[i] = the trilinear interpolant of `grid` at index-space point
/// (x[i], y[i], z[i]) for i in [0, count). `count` must be a multiple of
/// ::vismo::detail::kMaxSimdLanes (the caller pads with any finite points: a sample
/// clamps to the grid's cells, so padding reads memory that exists).
/// Opaque slices need no marching (a ray meets a plane once, found by
/// intersection in set-up): this is the whole per-pixel field access.
template <class O, class T>
void sample_points(const ::vismo::detail::GridAccess<T>& grid, const float* x, const float* y, const float* z,
                   std::size_t count, float* out) noexcept {
  const ::vismo::detail::GridAccess<T> g = grid;  // kept in registers, as in iso_step
  VISMO_IVDEP
  for (std::size_t i = 0; i < count; i += O::kLanes)
    O::store(trilinear<O>(g, O::load(x + i), O::load(y + i), O::load(z + i)), out + i);
}

/// sample_points for a float grid, its values checked as they are read:
/// returns whether every corner of every cell the points read lies within
/// `largest` in magnitude (O::within_magnitude, on the bits: NaN and
/// infinity do not). A corner beyond it is read as 0, so that no difference
/// of the blend raises a floating-point exception; the samples then do not
/// stand for the field.
template <class O>
bool sample_points_checked(const ::vismo::detail::GridAccess<float>& grid, const float* x, const float* y, const float* z,
                           std::size_t count, float largest, float* out) noexcept {
  const ::vismo::detail::GridAccess<float> g = grid;
  typename O::M all_within = O::first_n(O::kLanes);
  VISMO_IVDEP  // (all_within is a reduction, which the vectorisers take as one)
  for (std::size_t i = 0; i < count; i += O::kLanes) {
    typename O::F corner[8], w[3];
    trilinear_cell<O>(g, O::load(x + i), O::load(y + i), O::load(z + i), corner, w);
    for (typename O::F& c : corner) {
      const typename O::M within = O::within_magnitude(c, largest);
      all_within = O::mask_and(all_within, within);
      c = O::select(within, c, O::set(0.0f));
    }
    O::store(blend_corners<O>(corner, w), out + i);
  }
  return O::count_true(all_within) == O::kLanes;
}

VISMO_KERNEL_END

#endif  // per-target include guard
