#pragma once
/// @file procrustes.hpp
/// @brief Closed-form rigid alignment of paired points (Kabsch / weighted Procrustes).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace pare {

/// @brief The rigid T minimising sum_i w_i ||T src_i - tgt_i||² (Umeyama without scale).
///        Never returns a reflection (det R = +1). Weights <= 0 drop a pair; @p weights empty
///        means all 1.
///        With 1 or 2 weighted pairs the result is a valid but non-unique rigid transform.
/// @throws pare::InvalidInput when sizes differ or no pair carries positive weight.
[[nodiscard]] Eigen::Isometry3d weightedProcrustes(const std::vector<Eigen::Vector3f>& source,
                                                   const std::vector<Eigen::Vector3f>& target,
                                                   const std::vector<float>& weights = {});

/// @brief Kabsch on 3×N matrices (double), for small fixed sets (RANSAC samples).
[[nodiscard]] Eigen::Isometry3d kabsch(const Eigen::Matrix3Xd& source,
                                       const Eigen::Matrix3Xd& target);

}  // namespace pare
