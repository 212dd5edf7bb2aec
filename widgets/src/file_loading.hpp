#pragma once
// Private: reading the workbench's input files with errors that always name the file.

#include <pare/point_cloud.hpp>

#include <QString>

#include <Eigen/Geometry>

#include <memory>

namespace pare::ui::detail {

/// @throws pare::IoError "<file>: <problem>" for a missing, unreadable or empty cloud.
[[nodiscard]] std::shared_ptr<const PointCloud> loadCloudFile(const QString& path);
/// @throws pare::IoError "<file>: <problem>" for a missing or invalid transform file.
[[nodiscard]] Eigen::Isometry3d loadTransformFile(const QString& path);

/// The file-dialog filter for every cloud format pare::io::readCloud supports.
[[nodiscard]] QString cloudFileFilter();

}  // namespace pare::ui::detail
