#pragma once
/// @file overlap.hpp
/// @brief Overlap ratio of two clouds under a transform.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace pare {

class KdTree;

/// @brief Fraction of source points that, mapped by T_target_source, have a target point within
///        @p radius. 0 for an empty source.
[[nodiscard]] double overlapRatio(const std::vector<Eigen::Vector3f>& source,
                                  const std::vector<Eigen::Vector3f>& target,
                                  const Eigen::Isometry3d& T_target_source, float radius);
/// @brief Same with a prebuilt tree of the target.
[[nodiscard]] double overlapRatio(const std::vector<Eigen::Vector3f>& source, const KdTree& target,
                                  const Eigen::Isometry3d& T_target_source, float radius);

}  // namespace pare
