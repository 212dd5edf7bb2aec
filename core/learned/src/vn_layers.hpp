#pragma once
// Private: vector-neuron (VN) layers of PARE-Net (parenet-spec.md §3.1-§3.4).
//
// Layouts. The reference (and the fixtures) store VN tensors channel-first: [N, C, 3] or
// [N, C, 3, K]. Inside the backbone everything is channel-last ("xyz-major"): [..., 3, C], so a VN
// linear map is one GEMM on the last axis. Every module offers forward() on the reference layout
// and forwardCl() on the channel-last layout; both compute the same thing.

#include <torch/torch.h>

#include <cstdint>

namespace pare::learned {

inline constexpr double kVnEps = 1e-9;          ///< EPS of the reference VN layers
inline constexpr double kVnSlope = 0.2;         ///< negative slope of every VN leaky ReLU
inline constexpr double kNormalizeEps = 1e-12;  ///< eps of F.normalize

/// [N, C, 3] <-> [N, 3, C] and [N, C, 3, K] <-> [N, K, 3, C] (the map is its own inverse).
torch::Tensor swapChannelLayout(const torch::Tensor& x);

/// Channel-last VN linear map: x [..., 3, Cin], weight [Cout, Cin] -> [..., 3, Cout].
torch::Tensor vnLinearCl(const torch::Tensor& x, const torch::Tensor& weight);

/// Channel-last VN leaky rule (spec §3.2) of @p x with directions @p d (both [..., 3, C]).
torch::Tensor vnLeakyCl(const torch::Tensor& x, const torch::Tensor& d, double slope = kVnSlope);

/// vnLeakyCl() as plain torch ops, whatever the mode: the reference the fused kernels are tested
/// against.
torch::Tensor vnLeakyReference(const torch::Tensor& x, const torch::Tensor& d,
                               double slope = kVnSlope);

/// The VN-block tail (spec §3.3 steps 2-4) as plain torch ops: both = [W x | U x] [..., 3, 2C] ->
/// leaky(normalize(W x + EPS), U x) [..., 3, C].
torch::Tensor vnBlockTailReference(const torch::Tensor& both, double slope = kVnSlope);

/// Length of every VN vector of a channel-last [..., 3, C] tensor -> [..., C], summed as three
/// element-wise squares (torch's norm() over the short strided xyz axis is slow). A zero vector
/// gives ~1e-19 and gradient 0, as norm()'s subgradient.
torch::Tensor vnNormCl(const torch::Tensor& x);

/// F.normalize(x + eps) over the xyz axis of a channel-last tensor [..., 3, C] (spec §3.3 step 2).
torch::Tensor vnNormalizeCl(const torch::Tensor& x, double addEps);

/// VN-Linear (spec §3.1): child `map_to_feat` (Linear without bias).
class VNLinearImpl : public torch::nn::Module {
public:
  VNLinearImpl(int64_t inChannels, int64_t outChannels);
  torch::Tensor forward(const torch::Tensor& x);    ///< [N, C, 3] or [N, C, 3, K]
  torch::Tensor forwardCl(const torch::Tensor& x);  ///< [..., 3, C]
  torch::nn::Linear map_to_feat{nullptr};
};
TORCH_MODULE(VNLinear);

/// VN-LeakyReLU(C) with slope 0.2 (spec §3.2): child `map_to_dir` (C x C, no bias).
class VNLeakyReLUImpl : public torch::nn::Module {
public:
  explicit VNLeakyReLUImpl(int64_t channels);
  torch::Tensor forward(const torch::Tensor& x);
  torch::Tensor forwardCl(const torch::Tensor& x);
  torch::nn::Linear map_to_dir{nullptr};
};
TORCH_MODULE(VNLeakyReLU);

/// VN-LinearLeakyReLU (the "VN-block", spec §3.3): children `map_to_feat`, `map_to_dir`.
class VNLinearLeakyReLUImpl : public torch::nn::Module {
public:
  VNLinearLeakyReLUImpl(int64_t inChannels, int64_t outChannels);
  torch::Tensor forward(const torch::Tensor& x);
  torch::Tensor forwardCl(const torch::Tensor& x);
  /// forwardCl(cat([coarse[index], skip], channels)) without building the concatenation: the
  /// coarse part is multiplied before the gather (decoder nearest upsampling, spec §3.9).
  /// coarse [Nc, 3, Ca], index int64 [N], skip [N, 3, Cb] with Ca + Cb = inChannels.
  torch::Tensor forwardUpsampledCl(const torch::Tensor& coarse, const torch::Tensor& index,
                                   const torch::Tensor& skip);
  torch::nn::Linear map_to_feat{nullptr};
  torch::nn::Linear map_to_dir{nullptr};

private:
  torch::Tensor stackedWeight() const;              ///< [Wf; Wd], [2C, Cin]
  torch::Tensor tailCl(const torch::Tensor& both);  ///< normalise + leaky on [.., 3, 2C]
};
TORCH_MODULE(VNLinearLeakyReLU);

/// Output of the invariant layer.
struct VnStdResult {
  torch::Tensor xStd;   ///< [N, C, 3]: x projected on the frame (flatten to [N, 3C] channel-major)
  torch::Tensor frame;  ///< [N, 3, 3]: frame[n, xyz, k], columns (u1, u2, u1 x u2)
};

/// VN invariant layer with a normalised frame (spec §3.4): children `vn1`, `vn2` (VN blocks
/// C -> C/2 -> C/4) and `vn_lin` (plain Linear C/4 -> 2, no bias).
class VNStdFeatureImpl : public torch::nn::Module {
public:
  explicit VNStdFeatureImpl(int64_t channels);
  VnStdResult forward(const torch::Tensor& x);    ///< x [N, C, 3]
  VnStdResult forwardCl(const torch::Tensor& x);  ///< x [N, 3, C]; results as for forward()
  VNLinearLeakyReLU vn1{nullptr};
  VNLinearLeakyReLU vn2{nullptr};
  torch::nn::Linear vn_lin{nullptr};
};
TORCH_MODULE(VNStdFeature);

/// Number of trainable parameters of @p module (buffers excluded).
int64_t countParameters(const torch::nn::Module& module);

}  // namespace pare::learned
