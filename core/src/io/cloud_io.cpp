// Format dispatch for point-cloud files.

#include <pare/io/cloud_io.hpp>

#include "text_input.hpp"

namespace pare::io {

CloudFormat formatFromExtension(const std::filesystem::path& file) {
  const std::string ext = detail::toLower(file.extension().string());
  if (ext == ".ply") return CloudFormat::Ply;
  if (ext == ".pcd") return CloudFormat::Pcd;
  if (ext == ".xyz" || ext == ".txt" || ext == ".csv" || ext == ".pts") return CloudFormat::Xyz;
  if (ext == ".npy") return CloudFormat::Npy;
  if (ext == ".bin") return CloudFormat::KittiBin;
  throw IoError(file, ext.empty() ? std::string("no file extension: cannot tell the cloud format")
                                  : "unknown cloud format extension " + detail::quoted(ext) +
                                        " (supported: .ply .pcd .xyz .txt .csv .pts .npy .bin)");
}

PointCloud readCloud(const std::filesystem::path& file, std::vector<std::string>* notes) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw IoError(file, "is a directory, not a file");
  const bool exists = std::filesystem::exists(file, ec);
  if (ec) throw IoError(file, "cannot access: " + ec.message());
  if (!exists) throw IoError(file, "file not found");
  switch (formatFromExtension(file)) {
    case CloudFormat::Ply:
      return readPly(file, notes);
    case CloudFormat::Pcd:
      return readPcd(file, notes);
    case CloudFormat::Xyz:
      return readXyz(file, notes);
    case CloudFormat::Npy:
      return readNpyCloud(file);
    case CloudFormat::KittiBin:
      return readKittiBin(file);
  }
  throw IoError(file, "unknown cloud format");
}

}  // namespace pare::io
