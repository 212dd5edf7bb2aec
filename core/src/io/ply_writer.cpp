// Binary little-endian PLY writing, through writeFileAtomically().

#include <pare/error.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/cloud_io.hpp>

#include <algorithm>
#include <ostream>
#include <utility>

#include "byte_order.hpp"

namespace pare::io {

namespace {

std::string plyHeader(const PointCloud& cloud) {
  std::string h = "ply\nformat binary_little_endian 1.0\ncomment written by PARE Workbench\n";
  h += "element vertex " + std::to_string(cloud.size()) + "\n";
  // A cloud stored against an origin is written in its file coordinates, which need double.
  h += cloud.origin.isZero(0.0) ? "property float x\nproperty float y\nproperty float z\n"
                                : "property double x\nproperty double y\nproperty double z\n";
  if (cloud.hasNormals()) h += "property float nx\nproperty float ny\nproperty float nz\n";
  if (cloud.hasColors()) h += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (cloud.hasIntensity()) h += "property float intensity\n";
  return h + "end_header\n";
}

/// Appends @p value's little-endian bytes.
template <typename T>
void putLittleEndian(std::string& out, T value) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (!detail::hostIsLittleEndian()) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  out.append(b, sizeof(T));
}

void appendVertex(std::string& out, const PointCloud& cloud, std::size_t i) {
  if (cloud.origin.isZero(0.0)) {
    for (int k = 0; k < 3; ++k) putLittleEndian(out, cloud.points[i][k]);
  } else {
    for (int k = 0; k < 3; ++k)
      putLittleEndian(out, static_cast<double>(cloud.points[i][k]) + cloud.origin[k]);
  }
  if (cloud.hasNormals()) {
    for (int k = 0; k < 3; ++k) putLittleEndian(out, cloud.normals[i][k]);
  }
  if (cloud.hasColors()) {
    for (const std::uint8_t c : cloud.colors[i]) out.push_back(static_cast<char>(c));
  }
  if (cloud.hasIntensity()) putLittleEndian(out, cloud.intensity[i]);
}

void writePlyBody(std::ostream& out, const PointCloud& cloud) {
  constexpr std::size_t kChunkPoints = 1 << 15;
  const std::string header = plyHeader(cloud);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  std::string chunk;
  chunk.reserve(kChunkPoints * 43);
  for (std::size_t start = 0; start < cloud.size() && out; start += kChunkPoints) {
    chunk.clear();
    const std::size_t stop = std::min(cloud.size(), start + kChunkPoints);
    for (std::size_t i = start; i < stop; ++i) appendVertex(chunk, cloud, i);
    out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
  }
}

}  // namespace

void addPlyToBatch(AtomicWriteBatch& batch, const std::filesystem::path& file,
                   const PointCloud& cloud) {
  const std::string problem = cloud.consistencyProblem();
  if (!problem.empty()) throw InvalidInput("writePly(" + file.string() + "): " + problem);
  if (cloud.empty()) throw InvalidInput("writePly(" + file.string() + "): the cloud is empty");
  const long bad = cloud.firstNonFinitePoint();
  if (bad >= 0) {
    throw InvalidInput("writePly(" + file.string() + "): non-finite coordinate at point " +
                       std::to_string(bad));
  }
  batch.add(file, [&cloud](std::ostream& out) { writePlyBody(out, cloud); });
}

void writePly(const std::filesystem::path& file, const PointCloud& cloud) {
  AtomicWriteBatch batch;
  addPlyToBatch(batch, file, cloud);
  batch.commit();
}

}  // namespace pare::io
