#pragma once
// Private: how a learned CPU kernel gets a second build for AVX2 + FMA, picked at run time. The
// kernel's body is a PARE_ALWAYS_INLINE function; a plain wrapper and a PARE_TARGET_AVX2 wrapper
// compile it for the x86-64 baseline and for AVX2 + FMA, and the caller takes the second when
// cpuHasAvx2().

#if defined(__x86_64__) && defined(__GNUC__)
#define PARE_SIMD_X86 1
#define PARE_ALWAYS_INLINE inline __attribute__((always_inline))
#define PARE_AVX2_ISA "avx2,fma"
#define PARE_TARGET_AVX2 __attribute__((target(PARE_AVX2_ISA)))
#define PARE_PRAGMA(text) _Pragma(#text)
#define PARE_PRAGMA_TARGET(isa) PARE_PRAGMA(GCC target(isa))
/// Everything between PARE_BEGIN_AVX2_REGION and PARE_END_AVX2_REGION is compiled as if each
/// function had PARE_TARGET_AVX2, for code the attribute cannot reach (pare_conv_train_kernel.cpp).
#define PARE_BEGIN_AVX2_REGION _Pragma("GCC push_options") PARE_PRAGMA_TARGET(PARE_AVX2_ISA)
#define PARE_END_AVX2_REGION _Pragma("GCC pop_options")
#else
#define PARE_ALWAYS_INLINE inline
#define PARE_TARGET_AVX2
#define PARE_BEGIN_AVX2_REGION
#define PARE_END_AVX2_REGION
#endif

namespace pare::learned {

/// True when the CPU runs the PARE_TARGET_AVX2 builds (it has AVX2 and FMA).
bool cpuHasAvx2();

}  // namespace pare::learned
