// Leaps that stay on a sampling lattice, written once over a lane-ops policy
// O: how many whole steps a lane may skip where the samples it skips cannot
// change the image (the mixed scene's adaptive stepping, kernels/volume.hpp,
// and the isosurface lattice march, kernels/isosurface.hpp; per-target
// header: see kernel_namespace.hpp).
//
// A lane at t0 whose next lattice point lies `first` further on may go on by
// whole steps dt past it while it stays within kShare of its reach, the
// distance along t in which nothing it must not meet can be met (a field's
// Lipschitz bound against the gap to a level, a plane's distance). The rest
// of the reach is a margin for the rounding of the sample positions and
// values; the gaps the callers give lose a rounding allowance of the values
// (kRounding per unit of magnitude) before that.
#if defined(VISMO_KERNELS_LATTICE_LEAP_HPP_) == defined(VISMO_TARGET_TOGGLE)
#ifdef VISMO_KERNELS_LATTICE_LEAP_HPP_
#undef VISMO_KERNELS_LATTICE_LEAP_HPP_
#else
#define VISMO_KERNELS_LATTICE_LEAP_HPP_
#endif

#include "vismo/detail/kernels/kernel_namespace.hpp"
#include "vismo/detail/macros.hpp"

VISMO_KERNEL_BEGIN

/// The limits of a leap on the lattice.
struct LatticeLeap {
  /// The rounding allowance of a value, per unit of its magnitude.
  static constexpr float kRounding = 1.0f / (1 << 20);
  /// The most steps past the next lattice point one leap takes.
  static constexpr float kMostSteps = 32.0f;
  /// The share of the reach a leap may take where the rest is the margin
  /// for rounding (a caller that allows for it otherwise may take more).
  static constexpr float kShare = 0.75f;
};

/// How far along t from a lane's sample `gap` (the sample's distance to
/// what it must not reach) lasts at the rate `slope`: gap / slope, at most
/// `limit` (also for a flat field), 0 for no gap; without dividing by zero
/// or overflowing (the quotient is taken only where it is below `limit`).
template <class O>
VISMO_INLINE typename O::F reach_of(typename O::F gap, typename O::F slope, typename O::F limit) {
  const typename O::F zero = O::set(0.0f);
  const typename O::M positive = O::gt(gap, zero);
  const typename O::M within = O::mask_and(positive, O::lt(gap, slope * limit));
  const typename O::F quotient = gap / O::select(within, slope, O::set(1.0f));
  return O::select(within, quotient, O::select(positive, limit, zero));
}

/// The reach a leap of one step past the next lattice point needs: a lane
/// short of it on any constraint takes the plain step, found with no
/// division.
template <class O>
VISMO_INLINE typename O::F leap_needed(typename O::F first, typename O::F dt, float share = LatticeLeap::kShare) {
  return O::set(1.0f / share) * (first + dt);
}

/// The reach past which reach makes no difference: the longest leap's.
template <class O>
VISMO_INLINE typename O::F leap_limit(typename O::F first, typename O::F dt, float share = LatticeLeap::kShare) {
  return O::set(1.0f / share) * (first + O::set(LatticeLeap::kMostSteps) * dt);
}

/// The whole steps past the next lattice point that stay within `share` of
/// `reach`, at most kMostSteps; 0 outside `can`. (Lanes outside `can`,
/// padding among them, may hold dt = 0: not divided by.)
template <class O>
VISMO_INLINE typename O::F leap_steps(typename O::M can, typename O::F reach, typename O::F first, typename O::F dt,
                                      float share = LatticeLeap::kShare) {
  const typename O::F room = (O::set(share) * reach - first) / O::select(can, dt, O::set(1.0f));
  return O::select(O::mask_and(can, O::gt(room, O::set(1.0f))), O::floor(O::min(room, O::set(LatticeLeap::kMostSteps))),
                   O::set(0.0f));
}

VISMO_KERNEL_END

#endif  // per-target include guard
