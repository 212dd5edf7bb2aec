#pragma once
// Private: PARE-Conv blocks (parenet-spec.md §3.7 geometric block, §3.8 ResBlock).
//
// Two implementations of the same maths:
//  * fused (inference): per-point GEMMs plus the fused CPU kernel of pare_conv_kernel.hpp; no
//    [N, C, 3, K] tensor is ever built; no autograd;
//  * reference (training / autograd): torch ops exactly as the official code orders them (edge
//    tensor times weight bank), chunked over queries.
// ConvImplementation::Auto picks fused when the module is in eval mode, grad mode is off and the
// parameters are float32 on the CPU.

#include <torch/torch.h>

#include <cstdint>

#include "correlation_net.hpp"
#include "vn_layers.hpp"

namespace pare::learned {

enum class ConvImplementation { Auto, Fused, Reference };

/// Shared settings of the conv blocks.
class PareConvBase : public torch::nn::Module {
public:
  void setImplementation(ConvImplementation impl) { impl_ = impl; }
  void setQueryChunk(int64_t chunk) { queryChunk_ = chunk < 1 ? 1 : chunk; }
  [[nodiscard]] bool usesFused() const;

protected:
  /// The reference (differentiable) kernel assembly, checkpointed under grad mode: responses
  /// supportProj[neighbors] − queryProj + edge·edgeBank (first term only when supportProj is
  /// defined), weighted by @p scores [Nq, K, kernels], normalised, averaged -> [Nq, 3, h].
  [[nodiscard]] torch::Tensor pooledResponses(const torch::Tensor& supportProj,
                                              const torch::Tensor& queryProj,
                                              const torch::Tensor& edge,
                                              const torch::Tensor& edgeBank,
                                              const torch::Tensor& scores,
                                              const torch::Tensor& neighbors) const;
  ConvImplementation impl_ = ConvImplementation::Auto;
  int64_t queryChunk_ = 4096;
};

/// Geometric PARE-Conv, the first block (L0 -> L1): features are the descriptors G_ij themselves.
/// Children: `weightbank` [3, 4h], `score_net`, `relu` (VN-LeakyReLU h), `unary` (VN block h ->
/// C').
class PareConvBlockImpl : public PareConvBase {
public:
  explicit PareConvBlockImpl(int64_t outChannels, int64_t kernels = kCorrKernels);

  /// Reference signature: q [Nq, 3], s [Ns, 3], sFeats ignored, neighbors [Nq, K] -> [Nq, C', 3].
  torch::Tensor forward(const torch::Tensor& queries, const torch::Tensor& support,
                        const torch::Tensor& supportFeats, const torch::Tensor& neighbors);
  /// Channel-last result [Nq, 3, C'].
  torch::Tensor forwardCl(const torch::Tensor& queries, const torch::Tensor& support,
                          const torch::Tensor& neighbors);

  torch::Tensor weightbank;
  CorrelationNet score_net{nullptr};
  VNLeakyReLU relu{nullptr};
  VNLinearLeakyReLU unary{nullptr};

private:
  int64_t kernels_;
  int64_t half_;
};
TORCH_MODULE(PareConvBlock);

/// PARE-ResBlock with edge features [F_j - F_j1; F_j; p_ij] (2D+1 channels) and a shortcut on
/// F_j1 (VN-Linear D -> C' when @p linearShortcut, identity otherwise, which needs D == C').
/// Children: `weightbank` [2D+1, 4h], `score_net`, `relu`, optional `shortcut_proj`, `unary`.
class PareConvResBlockImpl : public PareConvBase {
public:
  PareConvResBlockImpl(int64_t inChannels, int64_t outChannels, bool linearShortcut,
                       int64_t kernels = kCorrKernels);

  /// Reference layout: sFeats [Ns, D, 3] -> [Nq, C', 3].
  torch::Tensor forward(const torch::Tensor& queries, const torch::Tensor& support,
                        const torch::Tensor& supportFeats, const torch::Tensor& neighbors);
  /// Channel-last: sFeats [Ns, 3, D] -> [Nq, 3, C'].
  torch::Tensor forwardCl(const torch::Tensor& queries, const torch::Tensor& support,
                          const torch::Tensor& supportFeats, const torch::Tensor& neighbors);

  torch::Tensor weightbank;
  CorrelationNet score_net{nullptr};
  VNLeakyReLU relu{nullptr};
  VNLinear shortcut_proj{nullptr};
  VNLinearLeakyReLU unary{nullptr};

private:
  torch::Tensor aggregateFused(const torch::Tensor& queries, const torch::Tensor& support,
                               const torch::Tensor& feats, const torch::Tensor& neighbors,
                               const torch::Tensor& nearest);
  torch::Tensor aggregateReference(const torch::Tensor& queries, const torch::Tensor& support,
                                   const torch::Tensor& feats, const torch::Tensor& neighbors);
  int64_t in_;
  int64_t out_;
  int64_t kernels_;
  int64_t half_;
};
TORCH_MODULE(PareConvResBlock);

}  // namespace pare::learned
