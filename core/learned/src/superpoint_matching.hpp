#pragma once
// Private: superpoint (coarse node) matching at inference (parenet-spec.md §4.6).

#include <torch/torch.h>

#include <cstdint>

namespace pare::learned {

/// Node correspondences in descending score order (indices are original node indices).
struct NodeCorrespondences {
  torch::Tensor refIndices;  ///< [P] long
  torch::Tensor srcIndices;  ///< [P] long
  torch::Tensor scores;      ///< [P] float, dual-normalised score
};

/// Keeps the valid nodes, scores S = exp(−clamp(2 − 2⟨r, s⟩, 0)) on the unit features, applies the
/// dual normalisation (S / row sums) ⊙ (S / column sums) and returns the top
/// min(@p numCorrespondences, |S|) entries; flat index i decodes to (i / n_src, i % n_src).
/// @p refFeats [Mr, C], @p srcFeats [Ms, C] (L2-normalised rows), @p refMasks [Mr], @p srcMasks
/// [Ms] bool (undefined tensors mean "all valid").
/// @throws pare::InvalidInput on bad shapes or when either side has no valid node.
NodeCorrespondences superpointMatching(const torch::Tensor& refFeats, const torch::Tensor& srcFeats,
                                       const torch::Tensor& refMasks, const torch::Tensor& srcMasks,
                                       int64_t numCorrespondences);

}  // namespace pare::learned
