#pragma once
/// @file voxel_grid.hpp
/// @brief Voxel-grid subsampling with the reference implementation's behaviour (spec §2.2).

#include <pare/point_cloud.hpp>

#include <vector>

namespace pare {

/// @brief One output point per occupied voxel: the float32 mean of its points, accumulated in
///        input order. Grid origin = per-axis minimum of the cloud; voxel index
///        i_a = floor((p_a - min_a) / v); key = i_x + n_x (i_y + n_y i_z) with
///        n_a = floor((max_a - min_a) / v) + 1. Output in ascending key order (deterministic).
/// @throws pare::InvalidInput for voxelSize <= 0 / non-finite, or a grid too fine for 64-bit keys.
[[nodiscard]] std::vector<Eigen::Vector3f> gridSubsample(const std::vector<Eigen::Vector3f>& points,
                                                         float voxelSize);

/// @brief Same for a whole cloud: normals (renormalised), colours and intensity are averaged too.
///        When @p voxelOfPoint is given it receives, per input point, its output index.
[[nodiscard]] PointCloud voxelDownsample(const PointCloud& cloud, float voxelSize,
                                         std::vector<int>* voxelOfPoint = nullptr);

}  // namespace pare
