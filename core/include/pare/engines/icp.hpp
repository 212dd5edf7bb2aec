#pragma once
/// @file icp.hpp
/// @brief Local refinement from the current alignment: ICP point-to-point, point-to-plane, or
///        GICP, through PCL.

#include <pare/registration/engine.hpp>

#include <string>
#include <vector>

namespace pare {

enum class IcpMethod { PointToPoint, PointToPlane, Gicp };

[[nodiscard]] const char* toString(IcpMethod method) noexcept;
/// @throws pare::InvalidInput for an unknown name ("point-to-point", "point-to-plane", "gicp").
[[nodiscard]] IcpMethod icpMethodFromString(const std::string& name);

struct IcpConfig {
  IcpMethod method = IcpMethod::PointToPlane;
  double voxelSize = 0.025;                 ///< [m] downsample both clouds first (0 = no)
  double maxCorrespondenceDistance = 0.05;  ///< [m] pairs farther apart are ignored
  int maxIterations = 60;                   ///<     outer iterations
  double translationEpsilon = 1e-6;         ///< [m] stop when the update moves less than this
  double rotationEpsilonDeg = 1e-4;         ///< [deg] ... and rotates less than this
  double normalRadiusFactor = 2.0;          ///<     normal radius = factor * voxelSize (or 0.05 m)
  int numThreads = 0;                       ///<     0 = all cores
  /// As FpfhRansacConfig::adaptVoxel; the correspondence distance scales with the voxel too
  /// (maxCorrespondenceDistance * adapted / voxelSize) unless distanceFixed.
  bool adaptVoxel = false;
  bool distanceFixed = false;
  std::size_t adaptMinPoints = 2000;
  std::size_t adaptMaxPoints = 60000;
};

[[nodiscard]] std::vector<std::string> validate(const IcpConfig& config);

/// @brief Refines input.T_initial. Status NotConverged when maxIterations is reached first,
///        TooFewMatches when fewer than 3 correspondences are found. Never returns a pose that
///        its own measure rates clearly worse than one it passed through: each iterate is scored by
///        the source points with a target point within maxCorrespondenceDistance (ties: lower
///        RMSE), and if the last is not the best (ICP drifting away from a good start, e.g.
///        point-to-plane on a degenerate LiDAR scene) the best is returned, with a note.
/// @note Deterministic. The point matches of the result are the final correspondences (capped at
///       5000, evenly sampled), so the GUI can show them.
class IcpEngine final : public Engine {
public:
  explicit IcpEngine(IcpConfig config = {});
  [[nodiscard]] std::string name() const override { return "icp"; }
  [[nodiscard]] RegistrationResult run(const RegistrationInput& input,
                                       const ProgressFn& progress = {}) const override;
  [[nodiscard]] const IcpConfig& config() const noexcept { return config_; }

private:
  IcpConfig config_;
};

}  // namespace pare
