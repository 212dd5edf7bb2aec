#pragma once
/// @file pose_verification.hpp
/// @brief Picks the best of several candidate poses of one pair by refining each with a fast
///        point-to-plane ICP, first at a coarse voxel, then at a finer one, and counting the
///        source points that then lie on the target. Global engines use it to verify their
///        hypotheses against the clouds themselves rather than their own correspondences.

#include <pare/point_cloud.hpp>
#include <pare/progress.hpp>

#include <Eigen/Geometry>

#include <cstddef>
#include <vector>

namespace pare {

struct PoseVerificationConfig {
  double voxelSize = 0.05;    ///< [m] coarse stage: voxel and max correspondence distance
  double fineFactor = 0.4;    ///<     fine stage: voxel and max distance = factor * voxelSize
  int coarseIterations = 40;  ///<     Gauss-Newton steps per start at most, coarse stage
  int fineIterations = 20;    ///<     ... fine stage (both stop earlier once converged)
  std::size_t maxSourcePoints = 3000;  ///< evenly sampled source points that drive each stage
  std::size_t maxFitPoints = 10000;    ///< evenly sampled fine source points the fit counts
  double sameRotationDeg = 0.5;        ///<     two refined poses closer than this and ...
  double sameTranslationFactor = 0.5;  ///< ... this * voxelSize count as one
  int numThreads = 0;                  ///<     normals; 0 = all cores
};

struct VerifiedPose {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();  ///< after both stages
  std::size_t start = 0;                                              ///< index into the starts
  std::size_t fit = 0;   ///< fit sample points with a target point within the fine distance
  double fitness = 0.0;  ///< fit / fit sample size
  double rmse = 0.0;     ///< [m] over those points
};

struct PoseVerification {
  std::vector<VerifiedPose> poses;  ///< distinct refined poses, best fit first (ties: lower start)
  std::size_t fitSampleSize = 0;
  double fineDistance = 0.0;  ///< [m]
  bool cancelled = false;
};

/// @brief Refines every start (coarse stage), drops results that duplicate an earlier one,
///        refines the rest at the fine voxel and ranks them by fit. Deterministic.
/// @throws pare::InvalidInput on a non-positive voxel or factor.
[[nodiscard]] PoseVerification verifyPoses(const PointCloud& source, const PointCloud& target,
                                           const std::vector<Eigen::Isometry3d>& starts,
                                           const PoseVerificationConfig& config,
                                           const ProgressFn& progress = {});

}  // namespace pare
