#include <pare/geometry/kdtree.hpp>
#include <pare/geometry/overlap.hpp>

namespace pare {

double overlapRatio(const std::vector<Eigen::Vector3f>& source, const KdTree& target,
                    const Eigen::Isometry3d& T_target_source, float radius) {
  if (source.empty() || target.size() == 0) return 0.0;
  const Eigen::Matrix3f R = T_target_source.linear().cast<float>();
  const Eigen::Vector3f t = T_target_source.translation().cast<float>();
  const float r2 = radius * radius;
  long hits = 0;
  const long n = static_cast<long>(source.size());
#pragma omp parallel for reduction(+ : hits) schedule(static)
  for (long i = 0; i < n; ++i) {
    const auto [idx, d2] = target.nearest(R * source[static_cast<std::size_t>(i)] + t);
    if (idx >= 0 && d2 <= r2) ++hits;
  }
  return static_cast<double>(hits) / static_cast<double>(n);
}

double overlapRatio(const std::vector<Eigen::Vector3f>& source,
                    const std::vector<Eigen::Vector3f>& target,
                    const Eigen::Isometry3d& T_target_source, float radius) {
  return overlapRatio(source, KdTree(target), T_target_source, radius);
}

}  // namespace pare
