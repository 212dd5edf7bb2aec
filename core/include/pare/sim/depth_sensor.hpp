#pragma once
/// @file depth_sensor.hpp
/// @brief A consumer structured-light RGB-D depth camera (Kinect v1 class), simulated by ray
///        casting a RayScene and applying its error model.
///
/// Error model, in order, per pixel:
/// 1. range gate [minDepth, maxDepth] on the optical-axis depth z;
/// 2. no return at grazing incidence: certain above maxIncidenceDeg, growing quadratically from
///    grazingStartDeg;
/// 3. edge dropout where a 4-neighbour's depth jumps by more than edgeJumpBase + edgeJumpRel * z
///    or has no return (ragged object borders of structured-light sensors);
/// 4. projector shadow: points the IR projector (projectorBaseline to the camera's right) cannot
///    see have no depth (row-wise occlusion test in projector columns);
/// 5. random dropout and per-material dropout (Primitive::dropout);
/// 6. a fixed low-frequency depth distortion of the sensor (relative amplitude `distortion`);
/// 7. axial noise sigma(z, theta) = noiseBase + noiseQuadratic (z - noiseZ0)^2
///    + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2  [m]
///    (Nguyen, Izadi, Lovell: "Modeling Kinect Sensor Noise for Improved 3D Reconstruction and
///    Tracking", 3DIMPVT 2012), and lateral noise of lateralNoisePx pixels;
/// 8. disparity quantisation: 1/z rounded to multiples of disparityStep. Kinect v1 reports
///    disparity in 1/8 pixel with f = 580 px, b = 7.5 cm: 1 / (8 * 580 * 0.075) = 2.9e-3 m^-1,
///    i.e. depth steps of 2.9e-3 z^2 (1.2 cm at 2 m, as Khoshelham & Elberink 2012 measured).

#include <pare/sim/ray_scene.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace pare::sim {

/// @brief Pinhole depth camera. Default: the Kinect v1's 640 x 480 depth image subsampled 4 x 4
///        to 160 x 120 with fx = fy = 145 px (57.8 x 45.0 degrees field of view). It keeps the
///        sensor's geometry at 1/16 of the rays: 50 fused frames still give about 40 measurements
///        per 2.5 cm voxel. Use 320 x 240 / fx = 290 for denser frames.
struct DepthCamera {
  int width = 160;
  int height = 120;
  double fx = 145.0;  ///< [px]
  double fy = 145.0;  ///< [px]
  double cx = 79.5;   ///< [px] principal point (pixel centres at integer coordinates)
  double cy = 59.5;   ///< [px]
};

/// @brief Sensor error model settings (see the file comment for the provenance of defaults).
struct SensorConfig {
  float minDepth = 0.4f;             ///< [m] Kinect v1 near limit
  float maxDepth = 4.5f;             ///< [m] usable far limit
  float noiseBase = 0.0012f;         ///< [m] Nguyen et al. 2012
  float noiseQuadratic = 0.0019f;    ///< [m^-1] Nguyen et al. 2012
  float noiseZ0 = 0.4f;              ///< [m] Nguyen et al. 2012
  float lateralNoisePx = 0.2f;       ///< [px] of DepthCamera (0.8 px at 640 x 480 in Nguyen et al.)
  float disparityStep = 0.0029f;     ///< [m^-1] 0 disables quantisation
  float dropout = 0.02f;             ///< probability of a random missing pixel
  float grazingStartDeg = 60.0f;     ///< [deg] incidence where returns start to fail
  float maxIncidenceDeg = 75.0f;     ///< [deg] no return beyond this incidence
  float edgeJumpBase = 0.02f;        ///< [m] depth jump that makes a pixel an edge pixel ...
  float edgeJumpRel = 0.04f;         ///< ... plus this fraction of z
  float edgeDropout = 0.7f;          ///< probability that an edge pixel has no return
  float projectorBaseline = 0.075f;  ///< [m] IR projector offset along camera +x; 0 = no shadows
  float distortion = 0.002f;         ///< relative amplitude of the fixed low-frequency distortion
};

/// @brief One simulated depth frame.
struct DepthFrame {
  int width = 0;
  int height = 0;
  std::vector<float> trueDepth;  ///< [m] ideal z per pixel (row-major), 0 = no surface in range
  std::vector<float> depth;      ///< [m] measured z per pixel, 0 = no return
  /// Per valid return (same order): measured point and the surface point it measured, both in
  /// the camera frame (x right, y down, z forward) [m].
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> truePoints;
};

/// @brief A depth camera with its error model. Construction precomputes the pixel rays and the
///        sensor's fixed distortion pattern (drawn from @p sensorSeed: one physical sensor).
/// @note render() is const and thread-safe; it parallelises over rows itself (OpenMP) and gives
///       the same result whatever the thread count.
class DepthSensor {
public:
  /// @throws pare::InvalidInput for a camera smaller than 2 x 2 or non-positive focal lengths.
  DepthSensor(const DepthCamera& camera, const SensorConfig& config, std::uint64_t sensorSeed);

  /// @brief One frame seen from T_world_camera; @p frameSeed drives its random errors.
  [[nodiscard]] DepthFrame render(const RayScene& scene, const Eigen::Isometry3d& T_world_camera,
                                  std::uint64_t frameSeed) const;

  [[nodiscard]] const DepthCamera& camera() const noexcept { return camera_; }
  [[nodiscard]] const SensorConfig& config() const noexcept { return config_; }

private:
  DepthCamera camera_;
  SensorConfig config_;
  std::vector<Eigen::Vector3f> rays_;  // unit ray per pixel, camera frame
  std::vector<float> distortion_;      // relative depth error per pixel
};

}  // namespace pare::sim
