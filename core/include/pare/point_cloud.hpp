#pragma once
/// @file point_cloud.hpp
/// @brief The one point-cloud type of the project: xyz in metres plus optional attributes.

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pare {

using Rgb = std::array<std::uint8_t, 3>;

/// @brief Coordinates larger than this [m] (georeferenced data: UTM eastings, northings) lose
///        millimetres in float32; readers then store points relative to PointCloud::origin.
inline constexpr double kLargeCoordinate = 1e4;

/// @brief A point cloud in metres. Optional attributes are either empty or have one entry per
///        point (checked by consistencyProblem()).
/// @note Plain value type; copying copies the data. Not synchronised.
struct PointCloud {
  std::vector<Eigen::Vector3f> points;  ///< [m] xyz, relative to origin
  /// [m] The file's coordinates are points + origin (in double). Zero unless a reader found
  /// coordinates beyond kLargeCoordinate (originFor()); writers add it back. Engines work on
  /// points alone: transforms between clouds with origins go through toFileFrame().
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3f> normals;  ///< unit normals, or empty
  std::vector<Rgb> colors;               ///< 8-bit RGB, or empty
  std::vector<float> intensity;          ///< sensor intensity / reflectance, or empty

  [[nodiscard]] std::size_t size() const noexcept { return points.size(); }
  [[nodiscard]] bool empty() const noexcept { return points.empty(); }
  [[nodiscard]] bool hasNormals() const noexcept { return !normals.empty(); }
  [[nodiscard]] bool hasColors() const noexcept { return !colors.empty(); }
  [[nodiscard]] bool hasIntensity() const noexcept { return !intensity.empty(); }

  /// @brief Empty string when every attribute is empty or sized like points, else a description.
  [[nodiscard]] std::string consistencyProblem() const;
  /// @brief Index of the first point with a NaN/Inf coordinate, or -1.
  [[nodiscard]] long firstNonFinitePoint() const noexcept;
};

/// @brief The origin a reader stores a cloud against, from its first point: zero when every
///        coordinate of @p first is within kLargeCoordinate, else @p first rounded to the metre.
[[nodiscard]] Eigen::Vector3d originFor(const Eigen::Vector3d& first) noexcept;

/// @brief Axis-aligned bounds of a cloud. For an empty cloud min > max.
struct Bounds {
  Eigen::Vector3f min = Eigen::Vector3f::Constant(1e30f);
  Eigen::Vector3f max = Eigen::Vector3f::Constant(-1e30f);
  [[nodiscard]] Eigen::Vector3f extent() const { return (max - min).cwiseMax(0.0f); }
};

[[nodiscard]] Bounds computeBounds(const std::vector<Eigen::Vector3f>& points);

}  // namespace pare
