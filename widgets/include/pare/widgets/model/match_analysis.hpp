#pragma once
/// @file match_analysis.hpp
/// @brief Point matches under a transform, and per-point display colours.
/// @note Plain C++ (no Qt): pure functions. classifyMatches() is a candidate for pare_core.

#include <pare/point_cloud.hpp>
#include <pare/registration/result.hpp>
#include <pare/widgets/view_config.hpp>

#include <Eigen/Geometry>

#include <cstddef>
#include <vector>

namespace pare {
class KdTree;
}

namespace pare::ui {

/// @brief Per match: ||T_target_source * source - target|| < radius (strict, as eval::inlierRatio).
[[nodiscard]] std::vector<bool> classifyMatches(const std::vector<PointMatch>& matches,
                                                const Eigen::Isometry3d& T_target_source,
                                                double radius);

/// @brief The matches the match layer draws under @p config: those that pass its filter (by
///        @p inlier, one flag per match) and score threshold, then the best matchLimit of them
///        by score (ties: the lower index). Outliers come first, so inliers are drawn on top.
[[nodiscard]] std::vector<std::size_t> shownMatches(const std::vector<PointMatch>& matches,
                                                    const std::vector<bool>& inlier,
                                                    const ViewConfig& config);

/// @brief Number of true entries.
[[nodiscard]] std::size_t countTrue(const std::vector<bool>& flags) noexcept;

/// @brief A blue → green → yellow ramp for t in [0, 1] (clamped; NaN gives the low end).
[[nodiscard]] Rgb rampColor(double t) noexcept;

/// @brief [min, max] of coordinate @p axis over points mapped by T (for a shared height ramp).
struct Range {
  double min = 1.0;  ///< empty while min > max
  double max = 0.0;
  void include(double v) noexcept;
  [[nodiscard]] bool empty() const noexcept { return min > max; }
  [[nodiscard]] double normalized(double v) const noexcept;  ///< 0..1, 0.5 for a flat range
};
[[nodiscard]] Range axisRange(const std::vector<Eigen::Vector3f>& points,
                              const Eigen::Isometry3d& T, int axis);
/// @brief [min, max] of up · (T p) over the points (@p up a unit vector).
[[nodiscard]] Range heightRange(const std::vector<Eigen::Vector3f>& points,
                                const Eigen::Isometry3d& T, const Eigen::Vector3d& up);

/// @brief Per point of @p points (mapped by @p T_other_points): the distance [m] to the nearest
///        point of the cloud in @p other; +inf when @p other is empty.
[[nodiscard]] std::vector<float> nearestDistances(const std::vector<Eigen::Vector3f>& points,
                                                  const Eigen::Isometry3d& T_other_points,
                                                  const KdTree& other);

/// @brief The distance ramp for t = distance / radius in [0, 1]: green -> yellow -> red.
[[nodiscard]] Rgb distanceRampColor(double t) noexcept;
/// @brief A point at @p distance: distanceRampColor(distance / radius) within @p radius, else
///        palette::kBeyondRadius (no point of the other cloud that close: no overlap, or wrong).
[[nodiscard]] Rgb distanceColor(float distance, double radius) noexcept;
/// @brief distanceColor() of each distance.
[[nodiscard]] std::vector<Rgb> distanceColors(const std::vector<float>& distances, double radius);
/// @brief Per distance: within @p radius (strictly, as classifyMatches()).
[[nodiscard]] std::vector<bool> withinRadius(const std::vector<float>& distances, double radius);

/// @brief How to colour one cloud.
struct ColorRequest {
  ColorMode mode = ColorMode::Cloud;
  Rgb cloudColor{200, 200, 200};
  Eigen::Isometry3d T_view_cloud = Eigen::Isometry3d::Identity();  ///< for Height
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();                   ///< for Height
  Range heights;                                                   ///< for Height
};

/// @brief The colour of every point of @p cloud. Height uses the coordinate along `up` of the
/// points
///        mapped by `T_view_cloud`, normalised by `heights`; Intensity scales `cloudColor` by the
///        normalised intensity (25 % .. 100 %); Own uses the cloud's RGB. Without the needed
///        attribute, every point gets `cloudColor`.
[[nodiscard]] std::vector<Rgb> pointColors(const PointCloud& cloud, const ColorRequest& request);

}  // namespace pare::ui
