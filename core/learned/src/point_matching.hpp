#pragma once
// Private: PointDualMatching, the dual-softmax point matching with saliency
// (parenet-spec.md §5.2; reference module `point_matching`, child `proj1`).

#include <torch/torch.h>

#include <cstdint>

namespace pare::learned {

/// Z = softmax_src(M) ⊙ softmax_ref(M) ⊙ σ_ref σ_srcᵀ with M = proj1(x_ref) proj1(x_src)ᵀ / √dim.
/// Parameter keys: `proj1.weight` [dim, dim], `proj1.bias` [dim].
class PointDualMatchingImpl : public torch::nn::Module {
public:
  /// @param dim invariant fine feature width (3·d̃: 255 for 3DMatch, 63 for KITTI).
  explicit PointDualMatchingImpl(int64_t dim);

  /// @param refFeats, srcFeats [P, K, dim] patch features (padded slots: any finite value)
  /// @param refMasks, srcMasks [P, K] bool, valid slots (every patch needs ≥ 1 valid slot)
  /// @param refScores, srcScores [P, K] saliency of the slots (0 on padded slots)
  /// @return [P, K, K] matching scores, exactly 0 where a slot is invalid.
  /// @note Argument order differs from the reference forward (feats, scores, masks): masks come
  ///       before scores here; passing non-bool masks throws pare::InvalidInput.
  torch::Tensor forward(const torch::Tensor& refFeats, const torch::Tensor& srcFeats,
                        const torch::Tensor& refMasks, const torch::Tensor& srcMasks,
                        const torch::Tensor& refScores, const torch::Tensor& srcScores);

  /// proj1 applied to [..., dim] features. Projecting all N1 fine features once and gathering
  /// the patches afterwards gives the same valid scores as forward() (padded slots never reach a
  /// valid entry), at half the cost.
  torch::Tensor project(const torch::Tensor& feats);

  /// Same scores as forward() from per-cloud features: projects @p refCloudFeats [Nr, dim] and
  /// @p srcCloudFeats [Ns, dim] once, appends the zero padding row and gathers the patches by
  /// @p refKnnIndices / @p srcKnnIndices [P, K] (sentinel Nr / Ns allowed). About 3.7x fewer
  /// FLOPs than forward() on gathered 3DMatch patches; differs from it only by GEMM rounding.
  torch::Tensor forwardFromClouds(const torch::Tensor& refCloudFeats,
                                  const torch::Tensor& srcCloudFeats,
                                  const torch::Tensor& refKnnIndices,
                                  const torch::Tensor& srcKnnIndices, const torch::Tensor& refMasks,
                                  const torch::Tensor& srcMasks, const torch::Tensor& refScores,
                                  const torch::Tensor& srcScores);

  /// forward() on features already passed through project().
  torch::Tensor matchProjected(const torch::Tensor& refProj, const torch::Tensor& srcProj,
                               const torch::Tensor& refMasks, const torch::Tensor& srcMasks,
                               const torch::Tensor& refScores, const torch::Tensor& srcScores);

  torch::nn::Linear proj1{nullptr};
};
TORCH_MODULE(PointDualMatching);

}  // namespace pare::learned
