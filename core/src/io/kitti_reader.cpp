// KITTI velodyne scans (.bin): float32 x y z reflectance per point, little-endian, no header.

#include <pare/io/cloud_io.hpp>

#include "byte_order.hpp"
#include "cloud_builder.hpp"
#include "text_input.hpp"

namespace pare::io {

PointCloud readKittiBin(const std::filesystem::path& file) {
  using namespace detail;
  constexpr std::size_t kPointBytes = 16;
  const std::string bytes = readFileBytes(file);
  if (bytes.size() % kPointBytes != 0) {
    throw IoError(file, "truncated KITTI .bin: size " + std::to_string(bytes.size()) +
                            " bytes is not a multiple of 16 (float32 x y z reflectance)");
  }
  const std::size_t n = bytes.size() / kPointBytes;
  const bool swap = !hostIsLittleEndian();
  PointCloud cloud;
  cloud.points.resize(n);
  cloud.intensity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const char* p = bytes.data() + i * kPointBytes;
    cloud.points[i] = {loadValue<float>(p, swap), loadValue<float>(p + 4, swap),
                       loadValue<float>(p + 8, swap)};
    cloud.intensity[i] = loadValue<float>(p + 12, swap);
  }
  checkCloud(file, cloud);
  return cloud;
}

}  // namespace pare::io
