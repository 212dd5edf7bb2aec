#pragma once
// Private: PARE-Net training targets and losses (spec §6), following the reference code where it
// differs from the paper (§11 rows 5, 6).

#include <pare/learned/parenet_config.hpp>

#include <torch/torch.h>

namespace pare::learned {

/// GT superpoint correspondences (spec §6.1). Nodes/patch points are per cloud; src ones are
/// mapped by T_gt ([4,4]) first. Patch masks mark valid slots. Returns ([G,2] long (ref, src) in
/// row-major candidate order, [G] overlaps > 0).
struct GtNodeCorrespondences {
  torch::Tensor indices;
  torch::Tensor overlaps;
};
GtNodeCorrespondences gtNodeCorrespondences(
    const torch::Tensor& refNodes, const torch::Tensor& srcNodes, const torch::Tensor& refKnnPoints,
    const torch::Tensor& srcKnnPoints, const torch::Tensor& refKnnMasks,
    const torch::Tensor& srcKnnMasks, const torch::Tensor& refNodeMasks,
    const torch::Tensor& srcNodeMasks, const torch::Tensor& T_gt, double radius);

/// Overlap-aware circle loss on all node pairs (spec §6.2). Features are L2-normalised
/// [M_ref, o], [M_src, o]. 0 when no row or column has both a positive and a negative.
torch::Tensor coarseCircleLoss(const torch::Tensor& refFeats, const torch::Tensor& srcFeats,
                               const GtNodeCorrespondences& gt, int64_t numRef, int64_t numSrc,
                               const ParenetConfig& config);

/// Positive / negative slot maps of patch pairs (spec §6.3/§6.4): src patch points mapped by T_gt.
struct PatchPairMaps {
  torch::Tensor positive;  ///< [P,K,K] bool: both valid, squared distance < r_pos²
  torch::Tensor negative;  ///< [P,K,K] bool: both valid, squared distance > r_neg²
};
PatchPairMaps patchPairMaps(const torch::Tensor& refKnnPoints, const torch::Tensor& srcKnnPoints,
                            const torch::Tensor& refKnnMasks, const torch::Tensor& srcKnnMasks,
                            const torch::Tensor& T_gt, const ParenetConfig& config);

/// Point matching loss (spec §6.3): −[mean log Z over positives + ½ mean log(1−σ_ref) over
/// unmatched valid ref slots + ½ mean log(1−σ_src) over unmatched valid src slots]; empty terms are
/// skipped and logs are clamped at 1e-12 (documented deviation from the reference, which gives
/// NaN).
torch::Tensor pointMatchingLoss(const torch::Tensor& matchingScores, const PatchPairMaps& maps,
                                const torch::Tensor& refKnnMasks, const torch::Tensor& srcKnnMasks,
                                const torch::Tensor& refKnnSaliency,
                                const torch::Tensor& srcKnnSaliency);

/// Contrastive rotation loss (spec §6.4) on equivariant patch features [P,K,D,3]: per-channel
/// distances ‖R_gt b_c − a_c‖ (not squared); hinge at α for positives, β for negatives.
torch::Tensor rotationLoss(const torch::Tensor& refKnnEquiv, const torch::Tensor& srcKnnEquiv,
                           const PatchPairMaps& maps, const torch::Tensor& R_gt,
                           const ParenetConfig& config);

}  // namespace pare::learned
