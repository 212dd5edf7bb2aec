#include <pare/point_cloud.hpp>

#include <cmath>

namespace pare {

std::string PointCloud::consistencyProblem() const {
  const auto check = [this](std::size_t n, const char* what) -> std::string {
    if (n != 0 && n != points.size()) {
      return std::string(what) + " count " + std::to_string(n) + " differs from point count " +
             std::to_string(points.size());
    }
    return {};
  };
  for (const auto& problem : {check(normals.size(), "normal"), check(colors.size(), "colour"),
                              check(intensity.size(), "intensity")}) {
    if (!problem.empty()) return problem;
  }
  return {};
}

Eigen::Vector3d originFor(const Eigen::Vector3d& first) noexcept {
  if (!first.allFinite() || first.cwiseAbs().maxCoeff() <= kLargeCoordinate)
    return Eigen::Vector3d::Zero();
  return first.array().round().matrix();
}

long PointCloud::firstNonFinitePoint() const noexcept {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) return static_cast<long>(i);
  }
  return -1;
}

Bounds computeBounds(const std::vector<Eigen::Vector3f>& points) {
  Bounds b;
  for (const auto& p : points) {
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
  }
  return b;
}

}  // namespace pare
