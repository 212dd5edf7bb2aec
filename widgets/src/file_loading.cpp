#include "file_loading.hpp"

#include <pare/error.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/transform_io.hpp>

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
