#include "file_loading.hpp"

#include <pare/error.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/transform_io.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <utility>

namespace pare::ui::detail {

namespace {

/// Runs @p read and turns any failure into an IoError naming @p file.
template <typename Read>
auto readNamed(const std::filesystem::path& file, Read&& read) {
  std::error_code ignored;
  if (!std::filesystem::exists(file, ignored)) {
    throw IoError(file, "file not found");
  }
  try {
    return std::forward<Read>(read)();
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& error) {
    throw IoError(file, error.what());
  }
}

}  // namespace

std::shared_ptr<const PointCloud> loadCloudFile(const QString& path) {
  const std::filesystem::path file(path.toStdString());
  auto cloud = readNamed(file, [&file] { return io::readCloud(file); });
  if (cloud.empty()) {
    throw IoError(file, "the cloud has no points");
  }
  // The views, the session and the exports work on the stored points: a cloud stored against an
  // offset (PointCloud::origin) would have its transforms and exports silently shifted.
  if (!cloud.origin.isZero(0.0)) {
    char text[300];
    std::snprintf(text, sizeof text,
                  "coordinates beyond %.0f km (georeferenced, near (%.0f, %.0f, %.0f) m): the "
                  "workbench does not "
                  "handle them yet; use `pare register`, which keeps them exact, or shift the "
                  "cloud near the origin",
                  kLargeCoordinate / 1000.0, cloud.origin.x(), cloud.origin.y(), cloud.origin.z());
    throw IoError(file, text);
  }
  return std::make_shared<const PointCloud>(std::move(cloud));
}

Eigen::Isometry3d loadTransformFile(const QString& path) {
  const std::filesystem::path file(path.toStdString());
  return readNamed(file, [&file] { return io::readTransform(file); });
}

QString cloudFileFilter() {
  return QStringLiteral(
      "Point clouds (*.ply *.pcd *.xyz *.txt *.csv *.pts *.npy *.bin);;All files (*)");
}

}  // namespace pare::ui::detail
