#include "pare_conv_train_kernel.hpp"
#include "vn_kernels.hpp"  // cpuHasAvx2

#include <pare/error.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace pare::learned {
namespace {

// The kernels are compiled twice from pare_conv_train_kernel_impl.inc: for the build's baseline
// x86-64 instruction set (4 floats per vector) and for AVX2 + FMA (8 per vector, fused
// multiply-add), the latter picked at run time on CPUs that have it, as the inference kernels'
// PARE_TARGET_AVX2 clones are. A pragma region rather than the attribute, because OpenMP's
// outlined loop bodies must be compiled for AVX2 too. Measured with perf over 10 training steps
// at 3dmatch-5cm (--accumulate 4): backward 2 218 -> 1 625 samples, forward 771 -> 521, about
// 6 % of a training step.
#define PARE_KERNEL_ISA baseline
#include "pare_conv_train_kernel_impl.inc"
#undef PARE_KERNEL_ISA

#if defined(__GNUC__) && defined(__x86_64__)
#define PARE_HAVE_AVX2_KERNELS 1
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#define PARE_KERNEL_ISA avx2
#include "pare_conv_train_kernel_impl.inc"
#undef PARE_KERNEL_ISA
#pragma GCC pop_options
#endif

}  // namespace

torch::Tensor trainKernelForward(const TrainKernelInputs& in) {
#ifdef PARE_HAVE_AVX2_KERNELS
  if (cpuHasAvx2()) return avx2::forward(in);
#endif
  return baseline::forward(in);
}

TrainKernelGrads trainKernelBackward(const TrainKernelInputs& in, const torch::Tensor& gradOut) {
#ifdef PARE_HAVE_AVX2_KERNELS
  if (cpuHasAvx2()) return avx2::backward(in, gradOut);
#endif
  return baseline::backward(in, gradOut);
}

}  // namespace pare::learned
