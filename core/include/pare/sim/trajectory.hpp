#pragma once
/// @file trajectory.hpp
/// @brief Smooth handheld camera trajectories through a generated room.

#include <pare/sim/room.hpp>
#include <pare/sim/sim_random.hpp>

#include <Eigen/Geometry>

#include <vector>

namespace pare::sim {

/// @brief Trajectory settings. Defaults imitate a person slowly scanning a room with a handheld
///        RGB-D camera at 30 Hz (3DMatch / SUN3D style captures).
struct TrajectoryConfig {
  float speed = 0.012f;              ///< [m/frame] mean walking speed (0.36 m/s at 30 Hz)
  float minHeight = 1.0f;            ///< [m] camera height above the floor
  float maxHeight = 1.8f;            ///< [m]
  float wallMargin = 0.5f;           ///< [m] closest approach of the camera path to a wall
  float obstacleMargin = 0.35f;      ///< [m] closest approach to a furniture footprint
  float minLookDistance = 1.2f;      ///< [m] horizontal distance to the points the camera aims at
  float minPitchDeg = -35.0f;        ///< [deg] looking down (negative) ...
  float maxPitchDeg = 8.0f;          ///< [deg] ... and up
  float maxRollDeg = 3.0f;           ///< [deg] slow roll of the hand
  float smoothingFrames = 18.0f;     ///< sigma [frames] of the Gaussian smoothing of path and gaze
  float jitterDeg = 0.25f;           ///< [deg] amplitude of handheld shake per axis
  float jitterTranslation = 0.003f;  ///< [m] amplitude of handheld shake per axis
};

/// @brief @p numFrames camera poses T_world_camera (camera x right, y down, z forward: the
///        OpenCV / 3DMatch convention), inside the room's free space, deterministic from @p rng.
[[nodiscard]] std::vector<Eigen::Isometry3d> generateTrajectory(const Room& room, int numFrames,
                                                                const TrajectoryConfig& config,
                                                                SimRng& rng);

/// @brief Camera pose from a position and viewing angles [rad] (yaw about world z from +x,
///        pitch up from horizontal, roll about the viewing axis).
[[nodiscard]] Eigen::Isometry3d cameraPose(const Eigen::Vector3d& position, double yaw,
                                           double pitch, double roll);

}  // namespace pare::sim
