#pragma once
/// @file fpfh_ransac.hpp
/// @brief Global registration: FPFH features + mutual/nearest feature matching + RANSAC over
///        3-point samples with an edge-length pre-check, then inlier refinement and optional ICP.

#include <pare/engines/icp.hpp>
#include <pare/registration/engine.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace pare {

/// @brief Defaults follow Open3D's global-registration tutorial scaled by the voxel size
///        (normal radius 2v, feature radius 5v, distance threshold 1.5v, edge ratio 0.9).
struct FpfhRansacConfig {
  double voxelSize = 0.05;           ///< [m] downsampling voxel (Open3D tutorial: 0.05)
  double normalRadiusFactor = 2.0;   ///<     normal radius = factor * voxelSize
  int normalMaxNeighbors = 30;       ///<     Open3D KDTreeSearchParamHybrid max_nn for normals
  double featureRadiusFactor = 5.0;  ///<     FPFH radius = factor * voxelSize
  int featureMaxNeighbors = 100;     ///<     Open3D max_nn for FPFH
  bool mutualFilter = true;          ///<     keep only mutual nearest feature matches (measured:
                                     ///<     6/6 redkitchen pairs for 6 seeds vs 5/6 without)
  double distanceFactor = 1.5;       ///<     inlier distance = factor * voxelSize
  double edgeLengthRatio = 0.9;      ///<     sample edge-length similarity check
  int maxIterations = 100000;        ///<     RANSAC iterations upper bound
  double confidence = 0.999;         ///<     early stop once this confidence is reached
  std::uint64_t seed = 42;           ///<     RANSAC seed: same seed, same result
  int numThreads = 0;                ///<     0 = all cores
  int maxRecordedHypotheses = 500;   ///<     best hypotheses kept in the result for the GUI
  bool refineWithIcp = true;         ///<     point-to-plane ICP on the voxelised clouds at the end
  double icpDistanceFactor = 1.0;    ///<     ICP max correspondence distance = factor * voxelSize
  /// When set, voxelSize is a preference: if the smaller voxelised cloud would keep fewer than
  /// adaptMinPoints or more than adaptMaxPoints points, adaptedVoxelSize() picks the voxel (and
  /// every radius scales with it); the result's notes say so. The CLI sets it unless --voxel.
  bool adaptVoxel = false;
  std::size_t adaptMinPoints = 2000;
  std::size_t adaptMaxPoints = 60000;
};

/// @brief Problems with @p config, empty when valid.
[[nodiscard]] std::vector<std::string> validate(const FpfhRansacConfig& config);

/// @note Deterministic for a fixed seed and any thread count: RANSAC iterations are split into
///       fixed blocks, each with its own generator seeded from (seed, block).
class FpfhRansacEngine final : public Engine {
public:
  explicit FpfhRansacEngine(FpfhRansacConfig config = {});
  [[nodiscard]] std::string name() const override { return "fpfh"; }
  [[nodiscard]] RegistrationResult run(const RegistrationInput& input,
                                       const ProgressFn& progress = {}) const override;
  [[nodiscard]] const FpfhRansacConfig& config() const noexcept { return config_; }

private:
  FpfhRansacConfig config_;
};

}  // namespace pare
