#pragma once
/// @file alignment_metrics.hpp
/// @brief The numbers of the metrics panel for one displayed alignment.
/// @note Plain C++ (no Qt): a pure function over core metrics.

#include <pare/point_cloud.hpp>
#include <pare/registration/result.hpp>

#include <Eigen/Geometry>

#include <optional>
#include <vector>

namespace pare::ui {

/// @brief What the metrics are computed from (pointers may be null).
struct MetricsInput {
  const RegistrationResult* result = nullptr;
  const PointCloud* source = nullptr;                            ///< for the RMSE
  Eigen::Isometry3d T_estimate = Eigen::Isometry3d::Identity();  ///< the displayed alignment
  std::optional<Eigen::Isometry3d> T_groundTruth;
  double inlierRadius = 0.1;  ///< [m] for the inlier ratio
};

/// @brief Ground-truth values are empty without ground truth; the rest is always filled.
struct AlignmentMetrics {
  std::optional<double> re;           ///< [deg] eval::rotationErrorDeg(R_gt, R_est)
  std::optional<double> te;           ///< [m] eval::translationError
  std::optional<double> rmse;         ///< [m] eval::transformRmse over the source points
  std::optional<double> inlierRatio;  ///< eval::inlierRatio of the point matches under T_gt
  std::size_t numInliers = 0;         ///< the engine's inlier count, over its own correspondences
  std::size_t numMatches = 0;         ///< point matches recorded in the result
  /// Recorded point matches whose source point, moved by the pose shown (T_estimate), lands
  /// within inlierRadius of its target point: the one definition of an inlier the workbench
  /// shows, always at most numMatches.
  std::size_t matchesWithin = 0;
  /// Rotation [deg] and translation [m] between the pose shown and the result's pose; the
  /// result's confidence describes the pose shown only when these are small.
  std::optional<double> reFromResult;
  std::optional<double> teFromResult;
  std::vector<StageTiming> timings;  ///< the engine's stages, in order
  double totalSeconds = 0.0;
};

[[nodiscard]] AlignmentMetrics computeAlignmentMetrics(const MetricsInput& input);

}  // namespace pare::ui
