#include "point_matching.hpp"

#include <pare/error.hpp>

#include <cmath>
#include <limits>

namespace pare::learned {
namespace {

void checkInputs(const torch::Tensor& ref, const torch::Tensor& src, const torch::Tensor& refMasks,
                 const torch::Tensor& srcMasks, const torch::Tensor& refScores,
                 const torch::Tensor& srcScores) {
  if (ref.dim() != 3 || src.dim() != 3 || ref.size(0) != src.size(0) ||
      ref.size(2) != src.size(2)) {
    throw InvalidInput("PointDualMatching: features must be [P, Kr, C] and [P, Ks, C]");
  }
  if (refMasks.scalar_type() != torch::kBool || srcMasks.scalar_type() != torch::kBool) {
    throw InvalidInput(
        "PointDualMatching: masks must be bool (argument order: feats, masks, scores)");
  }
  const auto expect = [](const torch::Tensor& t, const torch::Tensor& f) {
    return t.dim() == 2 && t.size(0) == f.size(0) && t.size(1) == f.size(1);
  };
  if (!expect(refMasks, ref) || !expect(refScores, ref) || !expect(srcMasks, src) ||
      !expect(srcScores, src)) {
    throw InvalidInput("PointDualMatching: masks and scores must be [P, K] like the features");
  }
}

/// proj1(feats) [N, C] with a zero row appended, gathered to [P, K, C] by @p indices.
torch::Tensor gatherProjected(const torch::Tensor& projected, const torch::Tensor& indices) {
  const torch::Tensor padded =
      torch::cat({projected, torch::zeros({1, projected.size(1)}, projected.options())});
  return padded.index_select(0, indices.reshape({-1}))
      .reshape({indices.size(0), indices.size(1), projected.size(1)});
}

}  // namespace

PointDualMatchingImpl::PointDualMatchingImpl(int64_t dim) {
  proj1 =
      register_module("proj1", torch::nn::Linear(torch::nn::LinearOptions(dim, dim).bias(true)));
}

torch::Tensor PointDualMatchingImpl::project(const torch::Tensor& feats) {
  return proj1->forward(feats);
}

torch::Tensor PointDualMatchingImpl::forward(
    const torch::Tensor& refFeats, const torch::Tensor& srcFeats, const torch::Tensor& refMasks,
    const torch::Tensor& srcMasks, const torch::Tensor& refScores, const torch::Tensor& srcScores) {
  checkInputs(refFeats, srcFeats, refMasks, srcMasks, refScores, srcScores);
  return matchProjected(project(refFeats), project(srcFeats), refMasks, srcMasks, refScores,
                        srcScores);
}

torch::Tensor PointDualMatchingImpl::forwardFromClouds(
    const torch::Tensor& refCloudFeats, const torch::Tensor& srcCloudFeats,
    const torch::Tensor& refKnnIndices, const torch::Tensor& srcKnnIndices,
    const torch::Tensor& refMasks, const torch::Tensor& srcMasks, const torch::Tensor& refScores,
    const torch::Tensor& srcScores) {
  if (refCloudFeats.dim() != 2 || srcCloudFeats.dim() != 2 || refKnnIndices.dim() != 2 ||
      srcKnnIndices.dim() != 2) {
    throw InvalidInput("PointDualMatching: cloud features must be [N, C] and knn indices [P, K]");
  }
  return matchProjected(gatherProjected(project(refCloudFeats), refKnnIndices),
                        gatherProjected(project(srcCloudFeats), srcKnnIndices), refMasks, srcMasks,
                        refScores, srcScores);
}

torch::Tensor PointDualMatchingImpl::matchProjected(
    const torch::Tensor& refProj, const torch::Tensor& srcProj, const torch::Tensor& refMasks,
    const torch::Tensor& srcMasks, const torch::Tensor& refScores, const torch::Tensor& srcScores) {
  checkInputs(refProj, srcProj, refMasks, srcMasks, refScores, srcScores);
  // Same contraction as the reference einsum('bnd,bmd->bnm') so the GEMM path (and bits) match.
  torch::Tensor scores = torch::einsum("bnd,bmd->bnm", {refProj, srcProj});
  const double negInf = -std::numeric_limits<double>::infinity();
  if (torch::GradMode::is_enabled()) {
    // Training: out-of-place, so autograd keeps the softmax outputs it needs.
    scores = scores / std::sqrt(static_cast<double>(refProj.size(-1)));
    const torch::Tensor rowMasked = scores.masked_fill(srcMasks.logical_not().unsqueeze(1), negInf);
    const torch::Tensor colMasked = scores.masked_fill(refMasks.logical_not().unsqueeze(2), negInf);
    return torch::softmax(rowMasked, -1) * torch::softmax(colMasked, 1) * refScores.unsqueeze(2) *
           srcScores.unsqueeze(1);
  }
  scores.div_(std::sqrt(static_cast<double>(refProj.size(-1))));
  // x + 0 and x + (−inf) equal the reference's additive masks bit for bit. In-place steps below
  // are the same element-wise operations as the reference's out-of-place ones.
  const torch::Tensor rowMasked = scores.masked_fill(srcMasks.logical_not().unsqueeze(1), negInf);
  scores.masked_fill_(refMasks.logical_not().unsqueeze(2), negInf);
  torch::Tensor z = torch::softmax(rowMasked, -1).mul_(torch::softmax(scores, 1));
  return z.mul_(refScores.unsqueeze(2)).mul_(srcScores.unsqueeze(1));
}

}  // namespace pare::learned
