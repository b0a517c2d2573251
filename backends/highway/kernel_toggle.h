// Makes the vismo kernel headers (src/include/vismo/detail/kernels/) follow Highway's
// per-target re-inclusion: include it right after "hwy/highway.h" in every
// pass of a foreach_target translation unit. No include guard, on purpose.
#if defined(HWY_TARGET_TOGGLE)
#ifndef VISMO_TARGET_TOGGLE
#define VISMO_TARGET_TOGGLE
#endif
#else
#undef VISMO_TARGET_TOGGLE
#endif

// Each kernel lands in the current target's namespace, compiled for it.
#if defined(VISMO_KERNEL_BEGIN) && !defined(VISMO_KERNEL_PER_HWY_TARGET)
#error "include backends/highway/kernel_toggle.h before any vismo kernel header"
#endif
#ifndef VISMO_KERNEL_PER_HWY_TARGET
#define VISMO_KERNEL_PER_HWY_TARGET
#define VISMO_KERNEL_BEGIN  \
  HWY_BEFORE_NAMESPACE();   \
  namespace vismo::detail { \
  namespace HWY_NAMESPACE {
#define VISMO_KERNEL_END \
  }                      \
  }                      \
  HWY_AFTER_NAMESPACE();
#define VISMO_KERNEL_NAMESPACE ::vismo::detail::HWY_NAMESPACE
#endif
