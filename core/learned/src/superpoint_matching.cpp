#include "superpoint_matching.hpp"

#include <pare/error.hpp>

#include <algorithm>

namespace pare::learned {
namespace {

torch::Tensor validIndices(const torch::Tensor& masks, int64_t count) {
  if (!masks.defined()) return torch::arange(count, torch::kLong);
  if (masks.dim() != 1 || masks.size(0) != count) {
    throw InvalidInput("superpointMatching: node masks must be [M] and match the features");
  }
  return torch::nonzero(masks.to(torch::kBool)).reshape({-1});
}

}  // namespace

NodeCorrespondences superpointMatching(const torch::Tensor& refFeats, const torch::Tensor& srcFeats,
                                       const torch::Tensor& refMasks, const torch::Tensor& srcMasks,
                                       int64_t numCorrespondences) {
  if (refFeats.dim() != 2 || srcFeats.dim() != 2 || refFeats.size(1) != srcFeats.size(1)) {
    throw InvalidInput("superpointMatching: features must be [Mr, C] and [Ms, C]");
  }
  const torch::Tensor refIdx = validIndices(refMasks, refFeats.size(0));
  const torch::Tensor srcIdx = validIndices(srcMasks, srcFeats.size(0));
  if (refIdx.numel() == 0 || srcIdx.numel() == 0) {
    throw InvalidInput("superpointMatching: a cloud has no non-empty superpoint");
  }
  const torch::Tensor r = refFeats.index_select(0, refIdx);
  const torch::Tensor s = srcFeats.index_select(0, srcIdx);
  const torch::Tensor sqDist = (2.0 - 2.0 * torch::matmul(r, s.transpose(-1, -2))).clamp_min(0.0);
  torch::Tensor scores = torch::exp(-sqDist);
  scores = (scores / scores.sum(1, true)) * (scores / scores.sum(0, true));

  const int64_t cols = scores.size(1);
  const int64_t k = std::min<int64_t>(numCorrespondences, scores.numel());
  auto [topScores, flat] = scores.reshape({-1}).topk(k, 0, /*largest=*/true);
  NodeCorrespondences out;
  out.refIndices = refIdx.index_select(0, flat.div(cols, "floor"));
  out.srcIndices = srcIdx.index_select(0, flat.remainder(cols));
  out.scores = topScores;
  return out;
}

}  // namespace pare::learned
