#pragma once
// Private: normals, FPFH descriptors (Rusu et al. 2009) and descriptor matching.

#include <pare/point_cloud.hpp>

#include <array>
#include <vector>

namespace pare::detail {

using Fpfh = std::array<float, 33>;

/// Normals by PCA over neighbours within @p radius (at most @p maxNeighbors nearest, 0 = all),
/// oriented towards the origin (the sensor of a fragment in its own frame).
/// Points with fewer than 3 neighbours in the radius use their @p fallbackNeighbors nearest
/// points instead (0 = no fallback: Open3D's behaviour, the normal stays (0, 0, 1)); sparse
/// regions such as far LiDAR returns need it, or point-to-plane ICP pulls along a false z.
std::vector<Eigen::Vector3f> estimateNormals(const std::vector<Eigen::Vector3f>& points,
                                             float radius, int maxNeighbors, int numThreads,
                                             int fallbackNeighbors = 0);

/// FPFH descriptors over neighbours within @p radius (at most @p maxNeighbors, 0 = all).
std::vector<Fpfh> computeFpfh(const std::vector<Eigen::Vector3f>& points,
                              const std::vector<Eigen::Vector3f>& normals, float radius,
                              int maxNeighbors, int numThreads);

/// For each source descriptor, the index of the nearest target descriptor (L2) and the distance.
void matchFeatures(const std::vector<Fpfh>& source, const std::vector<Fpfh>& target,
                   std::vector<int>& nearestTarget, std::vector<float>& distance);

}  // namespace pare::detail
