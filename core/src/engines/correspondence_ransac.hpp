#pragma once
// Private: RANSAC over putative point correspondences (3-point samples, edge-length pre-check).

#include <pare/progress.hpp>
#include <pare/registration/result.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace pare::detail {

struct RansacSettings {
  double inlierDistance = 0.075;  ///< [m]
  double edgeLengthRatio = 0.9;
  int maxIterations = 100000;
  double confidence = 0.999;
  std::uint64_t seed = 42;
  int numThreads = 0;
  int maxRecordedHypotheses = 500;
};

struct RansacOutcome {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  int numInliers = 0;
  double inlierRmse = 0.0;
  std::vector<Hypothesis> hypotheses;  ///< best first; index 0 is the winner when non-empty
  std::size_t numScored = 0;
  int iterations = 0;
  bool cancelled = false;
};

/// @p source[i] ↔ @p target[i] are the putative correspondences. Deterministic for a seed and
/// independent of the thread count.
RansacOutcome runCorrespondenceRansac(const std::vector<Eigen::Vector3f>& source,
                                      const std::vector<Eigen::Vector3f>& target,
                                      const RansacSettings& settings, ProgressScope& progress);

/// Inliers of T among the correspondences: indices with ||T s - t|| < distance.
std::vector<int> correspondenceInliers(const std::vector<Eigen::Vector3f>& source,
                                       const std::vector<Eigen::Vector3f>& target,
                                       const Eigen::Isometry3d& T, double distance,
                                       double* rmse = nullptr);

/// Re-fits T on its inliers until the inlier set stops growing (at most @p rounds).
Eigen::Isometry3d refineOnInliers(const std::vector<Eigen::Vector3f>& source,
                                  const std::vector<Eigen::Vector3f>& target,
                                  const Eigen::Isometry3d& T, double distance, int rounds = 10);

}  // namespace pare::detail
