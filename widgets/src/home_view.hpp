#pragma once
// Private: the direction the camera's home view looks from, chosen from the data.

#include <pare/point_cloud.hpp>

#include <Eigen/Core>

namespace pare::ui::detail {

/// The home camera: it looks along @p forward with @p up at the top of the view (unit vectors,
/// orthogonal).
struct HomeDirection {
  Eigen::Vector3d forward = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d up = -Eigen::Vector3d::UnitY();
  /// The data's own up (what "height" means): -y in a camera frame, +z for LiDAR and maps, +y
  /// for a scanned object. Not always the view's up: a map seen from above has +y on top.
  Eigen::Vector3d vertical = -Eigen::Vector3d::UnitY();
};

/// The view a cloud is best opened at, from the conventions of its frame:
/// - in front of a camera (almost every point at z > 0: RGB-D frames, 3DMatch fragments): the
///   camera's own view, +z forward with -y up;
/// - flat with its thinnest axis near z (a LiDAR sweep, a map) or georeferenced (non-zero
///   PointCloud::origin): from above, -z forward with +y up;
/// - anything else (a scanned object): the mesh viewers' front view, -z forward with +y up.
/// Where that would see a flat cloud edge-on (its thinnest axis across the view), the view looks
/// along the thinnest axis instead, from the side of the sensor origin.
[[nodiscard]] HomeDirection homeDirection(const PointCloud& cloud);

}  // namespace pare::ui::detail
