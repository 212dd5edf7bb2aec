#pragma once
// Private: fused CPU kernels for the element-wise tails of the VN layers (inference, and
// differentiable ones for training) and the small SIMD helpers shared with the PARE-Conv kernel.
// Torch's generic kernels reduce the size-3 xyz axis of [N, 3, C] tensors slowly (strided
// reductions, one pass per op); these do one pass per row with the channel axis vectorised.

#include <torch/torch.h>

#include <cmath>
#include <cstdint>

#include "cpu_dispatch.hpp"

#ifdef PARE_SIMD_X86
#include <immintrin.h>
#endif

namespace pare::learned {

/// out[o] = max(sqrt(in[o]), eps) for o < n (NaN propagates). SSE is x86-64 baseline, so this is
/// vectorised in every clone (std::sqrt keeps errno semantics and would not vectorise).
PARE_ALWAYS_INLINE void sqrtClamp(const float* in, float* out, int64_t n, float eps) {
  int64_t o = 0;
#ifdef PARE_SIMD_X86
  const __m128 e = _mm_set1_ps(eps);
  for (; o + 4 <= n; o += 4)
    _mm_storeu_ps(out + o, _mm_max_ps(e, _mm_sqrt_ps(_mm_loadu_ps(in + o))));
#endif
  for (; o < n; ++o) {
    const float s = std::sqrt(in[o]);
    out[o] = s < eps ? eps : s;
  }
}

/// VN leaky rule (spec §3.2) on channel-last tensors: x, d [M, 3, C] -> [M, 3, C].
torch::Tensor vnLeakyFused(const torch::Tensor& x, const torch::Tensor& d, double slope);

/// VN-block tail (spec §3.3 steps 2-4) on the output of one GEMM with the stacked weights:
/// both [M, 3, 2C] = [W x | U x] -> leaky(normalize(W x + eps), U x) [M, 3, C]. With @p addRows
/// [R, 3, 2C] and @p addIndex int64 [M], row r of both is first increased by addRows[addIndex[r]]
/// (the decoder's upsampled part, without materialising the gather).
torch::Tensor vnBlockTailFused(const torch::Tensor& both, double slope,
                               const torch::Tensor& addRows = {},
                               const torch::Tensor& addIndex = {});

/// Differentiable versions of the two kernels above for training (float32 or float64 CPU; the
/// result is float64 only for float64 input): one pass over the rows forward, one backward, where
/// torch's formulation takes about fifteen element-wise ops forward and twice that backward, each
/// allocating a tensor of the input's size. No added rows. The backward is derived in
/// vn_kernels.cpp (leakyBackwardRows).
torch::Tensor vnLeakyTrain(const torch::Tensor& x, const torch::Tensor& d, double slope);
torch::Tensor vnBlockTailTrain(const torch::Tensor& both, double slope);

}  // namespace pare::learned
