#pragma once
// Private: point-to-node partition of the fine (L1) points into superpoint (L3) patches
// (parenet-spec.md §4.5, fixtures README §5.5).

#include <torch/torch.h>

#include <cstdint>

namespace pare::learned {

/// Patches of one cloud. All indices are local to that cloud.
struct Partition {
  torch::Tensor pointToNode;  ///< [N] long: nearest node of every point (first minimum on ties)
  torch::Tensor nodeMasks;    ///< [M] bool: node owns at least one point
  torch::Tensor
      nodeKnnIndices;  ///< [M, K] long: owned points, nearest first; unused slots = N (sentinel)
  torch::Tensor nodeKnnMasks;  ///< [M, K] bool: slot holds an owned point
};

/// Assigns every point to its nearest node and builds each node's patch of the K =
/// min(@p pointsPerPatch, N) nearest points it owns. Squared distances use the expanded formula
/// |x|² − 2x·y + |y|² clamped at 0 (as the reference); points owned by other nodes get 1e12 before
/// the per-node top-k. Float32 CPU inputs; @p points [N, 3], @p nodes [M, 3].
/// @throws pare::InvalidInput on bad shapes, no points or no nodes.
Partition pointToNodePartition(const torch::Tensor& points, const torch::Tensor& nodes,
                               int64_t pointsPerPatch);

/// Squared distances [A, B] between the rows of @p x [A, 3] and @p y [B, 3], computed as the
/// reference `pairwise_distance` does (expanded formula, clamped at 0).
torch::Tensor pairwiseSquaredDistance(const torch::Tensor& x, const torch::Tensor& y);

}  // namespace pare::learned
