#include <pare/geometry/kdtree.hpp>
#include <pare/geometry/voxel_grid.hpp>
#include <pare/registration/input_check.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace pare {

namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, fmt, a, b, c);
  return buffer;
}

}  // namespace

CloudStats cloudStats(const PointCloud& cloud, std::size_t spacingSamples, std::uint64_t seed) {
  CloudStats s;
  s.points = cloud.size();
  if (cloud.points.empty()) {
    return s;
  }
  Eigen::Vector3f lo = cloud.points.front();
  Eigen::Vector3f hi = lo;
  for (const Eigen::Vector3f& p : cloud.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  s.extent = (hi - lo).cast<double>();
  if (cloud.size() < 2 || spacingSamples == 0) {
    return s;
  }
  const KdTree tree(cloud.points);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, cloud.size() - 1);
  const std::size_t n = std::min(spacingSamples, cloud.size());
  std::vector<double> spacing;
  spacing.reserve(n);
  std::vector<int> indices;
  std::vector<float> sq;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t q = n == cloud.size() ? i : pick(rng);
    tree.knn(cloud.points[q], 2, indices, sq);
    if (sq.size() == 2) {
      spacing.push_back(std::sqrt(static_cast<double>(sq[1])));  // [0] is the point itself
    }
  }
  if (!spacing.empty()) {
    auto mid = spacing.begin() + static_cast<std::ptrdiff_t>(spacing.size() / 2);
    std::nth_element(spacing.begin(), mid, spacing.end());
    s.medianSpacing = *mid;
  }
  return s;
}

std::size_t occupiedVoxels(const PointCloud& cloud, double voxelSize) {
  if (cloud.points.empty()) {
    return 0;
  }
  return gridSubsample(cloud.points, static_cast<float>(voxelSize)).size();
}

std::size_t distinctPoints(const PointCloud& cloud) {
  std::vector<Eigen::Vector3f> p = cloud.points;
  const auto less = [](const Eigen::Vector3f& u, const Eigen::Vector3f& v) {
    return std::lexicographical_compare(u.data(), u.data() + 3, v.data(), v.data() + 3);
  };
  std::sort(p.begin(), p.end(), less);
  return static_cast<std::size_t>(std::unique(p.begin(), p.end()) - p.begin());
}

double adaptedVoxelSize(const PointCloud& a, const PointCloud& b, double preferred,
                        std::size_t minPoints, std::size_t maxPoints) {
  if (a.points.empty() || b.points.empty() || !(preferred > 0.0)) return preferred;
  const auto kept = [&](double v) { return std::min(occupiedVoxels(a, v), occupiedVoxels(b, v)); };
  constexpr double kStep = 1.25;
  constexpr int kMaxSteps = 60;  // 1.25^60 ~ 6e5: from metres to micrometres
  double v = preferred;
  std::size_t n = kept(v);
  if (n < minPoints) {
    // Distinct points: a cloud stored twice (or with many points at one place) never keeps
    // 90 % of its size at any voxel, and the search would shrink to nothing.
    const std::size_t all = std::min(distinctPoints(a), distinctPoints(b));
    for (int i = 0; i < kMaxSteps && n < minPoints && n < all * 9 / 10; ++i) n = kept(v /= kStep);
  } else if (n > maxPoints) {
    for (int i = 0; i < kMaxSteps && n > maxPoints; ++i) n = kept(v *= kStep);
  }
  // Points far apart for the voxel (an object in millimetres read as metres: 150 "m" across with
  // 1 "m" spacing) keep their count at any finer voxel, and neighbourhoods of a few voxels then
  // hold no neighbour: grow the voxel to about 4 spacings (what the defaults are to room scans
  // of 1-1.5 cm spacing) while enough points remain.
  // (Only measured where the voxel keeps most points: otherwise it is not finer than the data.)
  const bool keepsMost = 2 * n >= std::min(a.size(), b.size());
  const double spacing =
      keepsMost ? std::max(cloudStats(a, 500).medianSpacing, cloudStats(b, 500).medianSpacing)
                : 0.0;
  if (spacing > 4.0 * v) {
    // A small cloud (fewer than minPoints) may lose up to half its points on the way.
    const std::size_t keep =
        std::min<std::size_t>(minPoints, std::min(distinctPoints(a), distinctPoints(b)) / 2);
    for (int i = 0; i < kMaxSteps && v < 4.0 * spacing && kept(v * kStep) >= keep; ++i) v *= kStep;
  }
  return v;
}

PyramidCounts pyramidCounts(const PointCloud& cloud, double inputVoxel, double voxelRatio,
                            int levels) {
  PyramidCounts c;
  c.inputVoxel = inputVoxel;
  c.superpointVoxel = inputVoxel * std::pow(voxelRatio, levels);
  if (cloud.points.empty()) {
    return c;
  }
  std::vector<Eigen::Vector3f> level = gridSubsample(cloud.points, static_cast<float>(inputVoxel));
  c.inputPoints = level.size();
  for (int l = 1; l <= levels; ++l) {
    level = gridSubsample(level, static_cast<float>(inputVoxel * std::pow(voxelRatio, l)));
  }
  c.superpoints = level.size();
  return c;
}

std::vector<std::string> inputWarnings(const std::string& name, const CloudStats& stats,
                                       const PyramidCounts& pyramid) {
  std::vector<std::string> w;
  if (stats.points == 0) {
    w.push_back(name + ": the cloud is empty");
    return w;
  }
  const double size = stats.extent.maxCoeff();
  // A room is 2-20 m, a street scan up to a few hundred metres, with mm-cm spacing. Extents of
  // kilometres with a spacing of several "metres" are millimetre (or centimetre) numbers.
  if (size > 1000.0 && stats.medianSpacing > 0.5) {
    w.push_back(name + format(": extent %.0f m with %.2f m point spacing looks like millimetres "
                              "(PARE Workbench reads metres); scale the file by 0.001",
                              size, stats.medianSpacing));
  } else if (size > 250.0 && stats.medianSpacing > 0.5) {
    w.push_back(name + format(": extent %.0f m with %.2f m point spacing looks like centimetres "
                              "(PARE Workbench reads metres); scale the file by 0.01",
                              size, stats.medianSpacing));
  } else if (size < 0.05) {
    w.push_back(name + format(": extent %.4f m is tiny for a scan; are the numbers in "
                              "kilometres, or is this a normalised object?",
                              size));
  }
  if (pyramid.inputVoxel > 0.0 && stats.medianSpacing > 4.0 * pyramid.inputVoxel) {
    w.push_back(name + format(": point spacing %.3f m is much coarser than the %.3f m input "
                              "voxel; the network will see a sparse, unfamiliar cloud",
                              stats.medianSpacing, pyramid.inputVoxel));
  }
  if (pyramid.superpointVoxel > 0.0) {
    if (pyramid.superpoints < kFewestSuperpoints) {
      w.push_back(name + format(": only %.0f superpoints at %.2f m; too few to match (wrong "
                                "units, or a config for larger scenes?)",
                                static_cast<double>(pyramid.superpoints), pyramid.superpointVoxel));
    } else if (pyramid.superpoints > kMostSuperpoints) {
      w.push_back(name + format(": %.0f superpoints at %.2f m; coarse attention grows with "
                                "their square (slow, memory-hungry): crop the scan or use a "
                                "coarser config",
                                static_cast<double>(pyramid.superpoints), pyramid.superpointVoxel));
    }
  }
  return w;
}

}  // namespace pare
