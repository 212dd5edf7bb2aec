#pragma once
/// @file voxel_grid.hpp
/// @brief Voxel-grid subsampling with the reference implementation's behaviour (spec §2.2).

#include <pare/point_cloud.hpp>

#include <optional>
#include <vector>

namespace pare {

/// @brief Order of the output voxels of gridSubsample().
enum class VoxelOrder {
  AscendingKey,   ///< ascending voxel key: deterministic everywhere
  ReferenceHash,  ///< the iteration order of the reference implementation's hash map (GCC
                  ///< libstdc++ std::unordered_map, keys inserted in first-seen order): makes
                  ///< PARE-Net preprocessing reproduce the official point order exactly
};

/// @brief One output point per occupied voxel: the float32 sum of its points, accumulated in
///        input order, times (float)(1.0 / count) (spec §2.2, fixtures README §5.1). Grid origin =
///        per-axis minimum of the cloud; voxel index i_a = floor((p_a - min_a) / v) in float32;
///        key = i_x + n_x (i_y + n_y i_z) with n_a = floor((max_a - min_a) / v) + 1.
///        A given @p origin replaces min in all of these (a grid placed elsewhere, e.g. the same
///        grid for every level of a pyramid); it must not lie above the cloud's minimum on any
///        axis.
/// @throws pare::InvalidInput for voxelSize <= 0 / non-finite, a grid too fine for 64-bit keys,
///         or an origin that is not finite or lies above a point on some axis.
[[nodiscard]] std::vector<Eigen::Vector3f> gridSubsample(
    const std::vector<Eigen::Vector3f>& points, float voxelSize,
    VoxelOrder order = VoxelOrder::AscendingKey,
    const std::optional<Eigen::Vector3f>& origin = std::nullopt);

/// @brief Same for a whole cloud: normals (renormalised), colours and intensity are averaged too.
///        When @p voxelOfPoint is given it receives, per input point, its output index.
[[nodiscard]] PointCloud voxelDownsample(const PointCloud& cloud, float voxelSize,
                                         std::vector<int>* voxelOfPoint = nullptr);

}  // namespace pare
