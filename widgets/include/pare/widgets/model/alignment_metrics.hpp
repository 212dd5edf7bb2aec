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
  std::size_t numInliers = 0;         ///< the engine's inlier count of its result
  std::size_t numMatches = 0;         ///< point matches of the result
  std::vector<StageTiming> timings;   ///< the engine's stages, in order
  double totalSeconds = 0.0;
};

[[nodiscard]] AlignmentMetrics computeAlignmentMetrics(const MetricsInput& input);

}  // namespace pare::ui
