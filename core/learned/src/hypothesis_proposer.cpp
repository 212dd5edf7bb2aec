#include "hypothesis_proposer.hpp"

#include <pare/error.hpp>

#include <algorithm>

namespace pare::learned {
namespace {

using torch::indexing::None;
using torch::indexing::Slice;

/// Entries of @p scores that are among the top-k of their column (dim 1) or row (dim 2) and
/// above @p threshold (the reference scatters the top-k values into zeros, then thresholds).
torch::Tensor topkAboveThreshold(const torch::Tensor& scores, int64_t k, int64_t dim,
                                 double threshold) {
  const int64_t kk = std::min<int64_t>(k, scores.size(dim));
  auto [values, indices] = scores.topk(kk, dim);
  return torch::zeros(scores.sizes(), torch::kBool).scatter_(dim, indices, values.gt(threshold));
}

/// Rows of @p table [P*K, ...] picked by triplet columns (patch, slot).
torch::Tensor gatherSlots(const torch::Tensor& table, const torch::Tensor& patch,
                          const torch::Tensor& slot, int64_t k) {
  return table.index_select(0, patch * k + slot);
}

/// [H, 4, 4] from rotations [H, 3, 3] and translations [H, 3].
torch::Tensor assembleTransforms(const torch::Tensor& rotations,
                                 const torch::Tensor& translations) {
  torch::Tensor t =
      torch::eye(4, rotations.options()).unsqueeze(0).repeat({rotations.size(0), 1, 1});
  t.index_put_({Slice(), Slice(None, 3), Slice(None, 3)}, rotations);
  t.index_put_({Slice(), Slice(None, 3), 3}, translations);
  return t;
}

/// Inlier mask [V] of one transform [4, 4] (reference apply_transform on [N, 3] points).
torch::Tensor inlierMask(const torch::Tensor& transform, const torch::Tensor& refPoints,
                         const torch::Tensor& srcPoints, double radius) {
  const torch::Tensor rotation = transform.index({Slice(None, 3), Slice(None, 3)});
  const torch::Tensor translation = transform.index({Slice(None, 3), 3});
  const torch::Tensor aligned = torch::matmul(srcPoints, rotation.transpose(-1, -2)) + translation;
  return torch::linalg_vector_norm(refPoints - aligned, 2, {1}, false, c10::nullopt).lt(radius);
}

/// Inlier masks [c, V] of @p hypotheses [c, 4, 4] (reference apply_transform, batched path).
torch::Tensor batchedInliers(const torch::Tensor& hypotheses, const torch::Tensor& refPoints,
                             const torch::Tensor& srcPoints, double radius) {
  const torch::Tensor rotation = hypotheses.index({Slice(), Slice(None, 3), Slice(None, 3)});
  const torch::Tensor translation = hypotheses.index({Slice(), None, Slice(None, 3), 3});
  const torch::Tensor aligned =
      torch::matmul(srcPoints.unsqueeze(0), rotation.transpose(-1, -2)) + translation;
  const torch::Tensor residual =
      torch::linalg_vector_norm(refPoints.unsqueeze(0) - aligned, 2, {2}, false, c10::nullopt);
  return residual.lt(radius);
}

/// Equivariant features [H, De, 3] of the given slots from [P, K, De, 3] or [N + 1, De, 3].
torch::Tensor gatherEquiv(const torch::Tensor& equiv, const torch::Tensor& knnIndices,
                          const torch::Tensor& patch, const torch::Tensor& slot) {
  const int64_t k = knnIndices.size(1);
  if (equiv.dim() == 4) {
    return gatherSlots(equiv.reshape({-1, equiv.size(2), equiv.size(3)}), patch, slot, k);
  }
  const torch::Tensor rows = gatherSlots(knnIndices.reshape({-1}), patch, slot, k);
  return equiv.index_select(0, rows);
}

void checkProposerInputs(const torch::Tensor& scores, const torch::Tensor& refPts,
                         const torch::Tensor& srcPts, const torch::Tensor& refMasks,
                         const torch::Tensor& srcMasks, const torch::Tensor& refIdx,
                         const torch::Tensor& srcIdx, const torch::Tensor& refEq,
                         const torch::Tensor& srcEq) {
  if (scores.dim() != 3 || scores.size(1) != scores.size(2)) {
    throw InvalidInput("proposeAndRefine: matching scores must be [P, K, K]");
  }
  const int64_t p = scores.size(0), k = scores.size(1);
  const auto slots = [&](const torch::Tensor& t) {
    return t.dim() >= 2 && t.size(0) == p && t.size(1) == k;
  };
  const bool ok = slots(refPts) && slots(srcPts) && refPts.dim() == 3 && srcPts.dim() == 3 &&
                  slots(refMasks) && slots(srcMasks) && slots(refIdx) && slots(srcIdx) &&
                  refMasks.scalar_type() == torch::kBool && srcMasks.scalar_type() == torch::kBool;
  if (!ok)
    throw InvalidInput(
        "proposeAndRefine: points [P, K, 3], masks (bool) and indices [P, K] expected");
  const auto equivOk = [&](const torch::Tensor& e) {
    return (e.dim() == 4 && slots(e) && e.size(3) == 3) || (e.dim() == 3 && e.size(2) == 3);
  };
  if (!equivOk(refEq) || !equivOk(srcEq) || refEq.size(-2) != srcEq.size(-2)) {
    throw InvalidInput(
        "proposeAndRefine: equivariant features must be [P, K, De, 3] or [N + 1, De, 3]");
  }
}

}  // namespace

CorrespondenceSets correspondenceSets(const torch::Tensor& scores, const torch::Tensor& refMasks,
                                      const torch::Tensor& srcMasks, int64_t topK, double threshold,
                                      int64_t numHypotheses, bool unionVoters) {
  const torch::Tensor valid =
      refMasks.unsqueeze(2).logical_and(srcMasks.unsqueeze(1));  // [P, K, K]
  torch::Tensor voters = topkAboveThreshold(scores, topK, 1, threshold);
  if (unionVoters) voters.logical_or_(topkAboveThreshold(scores, topK, 2, threshold));
  voters.logical_and_(valid);

  const int64_t rows = scores.size(1), cols = scores.size(2);
  const int64_t n = std::min<int64_t>(numHypotheses, valid.sum().item<int64_t>());
  const torch::Tensor flat = std::get<1>(scores.reshape({-1}).topk(n, 0, /*largest=*/true));
  const torch::Tensor patch = flat.div(rows * cols, "floor");
  const torch::Tensor inPatch = flat.remainder(rows * cols);
  const torch::Tensor refSlot = inPatch.div(cols, "floor");
  const torch::Tensor srcSlot = flat.remainder(rows);  // reference quirk: % K of the ref side
  torch::Tensor dense = torch::zeros_like(valid);
  dense.index_put_({patch, refSlot, srcSlot}, torch::ones({n}, torch::kBool));
  dense.logical_and_(valid);
  return {torch::nonzero(dense), torch::nonzero(voters)};
}

torch::Tensor rotationsFromFeatures(const torch::Tensor& refFeats, const torch::Tensor& srcFeats) {
  const int64_t h = srcFeats.size(0);
  // The reference computes Aᵀ·diag(1)·B; Aᵀ·I is exact, so one bmm on a contiguous Aᵀ is equal.
  const torch::Tensor m =
      torch::matmul(srcFeats.transpose(1, 2).contiguous(), refFeats);  // [H, 3, 3]
  auto [u, s, v] = torch::svd(m);
  const torch::Tensor ut = u.transpose(1, 2);
  const torch::Tensor det = torch::det(torch::matmul(v, ut));
  torch::Tensor fix = torch::eye(3, m.options()).unsqueeze(0).repeat({h, 1, 1});
  fix.index_put_({Slice(), 2, 2}, det);
  return torch::matmul(torch::matmul(v, fix), ut);
}

torch::Tensor hypothesesFromFeatures(const torch::Tensor& refFeats, const torch::Tensor& srcFeats,
                                     const torch::Tensor& refPoints,
                                     const torch::Tensor& srcPoints) {
  const torch::Tensor rotations = rotationsFromFeatures(refFeats, srcFeats);
  const torch::Tensor aligned = torch::einsum("bmn,bn->bm", {rotations, srcPoints});
  return assembleTransforms(rotations, refPoints - aligned);
}

torch::Tensor inlierRatios(const torch::Tensor& hypotheses, const torch::Tensor& refPoints,
                           const torch::Tensor& srcPoints, double radius, int64_t chunk) {
  const int64_t h = hypotheses.size(0), v = srcPoints.size(0);
  if (v == 0) return torch::zeros({h}, hypotheses.options());
  if (chunk <= 0)
    chunk = std::clamp<int64_t>((int64_t{1} << 22) / v, 1, 128);  // <= ~50 MB residuals
  std::vector<torch::Tensor> parts;
  for (int64_t begin = 0; begin < h; begin += chunk) {
    const torch::Tensor hyp = hypotheses.narrow(0, begin, std::min(chunk, h - begin));
    parts.push_back(batchedInliers(hyp, refPoints, srcPoints, radius).to(torch::kFloat).mean(1));
  }
  return parts.empty() ? torch::zeros({0}, hypotheses.options()) : torch::cat(parts);
}

torch::Tensor weightedProcrustes(const torch::Tensor& srcPoints, const torch::Tensor& refPoints,
                                 const torch::Tensor& weights) {
  const torch::Tensor src = srcPoints.unsqueeze(0), ref = refPoints.unsqueeze(0);  // [1, N, 3]
  torch::Tensor w = weights.defined() ? weights.unsqueeze(0) : torch::ones_like(src.select(2, 0));
  w = torch::where(w.lt(0.0), torch::zeros_like(w), w);
  w = (w / (torch::sum(w, 1, true) + 1e-5)).unsqueeze(2);          // [1, N, 1]
  const torch::Tensor srcCentroid = torch::sum(src * w, 1, true);  // [1, 1, 3]
  const torch::Tensor refCentroid = torch::sum(ref * w, 1, true);
  const torch::Tensor m =
      torch::matmul((src - srcCentroid).permute({0, 2, 1}), w * (ref - refCentroid));
  auto [u, s, v] = torch::svd(m);
  const torch::Tensor ut = u.transpose(1, 2);
  torch::Tensor fix = torch::eye(3, m.options()).unsqueeze(0);
  fix.index_put_({Slice(), 2, 2}, torch::sign(torch::det(torch::matmul(v, ut))));
  const torch::Tensor r = torch::matmul(torch::matmul(v, fix), ut);
  const torch::Tensor t =
      (refCentroid.permute({0, 2, 1}) - torch::matmul(r, srcCentroid.permute({0, 2, 1})))
          .squeeze(2);
  return assembleTransforms(r, t).squeeze(0);
}

void selectAndRefine(const torch::Tensor& hypotheses, const torch::Tensor& refPoints,
                     const torch::Tensor& srcPoints, const torch::Tensor& scores,
                     const ParenetConfig& config, ProposerOutput& out) {
  out.refineWeights.clear();
  out.refineTransforms.clear();
  const double radius = config.acceptanceRadius;
  out.inlierRatio = inlierRatios(hypotheses, refPoints, srcPoints, radius);
  if (hypotheses.size(0) == 0) {
    out.best = -1;
    out.estimatedTransform = torch::eye(4, torch::kFloat);
    return;
  }
  out.best = out.inlierRatio.argmax().item<int64_t>();
  torch::Tensor estimate = hypotheses[out.best];
  if (srcPoints.size(0) > 0) {
    for (int step = 0; step < std::max(1, config.numRefinementSteps); ++step) {
      // Step 0 reuses the batched verification path (as the reference), later steps the 2-D one.
      const torch::Tensor mask = step == 0 ? batchedInliers(hypotheses.narrow(0, out.best, 1),
                                                            refPoints, srcPoints, radius)[0]
                                           : inlierMask(estimate, refPoints, srcPoints, radius);
      const torch::Tensor w = scores * mask.to(torch::kFloat);
      estimate = weightedProcrustes(srcPoints, refPoints, w);
      out.refineWeights.push_back(w);
      out.refineTransforms.push_back(estimate);
    }
  }
  out.estimatedTransform = estimate.clone();
}

ProposerOutput proposeAndRefine(const torch::Tensor& matchingScores,
                                const torch::Tensor& refKnnPoints,
                                const torch::Tensor& srcKnnPoints, const torch::Tensor& refKnnMasks,
                                const torch::Tensor& srcKnnMasks,
                                const torch::Tensor& refKnnIndices,
                                const torch::Tensor& srcKnnIndices,
                                const torch::Tensor& refKnnEquiv, const torch::Tensor& srcKnnEquiv,
                                const ParenetConfig& config) {
  checkProposerInputs(matchingScores, refKnnPoints, srcKnnPoints, refKnnMasks, srcKnnMasks,
                      refKnnIndices, srcKnnIndices, refKnnEquiv, srcKnnEquiv);
  const int64_t k = matchingScores.size(1);
  const CorrespondenceSets sets =
      correspondenceSets(matchingScores, refKnnMasks, srcKnnMasks, config.fineTopK,
                         config.confidenceThreshold, config.numHypotheses, config.unionVoters);
  ProposerOutput out;
  out.corrTriplets = sets.dense;
  out.voterTriplets = sets.voters;
  const torch::Tensor refPts = refKnnPoints.reshape({-1, 3}),
                      srcPts = srcKnnPoints.reshape({-1, 3});
  const torch::Tensor flatScores = matchingScores.reshape({-1});
  const auto scoreAt = [&](const torch::Tensor& tri) {
    return flatScores.index_select(
        0, (tri.select(1, 0) * k + tri.select(1, 1)) * k + tri.select(1, 2));
  };
  const torch::Tensor dp = sets.dense.select(1, 0), dr = sets.dense.select(1, 1),
                      ds = sets.dense.select(1, 2);
  out.refCorrPoints = gatherSlots(refPts, dp, dr, k);
  out.srcCorrPoints = gatherSlots(srcPts, dp, ds, k);
  out.corrScores = scoreAt(sets.dense);
  out.refCorrPointIndices = gatherSlots(refKnnIndices.reshape({-1}), dp, dr, k);
  out.srcCorrPointIndices = gatherSlots(srcKnnIndices.reshape({-1}), dp, ds, k);

  const torch::Tensor refEq = gatherEquiv(refKnnEquiv, refKnnIndices, dp, dr);
  const torch::Tensor srcEq = gatherEquiv(srcKnnEquiv, srcKnnIndices, dp, ds);
  out.hypotheses = hypothesesFromFeatures(refEq, srcEq, out.refCorrPoints, out.srcCorrPoints);

  const torch::Tensor vp = sets.voters.select(1, 0);
  const torch::Tensor voterRef = gatherSlots(refPts, vp, sets.voters.select(1, 1), k);
  const torch::Tensor voterSrc = gatherSlots(srcPts, vp, sets.voters.select(1, 2), k);
  selectAndRefine(out.hypotheses, voterRef, voterSrc, scoreAt(sets.voters), config, out);
  return out;
}

}  // namespace pare::learned
