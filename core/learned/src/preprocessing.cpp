#include "preprocessing.hpp"

#include <pare/geometry/kdtree.hpp>
#include <pare/geometry/voxel_grid.hpp>

#include <algorithm>

namespace pare::learned {
namespace {

torch::Tensor pointsTensor(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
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

/// k-NN of @p queries in @p support with ties broken by index, shifted by @p offset.
void knnInto(const std::vector<Eigen::Vector3f>& queries, const std::vector<Eigen::Vector3f>& support,
             int k, int64_t offset, int64_t* out) {
  if (queries.empty()) return;
  const KdTree tree(support);
  const KnnTable table = tree.knnBatch(queries, k);
  const auto kk = static_cast<std::size_t>(k);
  const long n = static_cast<long>(queries.size());
#pragma omp parallel for schedule(static)
  for (long q = 0; q < n; ++q) {
    const std::size_t row = static_cast<std::size_t>(q) * kk;
    std::vector<std::pair<float, int>> entries(kk);
    for (std::size_t j = 0; j < kk; ++j) entries[j] = {table.sqDistances[row + j], table.indices[row + j]};
    std::stable_sort(entries.begin(), entries.end());  // deterministic order on ties
    for (std::size_t j = 0; j < kk; ++j) out[row + j] = entries[j].second + offset;
  }
}

torch::Tensor stackedKnn(const std::vector<Eigen::Vector3f>& qRef, const std::vector<Eigen::Vector3f>& sRef,
                         const std::vector<Eigen::Vector3f>& qSrc, const std::vector<Eigen::Vector3f>& sSrc, int k) {
  torch::Tensor t = torch::empty({static_cast<int64_t>(qRef.size() + qSrc.size()), k}, torch::kInt64);
  int64_t* out = t.data_ptr<int64_t>();
  knnInto(qRef, sRef, k, 0, out);
  knnInto(qSrc, sSrc, k, static_cast<int64_t>(sRef.size()), out + qRef.size() * static_cast<std::size_t>(k));
  return t;
}

}  // namespace

std::array<std::vector<Eigen::Vector3f>, 4> buildLevels(const std::vector<Eigen::Vector3f>& cloud,
                                                        const ParenetConfig& config) {
  std::array<std::vector<Eigen::Vector3f>, 4> levels;
  levels[0] = cloud;
  for (int l = 1; l < 4; ++l) {
    // The voxel is computed in double and handed over as float32, like the reference.
    const auto voxel = static_cast<float>(config.levelVoxel(l));
    levels[static_cast<std::size_t>(l)] = gridSubsample(levels[static_cast<std::size_t>(l - 1)], voxel, VoxelOrder::ReferenceHash);
  }
  return levels;
}

PyramidTensors buildPyramid(const std::vector<Eigen::Vector3f>& ref, const std::vector<Eigen::Vector3f>& src,
                            const ParenetConfig& config) {
  const auto r = buildLevels(ref, config);
  const auto s = buildLevels(src, config);
  const int k = config.numNeighbors;
  PyramidTensors p;
  for (std::size_t l = 0; l < 4; ++l) {
    p.points[l] = pointsTensor(r[l], s[l]);
    p.lengths[l] = {static_cast<int64_t>(r[l].size()), static_cast<int64_t>(s[l].size())};
  }
  for (std::size_t l = 1; l < 4; ++l) p.neighbors[l - 1] = stackedKnn(r[l], r[l], s[l], s[l], k);
  for (std::size_t l = 0; l < 3; ++l) p.subsampling[l] = stackedKnn(r[l + 1], r[l], s[l + 1], s[l], k);
  for (std::size_t l = 0; l < 2; ++l) p.upsampling[l] = stackedKnn(r[l + 1], r[l + 2], s[l + 1], s[l + 2], 1);
  return p;
}

}  // namespace pare::learned
