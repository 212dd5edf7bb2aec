#include "losses.hpp"

namespace pare::learned {
namespace {

torch::Tensor applyTransform(const torch::Tensor& points, const torch::Tensor& T) {
  const torch::Tensor R = T.narrow(0, 0, 3).narrow(1, 0, 3).to(points.dtype());
  const torch::Tensor t = T.narrow(0, 0, 3).select(1, 3).to(points.dtype());
  return torch::matmul(points, R.t()) + t;
}

/// Mean over the true entries of @p mask of @p values, or an (autograd-friendly) zero.
torch::Tensor maskedMean(const torch::Tensor& values, const torch::Tensor& mask) {
  const auto n = mask.sum();
  if (n.item<int64_t>() == 0) return values.sum() * 0.0;
  return values.masked_select(mask).mean();
}

}  // namespace

GtNodeCorrespondences gtNodeCorrespondences(
    const torch::Tensor& refNodes, const torch::Tensor& srcNodes, const torch::Tensor& refKnnPoints,
    const torch::Tensor& srcKnnPoints, const torch::Tensor& refKnnMasks,
    const torch::Tensor& srcKnnMasks, const torch::Tensor& refNodeMasks,
    const torch::Tensor& srcNodeMasks, const torch::Tensor& T_gt, double radius) {
  torch::NoGradGuard noGrad;
  const torch::Tensor sNodes = applyTransform(srcNodes, T_gt);
  const torch::Tensor sKnn = applyTransform(srcKnnPoints, T_gt);
  // Patch radius = max distance from the node to its valid points (0 if none).
  const auto patchRadius = [](const torch::Tensor& nodes, const torch::Tensor& knn,
                              const torch::Tensor& masks) {
    const torch::Tensor d = (knn - nodes.unsqueeze(1)).norm(2, -1) * masks.to(knn.dtype());
    return std::get<0>(d.max(1));
  };
  const torch::Tensor rr = patchRadius(refNodes, refKnnPoints, refKnnMasks);
  const torch::Tensor rs = patchRadius(sNodes, sKnn, srcKnnMasks);
  const torch::Tensor nodeDist = torch::cdist(refNodes, sNodes);
  const torch::Tensor candidates = (rr.unsqueeze(1) + rs.unsqueeze(0) + radius - nodeDist > 0) &
                                   refNodeMasks.unsqueeze(1) & srcNodeMasks.unsqueeze(0);
  const torch::Tensor idx = candidates.nonzero();  // row-major order
  GtNodeCorrespondences out;
  if (idx.size(0) == 0) {
    out.indices = torch::empty({0, 2}, torch::kLong);
    out.overlaps = torch::empty({0}, refNodes.options());
    return out;
  }
  const torch::Tensor ri = idx.select(1, 0), si = idx.select(1, 1);
  const torch::Tensor a = refKnnPoints.index_select(0, ri),
                      b = sKnn.index_select(0, si);  // [C,K,3]
  const torch::Tensor ma = refKnnMasks.index_select(0, ri),
                      mb = srcKnnMasks.index_select(0, si);  // [C,K]
  const torch::Tensor close = (torch::cdist(a, b) < radius) & ma.unsqueeze(2) & mb.unsqueeze(1);
  const torch::Tensor refOverlap =
      close.any(2).sum(1).to(a.dtype()) / ma.sum(1).clamp_min(1).to(a.dtype());
  const torch::Tensor srcOverlap =
      close.any(1).sum(1).to(a.dtype()) / mb.sum(1).clamp_min(1).to(a.dtype());
  const torch::Tensor overlap = (refOverlap + srcOverlap) / 2;
  const torch::Tensor keep = overlap > 0;
  out.indices = idx.index({keep});
  out.overlaps = overlap.index({keep});
  return out;
}

torch::Tensor coarseCircleLoss(const torch::Tensor& refFeats, const torch::Tensor& srcFeats,
                               const GtNodeCorrespondences& gt, int64_t numRef, int64_t numSrc,
                               const ParenetConfig& c) {
  torch::Tensor overlaps = torch::zeros({numRef, numSrc}, refFeats.options());
  if (gt.indices.size(0) > 0) {
    overlaps.index_put_({gt.indices.select(1, 0), gt.indices.select(1, 1)},
                        gt.overlaps.to(refFeats.dtype()));
  }
  const torch::Tensor pos = overlaps > c.gtOverlapThreshold;
  const torch::Tensor neg = overlaps == 0;
  const torch::Tensor posScales = torch::sqrt(overlaps * pos.to(overlaps.dtype()));
  const torch::Tensor d =
      torch::sqrt((2.0 - 2.0 * torch::matmul(refFeats, srcFeats.t())).clamp_min(0.0));
  const torch::Tensor rowMask = pos.any(1) & neg.any(1);
  const torch::Tensor colMask = pos.any(0) & neg.any(0);
  torch::Tensor wPos, wNeg;
  {
    torch::NoGradGuard noGrad;  // weights are detached (spec §6.2)
    wPos = (d - c.circlePositiveOptimal).clamp_min(0.0) * posScales * pos.to(d.dtype());
    wNeg = (c.circleNegativeOptimal - d).clamp_min(0.0) * neg.to(d.dtype());
  }
  const double g = c.circleLogScale;
  const torch::Tensor lp = g * (d - c.circlePositiveMargin) * wPos;
  const torch::Tensor ln = g * (c.circleNegativeMargin - d) * wNeg;
  const torch::Tensor rowLoss =
      torch::softplus(torch::logsumexp(lp, 1) + torch::logsumexp(ln, 1)) / g;
  const torch::Tensor colLoss =
      torch::softplus(torch::logsumexp(lp, 0) + torch::logsumexp(ln, 0)) / g;
  return (maskedMean(rowLoss, rowMask) + maskedMean(colLoss, colMask)) / 2;
}

PatchPairMaps patchPairMaps(const torch::Tensor& refKnnPoints, const torch::Tensor& srcKnnPoints,
                            const torch::Tensor& refKnnMasks, const torch::Tensor& srcKnnMasks,
                            const torch::Tensor& T_gt, const ParenetConfig& c) {
  torch::NoGradGuard noGrad;
  const torch::Tensor s = applyTransform(srcKnnPoints, T_gt);
  const torch::Tensor diff = refKnnPoints.unsqueeze(2) - s.unsqueeze(1);  // [P,K,K,3]
  const torch::Tensor d2 = diff.pow(2).sum(-1);
  const torch::Tensor valid = refKnnMasks.unsqueeze(2) & srcKnnMasks.unsqueeze(1);
  PatchPairMaps m;
  m.positive = valid & (d2 < c.finePositiveRadius * c.finePositiveRadius);
  m.negative = valid & (d2 > c.fineNegativeRadius * c.fineNegativeRadius);
  return m;
}

torch::Tensor pointMatchingLoss(const torch::Tensor& scores, const PatchPairMaps& maps,
                                const torch::Tensor& refKnnMasks, const torch::Tensor& srcKnnMasks,
                                const torch::Tensor& refSal, const torch::Tensor& srcSal) {
  constexpr double kEps = 1e-12;
  const torch::Tensor pos = maps.positive;
  const torch::Tensor unmatchedRef = refKnnMasks & ~pos.any(2);
  const torch::Tensor unmatchedSrc = srcKnnMasks & ~pos.any(1);
  const torch::Tensor lPos = maskedMean(torch::log(scores.clamp_min(kEps)), pos);
  const torch::Tensor lRef = maskedMean(torch::log((1.0 - refSal).clamp_min(kEps)), unmatchedRef);
  const torch::Tensor lSrc = maskedMean(torch::log((1.0 - srcSal).clamp_min(kEps)), unmatchedSrc);
  return -(lPos + 0.5 * lRef + 0.5 * lSrc);
}

torch::Tensor rotationLoss(const torch::Tensor& refEquiv, const torch::Tensor& srcEquiv,
                           const PatchPairMaps& maps, const torch::Tensor& R_gt,
                           const ParenetConfig& c) {
  if (!maps.positive.any().item<bool>()) return (refEquiv.sum() + srcEquiv.sum()) * 0.0;
  const torch::Tensor R = R_gt.to(srcEquiv.dtype());
  const torch::Tensor rotSrc = torch::matmul(srcEquiv, R.t());  // b -> R b for row vectors
  const auto channelDistances = [&](const torch::Tensor& mask) {
    const torch::Tensor idx = mask.nonzero();  // [n,3] (patch, ref slot, src slot)
    const torch::Tensor a = refEquiv.index({idx.select(1, 0), idx.select(1, 1)});  // [n,D,3]
    const torch::Tensor b = rotSrc.index({idx.select(1, 0), idx.select(1, 2)});
    return (b - a).norm(2, -1);  // [n,D]
  };
  const torch::Tensor lPos =
      (channelDistances(maps.positive) - c.rotationPositiveMargin).clamp_min(0.0).mean();
  torch::Tensor lNeg = lPos * 0.0;
  if (maps.negative.any().item<bool>()) {
    lNeg = (c.rotationNegativeMargin - channelDistances(maps.negative)).clamp_min(0.0).mean();
  }
  return lPos + lNeg;
}

}  // namespace pare::learned
