// Portability macros for kernels: vectorisation hints and inlining.
#pragma once

#define VISMO_STRINGIFY_(x) #x
#define VISMO_STRINGIFY(x) VISMO_STRINGIFY_(x)

// VISMO_IVDEP: "iterations of the next loop are independent". On the NEC
// vector compiler this is what turns the batch loops into vector loops of
// length 256 (the paper's section 2.1.2); GCC gets its own ivdep pragma.
#if defined(__ve__) || defined(__NEC__)
#define VISMO_IVDEP _Pragma("_NEC ivdep")
#elif defined(__clang__)
#define VISMO_IVDEP _Pragma("clang loop vectorize(enable)")
#elif defined(__GNUC__)
#define VISMO_IVDEP _Pragma("GCC ivdep")
#else
#define VISMO_IVDEP
#endif

#if defined(__GNUC__) || defined(__clang__)
#define VISMO_INLINE inline __attribute__((always_inline))
#define VISMO_RESTRICT __restrict__
#else
#define VISMO_INLINE inline
#define VISMO_RESTRICT
#endif
