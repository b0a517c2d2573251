// Where kernel templates are defined. Kernels are re-included once per SIMD
// target by backends that compile several (Highway's foreach_target), so
// each target gets its own copy under its own namespace and target flags,
// following Highway's "-inl.h" convention. A backend that compiles one
// target (scalar, VE) includes them once, like ordinary headers.
//
// A multi-target backend defines, before including a kernel header:
//   VISMO_TARGET_TOGGLE    defined exactly when HWY_TARGET_TOGGLE is,
//   VISMO_KERNEL_BEGIN/END opening and closing its per-target namespace.
#ifndef VISMO_KERNEL_BEGIN
#define VISMO_KERNEL_BEGIN \
  namespace vismo::detail { \
  namespace kernels {
#define VISMO_KERNEL_END \
  }                      \
  }
#define VISMO_KERNEL_NAMESPACE ::vismo::detail::kernels
#endif
