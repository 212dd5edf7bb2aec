#include "point_partition.hpp"

#include <pare/error.hpp>

#include <algorithm>

namespace pare::learned {

torch::Tensor pairwiseSquaredDistance(const torch::Tensor& x, const torch::Tensor& y) {
  // (|x|² − 2xy) + |y|², evaluated in place: −(2xy) + |x|² is bit-identical to |x|² − 2xy and
  // saves three [A, B] temporaries (fresh memory is expensive on the target VMs).
  torch::Tensor d = torch::matmul(x, y.transpose(-1, -2));
  d.mul_(2).neg_().add_(torch::sum(x.pow(2), -1).unsqueeze(-1));
  d.add_(torch::sum(y.pow(2), -1).unsqueeze(-2));
  return d.clamp_min_(0.0);
}

Partition pointToNodePartition(const torch::Tensor& points, const torch::Tensor& nodes,
                               int64_t pointsPerPatch) {
  if (points.dim() != 2 || points.size(1) != 3 || nodes.dim() != 2 || nodes.size(1) != 3) {
    throw InvalidInput("pointToNodePartition: points and nodes must be [N, 3] and [M, 3]");
  }
  const int64_t n = points.size(0);
  const int64_t m = nodes.size(0);
  if (n == 0 || m == 0 || pointsPerPatch <= 0) {
    throw InvalidInput(
        "pointToNodePartition: needs at least one point, one node and a positive patch size");
  }
  const int64_t k = std::min(pointsPerPatch, n);
  const auto longOpts = torch::TensorOptions().dtype(torch::kLong);

  torch::Tensor sqDist = pairwiseSquaredDistance(nodes, points);  // [M, N]
  Partition out;
  out.pointToNode = std::get<1>(sqDist.min(0));  // [N]
  out.nodeMasks = torch::zeros({m}, torch::kBool);
  out.nodeMasks.index_fill_(0, out.pointToNode, true);

  // Points owned by another node are pushed out of reach (the reference's 1e12 fill).
  torch::Tensor foreign = torch::ones({m, n}, torch::kBool);
  foreign.index_put_({out.pointToNode, torch::arange(n, longOpts)},
                     torch::zeros({n}, torch::kBool));
  sqDist.masked_fill_(foreign, 1e12);

  torch::Tensor knn = std::get<1>(sqDist.topk(k, 1, /*largest=*/false));  // [M, K]
  const torch::Tensor knnNodes = out.pointToNode.index_select(0, knn.reshape({-1})).reshape({m, k});
  out.nodeKnnMasks = knnNodes.eq(torch::arange(m, longOpts).unsqueeze(1));
  out.nodeKnnIndices = knn.masked_fill_(out.nodeKnnMasks.logical_not(), n);
  return out;
}

}  // namespace pare::learned
