#include "preprocessing.hpp"

#include <pare/geometry/kdtree.hpp>
#include <pare/geometry/voxel_grid.hpp>

#include <algorithm>

namespace pare::learned {
namespace {

torch::Tensor pointsTensor(const std::vector<Eigen::Vector3f>& a,
                           const std::vector<Eigen::Vector3f>& b) {
  torch::Tensor t = torch::empty({static_cast<int64_t>(a.size() + b.size()), 3}, torch::kFloat32);
  float* out = t.data_ptr<float>();
  for (const auto* cloud : {&a, &b}) {
    for (const auto& p : *cloud) {
      *out++ = p.x();
      *out++ = p.y();
      *out++ = p.z();
    }
  }
  return t;
}

/// Restores the max-heap property below slot @p i of @p heap[0, n): moves down towards the larger
/// child (the right one only when strictly larger) until the parent is strictly larger.
void siftDown(std::pair<float, int>* heap, int i, int n) {
  for (;;) {
    int child = 2 * i + 1;
    if (child >= n) return;
    if (child + 1 < n && heap[child + 1].first > heap[child].first) ++child;
    if (heap[i].first > heap[child].first) return;
    std::swap(heap[i], heap[child]);
    i = child;
  }
}

/// Squared distance exactly as the reference computes it: float32, ((dx dx + dy dy) + dz dz),
/// no fused multiply-add (this file is compiled with -ffp-contract=off).
inline float referenceSqDistance(const Eigen::Vector3f& q, const Eigen::Vector3f& s) {
  const float dx = q.x() - s.x(), dy = q.y() - s.y(), dz = q.z() - s.z();
  const float xx = dx * dx, yy = dy * dy, zz = dz * dz;
  return (xx + yy) + zz;
}

void referenceHeapKnnInto(const std::vector<Eigen::Vector3f>& queries,
                          const std::vector<Eigen::Vector3f>& support, int k, int64_t offset,
                          int64_t* out) {
  const long n = static_cast<long>(queries.size());
  const auto kk = static_cast<std::size_t>(k);
#pragma omp parallel
  {
    std::vector<std::pair<float, int>> heap(kk);
#pragma omp for schedule(dynamic, 64)
    for (long q = 0; q < n; ++q) {
      std::fill(heap.begin(), heap.end(), std::pair<float, int>{1e10f, 0});
      const Eigen::Vector3f& p = queries[static_cast<std::size_t>(q)];
      for (std::size_t j = 0; j < support.size(); ++j) {
        const float d = referenceSqDistance(p, support[j]);
        if (d < heap[0].first) {
          heap[0] = {d, static_cast<int>(j)};
          siftDown(heap.data(), 0, k);
        }
      }
      for (int i = k - 1; i > 0; --i) {  // in-place heap sort: ascending distance
        std::swap(heap[0], heap[static_cast<std::size_t>(i)]);
        siftDown(heap.data(), 0, i);
      }
      int64_t* row = out + static_cast<std::size_t>(q) * kk;
      for (std::size_t j = 0; j < kk; ++j) row[j] = heap[j].second + offset;
    }
  }
}

/// k-NN of @p queries in @p support with ties broken by index, shifted by @p offset.
void knnInto(const std::vector<Eigen::Vector3f>& queries,
             const std::vector<Eigen::Vector3f>& support, int k, int64_t offset, int64_t* out,
             KnnOrder order) {
  if (queries.empty()) return;
  if (order == KnnOrder::ReferenceHeap) {
    referenceHeapKnnInto(queries, support, k, offset, out);
    return;
  }
  const KdTree tree(support);
  const KnnTable table = tree.knnBatch(queries, k);
  const auto kk = static_cast<std::size_t>(k);
  const long n = static_cast<long>(queries.size());
#pragma omp parallel for schedule(static)
  for (long q = 0; q < n; ++q) {
    const std::size_t row = static_cast<std::size_t>(q) * kk;
    std::vector<std::pair<float, int>> entries(kk);
    for (std::size_t j = 0; j < kk; ++j)
      entries[j] = {table.sqDistances[row + j], table.indices[row + j]};
    std::stable_sort(entries.begin(), entries.end());  // deterministic order on ties
    for (std::size_t j = 0; j < kk; ++j) out[row + j] = entries[j].second + offset;
  }
}

torch::Tensor stackedKnn(const std::vector<Eigen::Vector3f>& qRef,
                         const std::vector<Eigen::Vector3f>& sRef,
                         const std::vector<Eigen::Vector3f>& qSrc,
                         const std::vector<Eigen::Vector3f>& sSrc, int k, KnnOrder order) {
  torch::Tensor t =
      torch::empty({static_cast<int64_t>(qRef.size() + qSrc.size()), k}, torch::kInt64);
  int64_t* out = t.data_ptr<int64_t>();
  knnInto(qRef, sRef, k, 0, out, order);
  knnInto(qSrc, sSrc, k, static_cast<int64_t>(sRef.size()),
          out + qRef.size() * static_cast<std::size_t>(k), order);
  return t;
}

}  // namespace

std::vector<int64_t> referenceHeapKnn(const std::vector<Eigen::Vector3f>& queries,
                                      const std::vector<Eigen::Vector3f>& support, int k) {
  std::vector<int64_t> out(queries.size() * static_cast<std::size_t>(k));
  if (!queries.empty()) referenceHeapKnnInto(queries, support, k, 0, out.data());
  return out;
}

std::array<std::vector<Eigen::Vector3f>, 4> buildLevels(
    const std::vector<Eigen::Vector3f>& cloud, const ParenetConfig& config,
    const std::optional<Eigen::Vector3f>& origin) {
  std::array<std::vector<Eigen::Vector3f>, 4> levels;
  levels[0] = cloud;
  for (int l = 1; l < 4; ++l) {
    // The voxel is computed in double and handed over as float32, like the reference.
    const auto voxel = static_cast<float>(config.levelVoxel(l));
    levels[static_cast<std::size_t>(l)] = gridSubsample(levels[static_cast<std::size_t>(l - 1)],
                                                        voxel, VoxelOrder::ReferenceHash, origin);
  }
  return levels;
}

PyramidTensors buildPyramid(const std::vector<Eigen::Vector3f>& ref,
                            const std::vector<Eigen::Vector3f>& src, const ParenetConfig& config,
                            KnnOrder order, const GridOrigins& origins) {
  const auto r = buildLevels(ref, config, origins.ref);
  const auto s = buildLevels(src, config, origins.src);
  const int k = config.numNeighbors;
  PyramidTensors p;
  for (std::size_t l = 0; l < 4; ++l) {
    p.points[l] = pointsTensor(r[l], s[l]);
    p.lengths[l] = {static_cast<int64_t>(r[l].size()), static_cast<int64_t>(s[l].size())};
  }
  for (std::size_t l = 1; l < 4; ++l)
    p.neighbors[l - 1] = stackedKnn(r[l], r[l], s[l], s[l], k, order);
  for (std::size_t l = 0; l < 3; ++l)
    p.subsampling[l] = stackedKnn(r[l + 1], r[l], s[l + 1], s[l], k, order);
  for (std::size_t l = 0; l < 2; ++l)
    p.upsampling[l] = stackedKnn(r[l + 1], r[l + 2], s[l + 1], s[l + 2], 1, order);
  return p;
}

}  // namespace pare::learned
