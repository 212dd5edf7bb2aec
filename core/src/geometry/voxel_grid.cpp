#include <pare/error.hpp>
#include <pare/geometry/voxel_grid.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <string>
#include <unordered_map>

namespace pare {
namespace {

/// Voxel key per point, exactly as the reference grid subsampling computes it (spec §2.2).
std::vector<std::uint64_t> voxelKeys(
    const std::vector<Eigen::Vector3f>& points, float voxelSize,
    const std::optional<Eigen::Vector3f>& givenOrigin = std::nullopt) {
  if (!(voxelSize > 0.0f) || !std::isfinite(voxelSize)) {
    throw InvalidInput("voxel size must be a positive finite number, got " +
                       std::to_string(voxelSize));
  }
  const Bounds bounds = computeBounds(points);
  if (givenOrigin &&
      (!givenOrigin->allFinite() || (givenOrigin->array() > bounds.min.array()).any())) {
    char text[200];
    std::snprintf(
        text, sizeof text,
        "grid origin (%g, %g, %g) is not finite or lies above the cloud's minimum (%g, %g, %g)",
        givenOrigin->x(), givenOrigin->y(), givenOrigin->z(), bounds.min.x(), bounds.min.y(),
        bounds.min.z());
    throw InvalidInput(text);
  }
  const Eigen::Vector3f origin = givenOrigin.value_or(bounds.min);
  // n_x, n_y as in the reference; n_z only for the overflow check.
  const Eigen::Vector3d cells =
      ((bounds.max - origin).cast<double>() / voxelSize).array().floor() + 1.0;
  if (cells.prod() > 9.0e18) {
    throw InvalidInput("voxel size " + std::to_string(voxelSize) +
                       " m is too small for the cloud's extent (grid would have " +
                       std::to_string(cells.prod()) + " cells)");
  }
  // Grid dimensions in float arithmetic, as the reference computes them.
  const auto nx =
      static_cast<std::uint64_t>(std::floor((bounds.max.x() - origin.x()) / voxelSize)) + 1;
  const auto ny =
      static_cast<std::uint64_t>(std::floor((bounds.max.y() - origin.y()) / voxelSize)) + 1;
  std::vector<std::uint64_t> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f rel = (points[i] - origin) / voxelSize;
    const auto ix = static_cast<std::uint64_t>(std::floor(rel.x()));
    const auto iy = static_cast<std::uint64_t>(std::floor(rel.y()));
    const auto iz = static_cast<std::uint64_t>(std::floor(rel.z()));
    keys[i] = ix + nx * (iy + ny * iz);
  }
  return keys;
}

/// Groups point indices by voxel: returns the voxel (output slot) of every point, slots ordered
/// by ascending key, and the number of slots.
std::size_t assignSlots(const std::vector<std::uint64_t>& keys, std::vector<int>& slotOfPoint) {
  std::vector<std::uint32_t> order(keys.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&keys](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  slotOfPoint.assign(keys.size(), -1);
  int slot = -1;
  for (std::size_t j = 0; j < order.size(); ++j) {
    if (j == 0 || keys[order[j]] != keys[order[j - 1]]) ++slot;
    slotOfPoint[order[j]] = slot;
  }
  return static_cast<std::size_t>(slot + 1);
}

}  // namespace

std::vector<Eigen::Vector3f> gridSubsample(const std::vector<Eigen::Vector3f>& points,
                                           float voxelSize, VoxelOrder order,
                                           const std::optional<Eigen::Vector3f>& origin) {
  if (points.empty()) return {};
  const std::vector<std::uint64_t> keys = voxelKeys(points, voxelSize, origin);
  std::vector<int> slotOfPoint;
  std::size_t numSlots = 0;
  if (order == VoxelOrder::AscendingKey) {
    numSlots = assignSlots(keys, slotOfPoint);
  } else {
    // Same container and insertion sequence as the reference: its iteration order is the order.
    std::unordered_map<std::size_t, int> firstSeen;
    for (const std::uint64_t k : keys) firstSeen.emplace(static_cast<std::size_t>(k), 0);
    int slot = 0;
    for (auto& entry : firstSeen) entry.second = slot++;
    slotOfPoint.resize(keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i)
      slotOfPoint[i] = firstSeen.at(static_cast<std::size_t>(keys[i]));
    numSlots = firstSeen.size();
  }
  std::vector<Eigen::Vector3f> sums(numSlots, Eigen::Vector3f::Zero());
  std::vector<int> counts(numSlots, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {  // float32, input order
    const auto s = static_cast<std::size_t>(slotOfPoint[i]);
    sums[s] += points[i];
    counts[s] += 1;
  }
  for (std::size_t s = 0; s < numSlots; ++s) sums[s] *= static_cast<float>(1.0 / counts[s]);
  return sums;
}

PointCloud voxelDownsample(const PointCloud& cloud, float voxelSize,
                           std::vector<int>* voxelOfPoint) {
  if (const auto problem = cloud.consistencyProblem(); !problem.empty())
    throw InvalidInput(problem);
  PointCloud out;
  if (cloud.empty()) return out;
  std::vector<int> slotOfPoint;
  const std::size_t n = assignSlots(voxelKeys(cloud.points, voxelSize), slotOfPoint);
  std::vector<float> counts(n, 0.0f);
  std::vector<Eigen::Vector3f> colorSums(cloud.hasColors() ? n : 0, Eigen::Vector3f::Zero());
  out.points.assign(n, Eigen::Vector3f::Zero());
  if (cloud.hasNormals()) out.normals.assign(n, Eigen::Vector3f::Zero());
  if (cloud.hasIntensity()) out.intensity.assign(n, 0.0f);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto s = static_cast<std::size_t>(slotOfPoint[i]);
    out.points[s] += cloud.points[i];
    counts[s] += 1.0f;
    if (cloud.hasNormals()) out.normals[s] += cloud.normals[i];
    if (cloud.hasColors()) {
      colorSums[s] += Eigen::Vector3f(cloud.colors[i][0], cloud.colors[i][1], cloud.colors[i][2]);
    }
    if (cloud.hasIntensity()) out.intensity[s] += cloud.intensity[i];
  }
  for (std::size_t s = 0; s < n; ++s) {
    out.points[s] /= counts[s];
    if (cloud.hasNormals()) out.normals[s].normalize();
    if (cloud.hasIntensity()) out.intensity[s] /= counts[s];
  }
  if (cloud.hasColors()) {
    out.colors.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      const Eigen::Vector3f c = (colorSums[s] / counts[s]).array().round().min(255.0f).max(0.0f);
      out.colors[s] = {static_cast<std::uint8_t>(c.x()), static_cast<std::uint8_t>(c.y()),
                       static_cast<std::uint8_t>(c.z())};
    }
  }
  if (voxelOfPoint) *voxelOfPoint = std::move(slotOfPoint);
  return out;
}

}  // namespace pare
