#pragma once
// Private: the correlation network of a PARE-Conv block (parenet-spec.md §3.6). It maps the local
// geometric descriptor G_ij = [p_ij; m_i; p_ij x m_i] of every (query, neighbour) pair to softmax
// weights over the shadow kernels. Geometry only, never features.

#include <torch/torch.h>

#include <cstdint>

#include "vn_layers.hpp"

namespace pare::learned {

inline constexpr int kCorrKernels = 4;  ///< shadow kernels the fused kernels support
inline constexpr int kCorrHidden = 8;   ///< VN channels of the correlation net (2 x kernels)

/// Eval-mode weights of a CorrelationNet with 4 kernels, laid out for the fused CPU kernels
/// (every matrix transposed to [in][out]; BatchNorm folded into scale and shift).
struct CorrelationWeights {
  float feat[3][kCorrHidden];               ///< vn_layer.map_to_feat, [descriptor channel][out]
  float dir[3][kCorrHidden];                ///< vn_layer.map_to_dir
  float hidden[kCorrHidden][kCorrKernels];  ///< mlp_convs_hidden.0 (no bias)
  float bnScale[kCorrKernels];              ///< weight / sqrt(running_var + eps)
  float bnShift[kCorrKernels];              ///< bias - running_mean * bnScale
  float out[kCorrKernels][kCorrKernels];    ///< mlp_convs_hidden.1 weight
  float outBias[kCorrKernels];              ///< mlp_convs_hidden.1 bias
};

/// CorrelationNet(3 -> kernels): children `vn_layer` (VN block 3 -> 2·kernels),
/// `mlp_convs_hidden` (Conv1d k=1: 2k -> k without bias, k -> k with bias) and `mlp_bns_hidden`
/// (one BatchNorm1d(k); batch statistics over all pairs in training, running ones in eval).
class CorrelationNetImpl : public torch::nn::Module {
public:
  explicit CorrelationNetImpl(int64_t kernels = kCorrKernels);

  /// Reference layout: descriptors [N, 3 (channels), 3 (xyz), K] -> scores [N, kernels, K].
  torch::Tensor forward(const torch::Tensor& descriptors);

  /// Channel-last descriptors [M, 3 (xyz), 3 (channels)] -> scores [M, kernels] (torch ops,
  /// differentiable).
  torch::Tensor scoresCl(const torch::Tensor& descriptors);

  /// Weights for the fused kernels. @throws pare::InvalidInput unless kernels == 4.
  [[nodiscard]] CorrelationWeights foldedWeights() const;

  [[nodiscard]] int64_t kernels() const { return kernels_; }

  VNLinearLeakyReLU vn_layer{nullptr};
  torch::nn::ModuleList mlp_convs_hidden{nullptr};
  torch::nn::ModuleList mlp_bns_hidden{nullptr};

private:
  int64_t kernels_;
};
TORCH_MODULE(CorrelationNet);

/// Channel-last local descriptors of a conv block (spec §3.5): for query points @p queries
/// [Nq, 3], support points @p support [Ns, 3] and a k-NN table @p neighbors [Nq, K] (int64),
/// returns G [Nq, K, 3 (xyz), 3 (channels p, m, p x m)].
torch::Tensor localDescriptorsCl(const torch::Tensor& queries, const torch::Tensor& support,
                                 const torch::Tensor& neighbors);

}  // namespace pare::learned
