#pragma once
/// @file transform.hpp
/// @brief Rigid transform utilities.

#include <pare/point_cloud.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace pare {

/// @brief Applies T to points (and rotates normals) of a copy of @p cloud.
[[nodiscard]] PointCloud transformed(const PointCloud& cloud, const Eigen::Isometry3d& T);
/// @brief Applies T to points in place.
void transformInPlace(std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& T);

/// @brief True if the linear part is a rotation (orthonormal, det +1) within @p tolerance and
///        every entry is finite.
[[nodiscard]] bool isRigid(const Eigen::Matrix4d& M, double tolerance = 1e-3);
/// @brief Projects the linear part of @p M onto SO(3) (SVD) and returns the rigid transform.
[[nodiscard]] Eigen::Isometry3d orthonormalized(const Eigen::Matrix4d& M);

/// @brief T between two clouds' file coordinates (PointCloud::origin added) from @p T_local
///        between their stored points: translate(targetOrigin) * T_local *
///        translate(-sourceOrigin), in double. Both origins zero: @p T_local itself.
[[nodiscard]] Eigen::Isometry3d toFileFrame(const Eigen::Isometry3d& T_local,
                                            const Eigen::Vector3d& sourceOrigin,
                                            const Eigen::Vector3d& targetOrigin);
/// @brief The inverse of toFileFrame(): a transform between file coordinates (an --init or a
///        ground truth) as one between the stored points.
[[nodiscard]] Eigen::Isometry3d toLocalFrame(const Eigen::Isometry3d& T_file,
                                             const Eigen::Vector3d& sourceOrigin,
                                             const Eigen::Vector3d& targetOrigin);

/// @brief Rotation angle of T in degrees.
[[nodiscard]] double rotationAngleDeg(const Eigen::Isometry3d& T);
/// @brief True if @p a and @p b differ by less than @p maxRotationDeg (angle of a⁻¹ b) and
///        their translations by less than @p maxTranslation [m].
[[nodiscard]] bool posesWithin(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                               double maxRotationDeg, double maxTranslation);

/// @brief A uniformly random rotation (quaternion method), deterministic from @p seed.
[[nodiscard]] Eigen::Matrix3d randomRotation(std::uint64_t seed);
/// @brief T composed with a random rotation of exactly @p angleDeg about a random axis and a
///        random translation of length @p translation, deterministic from @p seed.
[[nodiscard]] Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T, double angleDeg,
                                          double translation, std::uint64_t seed);

/// @brief Centroid (float mean computed in double).
[[nodiscard]] Eigen::Vector3d centroid(const std::vector<Eigen::Vector3f>& points);

}  // namespace pare
