#pragma once
/// @file input_check.hpp
/// @brief What a cloud looks like before an engine runs on it: size, extent, spacing, the point
///        and superpoint counts a voxel pyramid would give, and warnings for wrong units or a
///        voxel that does not fit the data.

#include <pare/point_cloud.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pare {

/// @brief Shape of one cloud (metres assumed, which is what the checks question).
struct CloudStats {
  std::size_t points = 0;
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  ///< bounding-box size per axis [m]
  /// Median distance to the nearest other point over a seeded sample of points [m] (0 for
  /// fewer than two points).
  double medianSpacing = 0.0;
};

/// @brief Stats of @p cloud; the spacing uses at most @p spacingSamples points (seeded).
[[nodiscard]] CloudStats cloudStats(const PointCloud& cloud, std::size_t spacingSamples = 2000,
                                    std::uint64_t seed = 1);

/// @brief Occupied voxels of @p cloud at @p voxelSize (the points a voxel grid would keep).
[[nodiscard]] std::size_t occupiedVoxels(const PointCloud& cloud, double voxelSize);

/// @brief Points of @p cloud at distinct positions (exact duplicates counted once).
[[nodiscard]] std::size_t distinctPoints(const PointCloud& cloud);

/// @brief A voxel size that suits both clouds: @p preferred when the smaller of the two voxelised
///        clouds keeps between @p minPoints and @p maxPoints points; otherwise the voxel (a
///        factor 1.25 step from @p preferred) at which it first does. Shrinking stops once the
///        voxel grid keeps ~all distinct points of the sparser cloud (finer cannot help;
///        duplicates do not count). When the points lie more than 4 voxels apart (median
///        spacing of the sparser cloud), the voxel then grows towards 4 spacings while
///        @p minPoints (half the points of a smaller cloud) remain: a voxel far finer than the data
///        (an object in millimetres) leaves every neighbourhood empty. For clouds far from the
///        scale a default was tuned for: a 15 cm bunny at a 5 cm voxel keeps ~30 points.
[[nodiscard]] double adaptedVoxelSize(const PointCloud& a, const PointCloud& b, double preferred,
                                      std::size_t minPoints, std::size_t maxPoints);

/// @brief How a learned engine's voxel pyramid would see one cloud.
struct PyramidCounts {
  double inputVoxel = 0.0;       ///< [m]
  double superpointVoxel = 0.0;  ///< [m] voxel of the coarsest level
  std::size_t inputPoints = 0;   ///< points after the input voxel grid
  std::size_t superpoints = 0;   ///< points of the coarsest level (the superpoints)
};
/// @brief Voxel grid at @p inputVoxel, then @p levels grids of the previous level's points at
///        inputVoxel·ratio^l, as a KPConv-style pyramid builds them.
[[nodiscard]] PyramidCounts pyramidCounts(const PointCloud& cloud, double inputVoxel,
                                          double voxelRatio, int levels);

/// @brief Superpoint counts a learned engine handles well: fewer are too few to match, more make
///        the coarse attention slow and memory-hungry (inputWarnings() warns outside them).
inline constexpr std::size_t kFewestSuperpoints = 24;
inline constexpr std::size_t kMostSuperpoints = 4000;

/// @brief Plausibility of one cloud for an engine working at @p inputVoxel with superpoints at
///        @p superpointVoxel. Each warning is one sentence naming @p name and the numbers.
///        Warns when the data look like millimetres or centimetres (extent and spacing far
///        beyond room or street scale), when the spacing is much coarser than the input voxel,
///        and when the superpoint count is too small for matching (< 24) or so large that the
///        coarse attention gets slow and memory-hungry (> 4000).
[[nodiscard]] std::vector<std::string> inputWarnings(const std::string& name,
                                                     const CloudStats& stats,
                                                     const PyramidCounts& pyramid);

}  // namespace pare
