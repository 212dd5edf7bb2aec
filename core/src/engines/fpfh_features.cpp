#include "engines/fpfh_features.hpp"

#include <pare/geometry/kdtree.hpp>

#include <Eigen/Eigenvalues>
#include <pcl/kdtree/impl/kdtree_flann.hpp>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace pare::detail {
namespace {

constexpr int kBins = 11;  // per angular feature; 3 × 11 = 33

/// Neighbours within radius, nearest first, at most maxNeighbors (0 = all), excluding the query.
void hybridNeighbors(const KdTree& tree, const Eigen::Vector3f& q, float radius, int maxNeighbors,
                     std::vector<int>& idx, std::vector<float>& d2) {
  if (maxNeighbors > 0) {
    tree.knn(q, maxNeighbors + 1, idx, d2);
    const float r2 = radius * radius;
    std::size_t keep = 0;
    while (keep < idx.size() && d2[keep] <= r2) ++keep;
    idx.resize(keep);
    d2.resize(keep);
  } else {
    tree.radius(q, radius, idx, d2);
  }
}

/// Adds the three binned angular features of the pair (p, np) -> (q, nq) into @p hist.
void accumulatePair(const Eigen::Vector3f& p, const Eigen::Vector3f& np, const Eigen::Vector3f& q,
                    const Eigen::Vector3f& nq, float weight, Fpfh& hist) {
  Eigen::Vector3f d = q - p;
  const float dist = d.norm();
  if (dist <= 0.0f) return;
  d /= dist;
  // Darboux frame at the point whose normal is closer to the connecting line (order-invariant).
  Eigen::Vector3f u = np, n2 = nq;
  if (std::abs(np.dot(d)) < std::abs(nq.dot(d))) {
    u = nq;
    n2 = np;
    d = -d;
  }
  Eigen::Vector3f v = u.cross(d);
  const float vn = v.norm();
  if (vn <= 1e-12f) return;
  v /= vn;
  const Eigen::Vector3f w = u.cross(v);
  const float alpha = v.dot(n2);                         // [-1, 1]
  const float phi = u.dot(d);                            // [-1, 1]
  const float theta = std::atan2(w.dot(n2), u.dot(n2));  // [-pi, pi]
  const auto bin = [](float x01) {
    return std::clamp(static_cast<int>(x01 * kBins), 0, kBins - 1);
  };
  hist[static_cast<std::size_t>(
      bin((theta + static_cast<float>(M_PI)) / (2.0f * static_cast<float>(M_PI))))] += weight;
  hist[static_cast<std::size_t>(kBins + bin((alpha + 1.0f) * 0.5f))] += weight;
  hist[static_cast<std::size_t>(2 * kBins + bin((phi + 1.0f) * 0.5f))] += weight;
}

void normalizeSubHistograms(Fpfh& h) {
  for (int s = 0; s < 3; ++s) {
    float sum = 0.0f;
    for (int b = 0; b < kBins; ++b) sum += h[static_cast<std::size_t>(s * kBins + b)];
    if (sum <= 0.0f) continue;
    for (int b = 0; b < kBins; ++b) h[static_cast<std::size_t>(s * kBins + b)] *= 100.0f / sum;
  }
}

}  // namespace

std::vector<Eigen::Vector3f> estimateNormals(const std::vector<Eigen::Vector3f>& points,
                                             float radius, int maxNeighbors, int numThreads,
                                             int fallbackNeighbors) {
  const KdTree tree(points);
  std::vector<Eigen::Vector3f> normals(points.size(), Eigen::Vector3f::UnitZ());
  const long n = static_cast<long>(points.size());
#pragma omp parallel num_threads(numThreads > 0 ? numThreads : omp_get_max_threads())
  {
    std::vector<int> idx;
    std::vector<float> d2;
#pragma omp for schedule(dynamic, 256)
    for (long i = 0; i < n; ++i) {
      const Eigen::Vector3f& p = points[static_cast<std::size_t>(i)];
      hybridNeighbors(tree, p, radius, maxNeighbors, idx, d2);
      if (idx.size() < 3 && fallbackNeighbors >= 3) tree.knn(p, fallbackNeighbors, idx, d2);
      if (idx.size() < 3) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int j : idx) mean += points[static_cast<std::size_t>(j)].cast<double>();
      mean /= static_cast<double>(idx.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (int j : idx) {
        const Eigen::Vector3d e = points[static_cast<std::size_t>(j)].cast<double>() - mean;
        cov += e * e.transpose();
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      Eigen::Vector3f normal = eig.eigenvectors().col(0).cast<float>();
      if (normal.dot(-p) < 0.0f) normal = -normal;  // face the sensor at the origin
      normals[static_cast<std::size_t>(i)] = normal;
    }
  }
  return normals;
}

std::vector<Fpfh> computeFpfh(const std::vector<Eigen::Vector3f>& points,
                              const std::vector<Eigen::Vector3f>& normals, float radius,
                              int maxNeighbors, int numThreads) {
  const KdTree tree(points);
  const long n = static_cast<long>(points.size());
  std::vector<std::vector<int>> neighbors(points.size());
  std::vector<std::vector<float>> distances(points.size());
  std::vector<Fpfh> spfh(points.size());
  const int threads = numThreads > 0 ? numThreads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
  for (long i = 0; i < n; ++i) {  // simplified point feature histograms
    const auto si = static_cast<std::size_t>(i);
    std::vector<float> d2;
    hybridNeighbors(tree, points[si], radius, maxNeighbors, neighbors[si], d2);
    Fpfh h{};
    for (int j : neighbors[si]) {
      if (static_cast<std::size_t>(j) == si) continue;
      accumulatePair(points[si], normals[si], points[static_cast<std::size_t>(j)],
                     normals[static_cast<std::size_t>(j)], 1.0f, h);
    }
    normalizeSubHistograms(h);
    spfh[si] = h;
    distances[si].resize(d2.size());
    for (std::size_t k = 0; k < d2.size(); ++k) distances[si][k] = std::sqrt(d2[k]);
  }
  std::vector<Fpfh> fpfh(points.size());
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
  for (long i = 0; i < n; ++i) {  // FPFH = own SPFH + distance-weighted neighbour SPFHs
    const auto si = static_cast<std::size_t>(i);
    Fpfh h = spfh[si];
    const auto& nb = neighbors[si];
    float wsum = 0.0f;
    Fpfh acc{};
    for (std::size_t k = 0; k < nb.size(); ++k) {
      const auto j = static_cast<std::size_t>(nb[k]);
      if (j == si || distances[si][k] <= 0.0f) continue;
      const float w = 1.0f / distances[si][k];
      wsum += w;
      for (std::size_t b = 0; b < h.size(); ++b) acc[b] += w * spfh[j][b];
    }
    if (wsum > 0.0f) {
      for (std::size_t b = 0; b < h.size(); ++b) h[b] += acc[b] / wsum;
    }
    normalizeSubHistograms(h);
    fpfh[si] = h;
  }
  return fpfh;
}

void matchFeatures(const std::vector<Fpfh>& source, const std::vector<Fpfh>& target,
                   std::vector<int>& nearestTarget, std::vector<float>& distance) {
  nearestTarget.assign(source.size(), -1);
  distance.assign(source.size(), 0.0f);
  if (target.empty()) return;
  // Exact nearest neighbour in descriptor space with a kd-tree (FLANN single index): FPFH
  // histograms have a low intrinsic dimension, so this beats a brute-force GEMM from a few
  // thousand points on (40k-point LiDAR scans: 26 s brute force).
  pcl::PointCloud<pcl::FPFHSignature33>::Ptr cloud(new pcl::PointCloud<pcl::FPFHSignature33>);
  cloud->resize(target.size());
  for (std::size_t i = 0; i < target.size(); ++i) {
    std::copy(target[i].begin(), target[i].end(), (*cloud)[i].histogram);
  }
  pcl::KdTreeFLANN<pcl::FPFHSignature33> tree;
  tree.setInputCloud(cloud);
  const long n = static_cast<long>(source.size());
#pragma omp parallel
  {
    pcl::Indices idx(1);
    std::vector<float> d2(1);
    pcl::FPFHSignature33 query;
#pragma omp for schedule(dynamic, 256)
    for (long i = 0; i < n; ++i) {
      const auto si = static_cast<std::size_t>(i);
      std::copy(source[si].begin(), source[si].end(), query.histogram);
      if (tree.nearestKSearch(query, 1, idx, d2) == 1) {
        nearestTarget[si] = idx[0];
        distance[si] = std::sqrt(std::max(0.0f, d2[0]));
      }
    }
  }
}

}  // namespace pare::detail
