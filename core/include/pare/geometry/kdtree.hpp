#pragma once
/// @file kdtree.hpp
/// @brief Exact 3-D nearest-neighbour search (k-NN and radius), batch queries in parallel.

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace pare {

/// @brief k-NN results for a batch of queries: row-major [numQueries × k], each row sorted by
///        increasing distance (see KdTree::knnBatch for supports smaller than k).
struct KnnTable {
  int k = 0;
  std::vector<int> indices;        ///< numQueries * k
  std::vector<float> sqDistances;  ///< numQueries * k, squared Euclidean [m²]
  [[nodiscard]] std::size_t numQueries() const noexcept {
    return k > 0 ? indices.size() / static_cast<std::size_t>(k) : 0;
  }
  [[nodiscard]] int index(std::size_t query, int j) const {
    return indices[query * static_cast<std::size_t>(k) + static_cast<std::size_t>(j)];
  }
  [[nodiscard]] float sqDistance(std::size_t query, int j) const {
    return sqDistances[query * static_cast<std::size_t>(k) + static_cast<std::size_t>(j)];
  }
};

/// @brief A kd-tree over a fixed set of points (copied in). Build once, query many times.
/// @note Queries are const and thread-safe.
class KdTree {
public:
  explicit KdTree(const std::vector<Eigen::Vector3f>& points);
  ~KdTree();
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;

  [[nodiscard]] std::size_t size() const noexcept;
  [[nodiscard]] const std::vector<Eigen::Vector3f>& points() const noexcept;

  /// @brief Nearest neighbour of @p query: index and squared distance; index -1 if empty.
  [[nodiscard]] std::pair<int, float> nearest(const Eigen::Vector3f& query) const;
  /// @brief k nearest, sorted ascending. Appends to the outputs after clearing them.
  void knn(const Eigen::Vector3f& query, int k, std::vector<int>& indices,
           std::vector<float>& sqDistances) const;
  /// @brief All points within @p radius, sorted ascending, at most @p maxNeighbors (0 = all).
  void radius(const Eigen::Vector3f& query, float radius, std::vector<int>& indices,
              std::vector<float>& sqDistances, int maxNeighbors = 0) const;

  /// @brief Batch k-NN in parallel. If the tree has fewer than k points the tail slots repeat
  ///        index 0 (the reference kernel's behaviour, spec §2.4) with distance +inf.
  [[nodiscard]] KnnTable knnBatch(const std::vector<Eigen::Vector3f>& queries, int k) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pare
