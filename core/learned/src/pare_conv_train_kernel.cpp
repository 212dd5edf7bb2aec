#include "pare_conv_train_kernel.hpp"

#include <pare/error.hpp>

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <vector>

#include "cpu_dispatch.hpp"

namespace pare::learned {
namespace {

// The kernels are compiled twice from pare_conv_train_kernel_impl.inc: for the build's baseline
// x86-64 instruction set (4 floats per vector) and for AVX2 + FMA (8 per vector, fused
// multiply-add), the latter picked at run time by cpuHasAvx2(). In an AVX2 region rather than
// through PARE_TARGET_AVX2 wrappers: OpenMP outlines the loop bodies into functions of their own,
// which the attribute of the enclosing function would not reach.
#define PARE_KERNEL_ISA baseline
#include "pare_conv_train_kernel_impl.inc"
#undef PARE_KERNEL_ISA

#ifdef PARE_SIMD_X86
PARE_BEGIN_AVX2_REGION
#define PARE_KERNEL_ISA avx2
#include "pare_conv_train_kernel_impl.inc"
#undef PARE_KERNEL_ISA
PARE_END_AVX2_REGION
#endif

}  // namespace

torch::Tensor trainKernelForward(const TrainKernelInputs& in) {
#ifdef PARE_SIMD_X86
  if (cpuHasAvx2()) return avx2::forward(in);
#endif
  return baseline::forward(in);
}

TrainKernelGrads trainKernelBackward(const TrainKernelInputs& in, const torch::Tensor& gradOut) {
#ifdef PARE_SIMD_X86
  if (cpuHasAvx2()) return avx2::backward(in, gradOut);
#endif
  return baseline::backward(in, gradOut);
}

}  // namespace pare::learned
