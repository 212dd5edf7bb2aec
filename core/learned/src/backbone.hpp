#pragma once
// Private: the PARE-Conv FPN backbone (parenet-spec.md §3.9). Parameter keys equal the reference
// state-dict keys without the "backbone." prefix: encoder2_1 ... encoder4_3, coarse_RI_head,
// coarse_std_feature, decoder3, decoder2, RI_head, RE_head, fine_std_feature, matching_score_proj.
//
// Internally every VN tensor is channel-last [N, 3, C]; the outputs below are channel-first
// [N, C, 3] (contiguous) like the reference. Inference runs the fused conv kernels (eval mode and
// torch::NoGradGuard); training / grad mode falls back to the differentiable reference ops.

#include <pare/learned/parenet_config.hpp>

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "pare_conv.hpp"
#include "vn_layers.hpp"

namespace pare::learned {

/// The stacked point pyramid of one pair (ref rows first, then src), as in the fixtures' inputs/.
struct PyramidTensors {
  std::array<torch::Tensor, 4> points;            ///< float [N_l, 3], l = 0..3
  std::array<std::array<int64_t, 2>, 4> lengths;  ///< {n_ref, n_src} per level
  std::array<torch::Tensor, 3>
      neighbors;  ///< neighbors[l-1] = self kNN of level l, int64 [N_l, 35]
  std::array<torch::Tensor, 3>
      subsampling;  ///< subsampling[l]: level l+1 queries into level l, [N_{l+1}, 35]
  std::array<torch::Tensor, 2>
      upsampling;  ///< upsampling[l]: nearest level l+2 point of each level l+1 point, [N_{l+1}, 1]
};

struct BackboneOutput {
  torch::Tensor
      featsL1;  ///< [N1, 64, 3]  encoder output S1.3 (equivariant features for hypotheses)
  torch::Tensor featsL2;   ///< [N2, 128, 3]
  torch::Tensor featsL3;   ///< [N3, 256, 3]
  torch::Tensor riFeatsC;  ///< [N3, 768]   coarse invariant features
  torch::Tensor riFeatsF;  ///< [N1, 3·d̃]   fine invariant features (255 / 63)
  torch::Tensor reFeatsF;  ///< [N1, d̃, 3]  RE_head output (training equivariant features)
  torch::Tensor mScores;   ///< [N1]        sigmoid saliency
};

/// Optional intermediate tensors (channel-first), named like the fixtures' backbone/ files.
struct BackboneTaps {
  std::array<torch::Tensor, 9> encoderOut;  ///< enc2_1 ... enc4_3 outputs
  torch::Tensor coarseRiHeadOut;            ///< [N3, 256, 3]
  torch::Tensor coarseFrame;                ///< [N3, 3, 3]
  torch::Tensor decoder3Out;                ///< [N2, 128, 3]
  torch::Tensor decoder2Out;                ///< [N1, d̃, 3]
  torch::Tensor riHeadOut;                  ///< [N1, d̃, 3]
  torch::Tensor fineFrame;                  ///< [N1, 3, 3]
  torch::Tensor matchingLogits;             ///< [N1, 1]
};

class BackboneImpl : public torch::nn::Module {
public:
  explicit BackboneImpl(const ParenetConfig& config);

  /// Full backbone on a stacked pyramid. @p taps, when given, receives the intermediates.
  /// @throws pare::InvalidInput on inconsistent pyramid shapes or indices.
  BackboneOutput forward(const PyramidTensors& pyramid, BackboneTaps* taps = nullptr);

  /// One encoder stage (level 1, 2 or 3; three blocks), channel-last. @p inputCl is the previous
  /// stage's output [N_{l-1}, 3, C] (ignored for level 1).
  torch::Tensor encodeStageCl(int level, const PyramidTensors& pyramid,
                              const torch::Tensor& inputCl, BackboneTaps* taps = nullptr);

  /// Coarse head, decoder and fine heads from channel-last encoder outputs. The featsL* fields of
  /// the result are filled from the inputs.
  BackboneOutput headsCl(const PyramidTensors& pyramid, const torch::Tensor& f1Cl,
                         const torch::Tensor& f2Cl, const torch::Tensor& f3Cl,
                         BackboneTaps* taps = nullptr);

  /// Trainable parameters per top-level module (reference names, declaration order).
  [[nodiscard]] std::vector<std::pair<std::string, int64_t>> parameterCounts() const;
  /// The spec §9 "backbone total" (1 511 152 for 3DMatch, 1 464 592 for KITTI). §9 counts the
  /// saliency head matching_score_proj (256 / 64) under hypothesis generation, so it is excluded
  /// unless @p includeSaliencyHead.
  [[nodiscard]] int64_t parameterCount(bool includeSaliencyHead = false) const;

  /// Wall time [s] of each block / head group of the last forward(), in execution order.
  [[nodiscard]] const std::vector<std::pair<std::string, double>>& lastTimings() const {
    return timings_;
  }

  void setConvImplementation(ConvImplementation impl);

  PareConvBlock encoder2_1{nullptr};
  PareConvResBlock encoder2_2{nullptr}, encoder2_3{nullptr};
  PareConvResBlock encoder3_1{nullptr}, encoder3_2{nullptr}, encoder3_3{nullptr};
  PareConvResBlock encoder4_1{nullptr}, encoder4_2{nullptr}, encoder4_3{nullptr};
  VNLinear coarse_RI_head{nullptr};
  VNStdFeature coarse_std_feature{nullptr};
  VNLinearLeakyReLU decoder3{nullptr}, decoder2{nullptr};
  VNLinear RI_head{nullptr}, RE_head{nullptr};
  VNStdFeature fine_std_feature{nullptr};
  torch::nn::Linear matching_score_proj{nullptr};

private:
  std::vector<PareConvBase*> convBlocks();
  std::vector<std::pair<std::string, double>> timings_;
};
TORCH_MODULE(Backbone);

/// Human-readable labels of the spec §9 rows for parameterCounts() names (e.g. "encoder2_1" ->
/// "S1.1 geometric conv"); unknown names map to themselves.
std::string backboneModuleLabel(const std::string& name);

}  // namespace pare::learned
