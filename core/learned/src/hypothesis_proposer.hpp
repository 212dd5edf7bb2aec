#pragma once
// Private: fine correspondences, feature-based hypotheses, selection and weighted-Procrustes
// refinement (parenet-spec.md §5.3-§5.6, fixtures README §5.5). Everything here runs without
// gradients; call it under torch::NoGradGuard. Float32 CPU tensors.

#include <pare/learned/parenet_config.hpp>

#include <torch/torch.h>

#include <cstdint>
#include <vector>

namespace pare::learned {

/// Everything the proposer produces. H = dense (output) set, V = voter set.
struct ProposerOutput {
  torch::Tensor corrTriplets;         ///< [H, 3] long (patch, ref slot, src slot), row-major order
  torch::Tensor refCorrPoints;        ///< [H, 3]
  torch::Tensor srcCorrPoints;        ///< [H, 3]
  torch::Tensor corrScores;           ///< [H]
  torch::Tensor refCorrPointIndices;  ///< [H] long, local L1 index (from refKnnIndices)
  torch::Tensor srcCorrPointIndices;  ///< [H] long, local L1 index (from srcKnnIndices)
  torch::Tensor voterTriplets;        ///< [V, 3] long, row-major order
  torch::Tensor hypotheses;           ///< [H, 4, 4], one per dense correspondence
  torch::Tensor inlierRatio;          ///< [H] fraction of voters within the acceptance radius
  int64_t best = -1;                  ///< first argmax of inlierRatio; -1 when H is empty
  std::vector<torch::Tensor> refineWeights;     ///< [V] weights of each Procrustes call
  std::vector<torch::Tensor> refineTransforms;  ///< [4, 4] result of each Procrustes call
  torch::Tensor estimatedTransform;             ///< [4, 4] T_ref_src (identity when H is empty)
};

/// The two correspondence sets (§5.3) as (patch, ref slot, src slot) triplets.
struct CorrespondenceSets {
  torch::Tensor dense;   ///< [H, 3] long
  torch::Tensor voters;  ///< [V, 3] long
};

/// Dense set: top min(@p numHypotheses, #valid) of the flattened @p scores [P, K, K], decoded with
/// src slot = flat % K (the reference quirk; right because both sides have K slots), AND-ed with
/// the valid mask, returned in row-major nonzero order (not top-k order).
/// Voters: Z > @p threshold among the per-src-column top-@p topK, AND valid; with @p unionVoters
/// the per-ref-row top-k entries are OR-ed in (the reference never uses them).
CorrespondenceSets correspondenceSets(const torch::Tensor& scores, const torch::Tensor& refMasks,
                                      const torch::Tensor& srcMasks, int64_t topK, double threshold,
                                      int64_t numHypotheses, bool unionVoters = false);

/// Kabsch rotations [H, 3, 3] minimising Σ_c ‖R a_c − b_c‖² for @p srcFeats A and @p refFeats B
/// ([H, De, 3] each): M = AᵀB = U S Vᵀ (torch::svd), R = V diag(1, 1, det(V Uᵀ)) Uᵀ with the raw
/// determinant value, as the reference does.
torch::Tensor rotationsFromFeatures(const torch::Tensor& refFeats, const torch::Tensor& srcFeats);

/// [H, 4, 4] hypotheses: R from rotationsFromFeatures, t = q − R p for @p refPoints q and
/// @p srcPoints p ([H, 3]).
torch::Tensor hypothesesFromFeatures(const torch::Tensor& refFeats, const torch::Tensor& srcFeats,
                                     const torch::Tensor& refPoints,
                                     const torch::Tensor& srcPoints);

/// Fraction of voters with ‖R p + t − q‖ < @p radius (strict) for each of the [H, 4, 4]
/// @p hypotheses; processed @p chunk hypotheses at a time (0 = automatic, ≤ 128).
torch::Tensor inlierRatios(const torch::Tensor& hypotheses, const torch::Tensor& refPoints,
                           const torch::Tensor& srcPoints, double radius, int64_t chunk = 0);

/// Weighted Procrustes T [4, 4] mapping @p srcPoints onto @p refPoints ([N, 3]): negative
/// weights are zeroed, w / (Σw + 1e-5), weighted centroids, M = Σ w p̄ q̄ᵀ = U S Vᵀ,
/// R = V diag(1, 1, sign det(V Uᵀ)) Uᵀ, t = c_q − R c_p. Undefined @p weights = all ones.
torch::Tensor weightedProcrustes(const torch::Tensor& srcPoints, const torch::Tensor& refPoints,
                                 const torch::Tensor& weights = {});

/// Selection (§5.5) and refinement (§5.6) of @p hypotheses [H, 4, 4] against the voters
/// (@p refPoints, @p srcPoints [V, 3], @p scores [V]). Fills out.inlierRatio, best,
/// refineWeights, refineTransforms and estimatedTransform; does nothing else.
/// With no voters every ratio is 0, best = 0 and the estimate is hypothesis 0 (no refinement).
void selectAndRefine(const torch::Tensor& hypotheses, const torch::Tensor& refPoints,
                     const torch::Tensor& srcPoints, const torch::Tensor& scores,
                     const ParenetConfig& config, ProposerOutput& out);

/// The whole §5.3-§5.6 chain on the gathered patches.
/// @param matchingScores [P, K, K] dual-matching output
/// @param refKnnPoints, srcKnnPoints [P, K, 3] patch points (padded slots zero)
/// @param refKnnMasks, srcKnnMasks [P, K] bool
/// @param refKnnIndices, srcKnnIndices [P, K] long local L1 indices (sentinel N allowed)
/// @param refKnnEquiv, srcKnnEquiv equivariant features, either gathered per patch slot
///        [P, K, De, 3] or per cloud [N + 1, De, 3] (zero padding row last; then the knn indices
///        are used to pick the rows, which avoids gathering all P·K slots)
/// @param config fineTopK, confidenceThreshold, numHypotheses, acceptanceRadius,
///        numRefinementSteps, unionVoters
/// @throws pare::InvalidInput on inconsistent shapes.
ProposerOutput proposeAndRefine(const torch::Tensor& matchingScores,
                                const torch::Tensor& refKnnPoints,
                                const torch::Tensor& srcKnnPoints, const torch::Tensor& refKnnMasks,
                                const torch::Tensor& srcKnnMasks,
                                const torch::Tensor& refKnnIndices,
                                const torch::Tensor& srcKnnIndices,
                                const torch::Tensor& refKnnEquiv, const torch::Tensor& srcKnnEquiv,
                                const ParenetConfig& config);

}  // namespace pare::learned
