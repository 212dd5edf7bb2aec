#pragma once
// Private: PARE-Net input preprocessing in C++ (spec §2): the grid-subsampling pyramid of each
// cloud and the k-NN tables, stacked ref-then-src as the backbone expects.

#include <pare/learned/parenet_config.hpp>

#include <Eigen/Core>

#include <optional>
#include <vector>

#include "backbone.hpp"

namespace pare::learned {

/// Levels of one cloud: L0 = the input, L_l = grid(L_{l-1}, v0 r^l), in the reference's voxel
/// order (VoxelOrder::ReferenceHash). Without @p origin each grid starts at the minimum of the
/// level below, as in the reference (centroids move inward, so the grids do not nest); with it
/// every level's grid starts there (nested grids).
std::array<std::vector<Eigen::Vector3f>, 4> buildLevels(
    const std::vector<Eigen::Vector3f>& cloud, const ParenetConfig& config,
    const std::optional<Eigen::Vector3f>& origin = std::nullopt);

/// Where each cloud's pyramid grids start (buildLevels); empty = the reference's placement.
struct GridOrigins {
  std::optional<Eigen::Vector3f> ref, src;
};

/// How k-NN lists order (and, at the k-th place, choose among) equally distant points.
enum class KnnOrder {
  /// Kd-tree search, ties broken by index. Fast; differs from the reference only on ties.
  Fast,
  /// The reference's brute-force max-heap search, replayed exactly: float32 distances
  /// ((dx²+dy²)+dz²) without FMA, support scanned in index order, strict-less insertion, the
  /// reference's sift-down and final heap sort (fixtures README §5.2). Bit-identical tables,
  /// O(queries × support): for parity checks and small clouds.
  ReferenceHeap,
};

/// The stacked pyramid (points, lengths, neighbour/subsampling/upsampling tables) of a pair.
/// k-NN lists are sorted by distance; for clouds smaller than k the tail repeats the cloud's
/// first point (spec §2.4).
PyramidTensors buildPyramid(const std::vector<Eigen::Vector3f>& ref,
                            const std::vector<Eigen::Vector3f>& src, const ParenetConfig& config,
                            KnnOrder order = KnnOrder::Fast, const GridOrigins& origins = {});

/// One cloud's k-NN table of @p queries in @p support in the reference's heap order (see
/// KnnOrder::ReferenceHeap); row-major [queries, k] local indices, tail index 0 if support < k.
std::vector<int64_t> referenceHeapKnn(const std::vector<Eigen::Vector3f>& queries,
                                      const std::vector<Eigen::Vector3f>& support, int k);

}  // namespace pare::learned
