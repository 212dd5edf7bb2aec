#pragma once
/// @file self_supervised.hpp
/// @brief Self-supervised training pairs from one real scan: two partial views of the same
///        cloud, seen from nearby virtual viewpoints, with an exactly known relative pose.
///
/// Each view keeps the points a virtual depth camera would see: inside its field of view and
/// not hidden behind nearer points (z-buffer visibility on a coarse image, with the minimum over
/// 3 x 3 pixels so that sparse foreground still hides what lies behind). Each view then keeps a
/// random subset of its points, gets a little Gaussian jitter and is voxelised in its own camera
/// frame, so the two views never share identical samples. The source view is finally moved by a
/// random rigid motion. Mixing such pairs with ScanSim pairs puts real geometry into training.

#include <pare/point_cloud.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace pare::sim {

/// @brief Settings of makeSelfSupervisedPairs(). Defaults suit 3DMatch fragments (metres, in
///        the frame of the fragment's first camera, so the scanner stood near the origin).
struct SelfSupervisedConfig {
  Eigen::Vector3d scanOrigin = Eigen::Vector3d::Zero();  ///< [m] where the scanner stood
  float viewpointRadius = 0.8f;    ///< [m] viewpoints are drawn within this ball around scanOrigin
  float viewConeDeg = 35.0f;       ///< [deg] view axis: towards the centroid, within this cone
                                   ///< (with the radius: overlaps 0.1-0.9 on 3DMatch fragments)
  float fovHorizontalDeg = 58.0f;  ///< [deg] virtual camera (Kinect-like)
  float fovVerticalDeg = 45.0f;    ///< [deg]
  float minDepth = 0.3f;           ///< [m]
  float maxDepth = 5.0f;           ///< [m]
  int zBufferWidth = 200;          ///< [px] visibility image width (about 1 cm pixels at 2 m)
  float visibilityTolerance = 0.03f;  ///< [m] plus 1 % of the depth: slack of the z-test
  float keepFraction = 0.8f;          ///< share of visible points each view keeps (random)
  float noise = 0.002f;               ///< [m] sigma of the per-point jitter
  float voxelSize = 0.025f;           ///< [m] as the ScanSim fragments
  float overlapRadius = 0.0375f;      ///< [m]
  double minOverlap = 0.1;            ///< accepted overlap range (fraction of source points)
  double maxOverlap = 0.9;
  double maxRotationDeg = 45.0;  ///< [deg] extra random rotation of the source (180: any)
  double maxTranslation = 0.5;   ///< [m] extra random translation of the source
  int minPoints = 1000;          ///< views with fewer voxelised points are rejected
  int maxAttempts = 40;          ///< per requested pair
};

/// @brief A pair with exact ground truth: p_target = T_target_source * p_source.
struct SelfSupervisedPair {
  PointCloud source;
  PointCloud target;
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  double overlap = 0.0;  ///< fraction of source points within overlapRadius of the target
};

/// @brief Up to @p count pairs from @p scan (fewer when the attempts run out), deterministic
///        from @p seed.
/// @throws pare::InvalidInput for a scan with fewer than 100 points, count < 0 or bad settings.
[[nodiscard]] std::vector<SelfSupervisedPair> makeSelfSupervisedPairs(
    const PointCloud& scan, int count, const SelfSupervisedConfig& config, std::uint64_t seed);

}  // namespace pare::sim
