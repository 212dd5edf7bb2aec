#include <pare/geometry/kdtree.hpp>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <limits>

namespace pare {

struct KdTree::Impl {
  std::vector<Eigen::Vector3f> points;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::KdTreeFLANN<pcl::PointXYZ> tree{/*sorted=*/true};
};

namespace {
pcl::PointXYZ toPcl(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

KdTree::KdTree(const std::vector<Eigen::Vector3f>& points) : impl_(std::make_unique<Impl>()) {
  impl_->points = points;
  impl_->cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) (*impl_->cloud)[i] = toPcl(points[i]);
  if (!points.empty()) impl_->tree.setInputCloud(impl_->cloud);
}

KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

std::size_t KdTree::size() const noexcept { return impl_->points.size(); }
const std::vector<Eigen::Vector3f>& KdTree::points() const noexcept { return impl_->points; }

std::pair<int, float> KdTree::nearest(const Eigen::Vector3f& query) const {
  // FLANN aborts on a NaN/Inf query; such a point has no neighbour.
  if (impl_->points.empty() || !query.allFinite())
    return {-1, std::numeric_limits<float>::infinity()};
  std::vector<int> idx(1);
  std::vector<float> d(1);
  impl_->tree.nearestKSearch(toPcl(query), 1, idx, d);
  return {idx[0], d[0]};
}

void KdTree::knn(const Eigen::Vector3f& query, int k, std::vector<int>& indices,
                 std::vector<float>& sqDistances) const {
  indices.clear();
  sqDistances.clear();
  if (impl_->points.empty() || k <= 0 || !query.allFinite()) return;
  impl_->tree.nearestKSearch(toPcl(query), k, indices, sqDistances);
}

void KdTree::radius(const Eigen::Vector3f& query, float radius, std::vector<int>& indices,
                    std::vector<float>& sqDistances, int maxNeighbors) const {
  indices.clear();
  sqDistances.clear();
  if (impl_->points.empty() || !(radius > 0.0f) || !query.allFinite()) return;
  impl_->tree.radiusSearch(toPcl(query), radius, indices, sqDistances,
                           static_cast<unsigned int>(std::max(0, maxNeighbors)));
}

KnnTable KdTree::knnBatch(const std::vector<Eigen::Vector3f>& queries, int k) const {
  KnnTable table;
  table.k = k;
  const auto kk = static_cast<std::size_t>(std::max(k, 0));
  table.indices.assign(queries.size() * kk, 0);
  table.sqDistances.assign(queries.size() * kk, 0.0f);
  if (k <= 0 || impl_->points.empty()) return table;
  const long n = static_cast<long>(queries.size());
#pragma omp parallel
  {
    std::vector<int> idx;
    std::vector<float> d;
#pragma omp for schedule(static)
    for (long q = 0; q < n; ++q) {
      knn(queries[static_cast<std::size_t>(q)], k, idx, d);
      const std::size_t row = static_cast<std::size_t>(q) * kk;
      for (std::size_t j = 0; j < kk; ++j) {
        if (j < idx.size()) {
          table.indices[row + j] = idx[j];
          table.sqDistances[row + j] = d[j];
        } else {  // fewer support points than k: repeat local index 0 (reference behaviour)
          table.indices[row + j] = 0;
          table.sqDistances[row + j] = std::numeric_limits<float>::infinity();
        }
      }
    }
  }
  return table;
}

}  // namespace pare
