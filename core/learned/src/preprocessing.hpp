#pragma once
// Private: PARE-Net input preprocessing in C++ (spec §2): the grid-subsampling pyramid of each
// cloud and the k-NN tables, stacked ref-then-src as the backbone expects.

#include <pare/learned/parenet_config.hpp>

#include "backbone.hpp"

#include <Eigen/Core>

#include <vector>

namespace pare::learned {

/// Levels of one cloud: L0 = the input, L_l = grid(L_{l-1}, v0 r^l), in the reference's voxel
/// order (VoxelOrder::ReferenceHash).
std::array<std::vector<Eigen::Vector3f>, 4> buildLevels(const std::vector<Eigen::Vector3f>& cloud,
                                                        const ParenetConfig& config);

/// The stacked pyramid (points, lengths, neighbour/subsampling/upsampling tables) of a pair.
/// k-NN lists are sorted by distance; for clouds smaller than k the tail repeats the cloud's
/// first point (spec §2.4). Ties among equal distances are broken by index (the reference's heap
/// order differs on ties; see tst_preprocessing).
PyramidTensors buildPyramid(const std::vector<Eigen::Vector3f>& ref,
                            const std::vector<Eigen::Vector3f>& src, const ParenetConfig& config);

}  // namespace pare::learned
