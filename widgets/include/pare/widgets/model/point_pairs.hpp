#pragma once
/// @file point_pairs.hpp
/// @brief Manual alignment from picked point pairs: picks alternate between the clouds, each
///        completed pair joins the list, and three or more non-collinear pairs give the rigid
///        T_target_source (Kabsch) with per-pair residuals.
/// @note Plain C++ (no Qt).

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace pare::ui {

enum class PickedCloud { Source, Target };

/// @brief A point picked on one cloud, in that cloud's own frame.
struct PickedPoint {
  PickedCloud cloud = PickedCloud::Source;
  int index = -1;  ///< index in the cloud
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
};

struct PointPair {
  PickedPoint source;
  PickedPoint target;
};

/// @brief The alignment of the pairs, or why there is none.
struct PairAlignment {
  std::optional<Eigen::Isometry3d> T_target_source;
  std::vector<double> residuals;  ///< [m] ||T src_i - tgt_i|| per pair (with a transform)
  double rmse = 0.0;              ///< [m]
  std::string problem;            ///< empty with a transform
};

class PointPairs {
public:
  static constexpr int kMinPairs = 3;

  /// @brief Adds a pick. A pick on the other cloud than the pending one completes a pair;
  ///        a pick on the same cloud replaces the pending one.
  void add(const PickedPoint& pick);
  /// @brief Removes the pending pick if any, else the last pair.
  void removeLast();
  void clear();

  [[nodiscard]] const std::vector<PointPair>& pairs() const noexcept { return pairs_; }
  [[nodiscard]] const std::optional<PickedPoint>& pending() const noexcept { return pending_; }

  /// @brief Kabsch over the pairs. Needs kMinPairs pairs whose source points (and target
  ///        points) span a plane: collinear or repeated points leave the rotation about their
  ///        line undetermined.
  [[nodiscard]] PairAlignment solve() const;

private:
  std::vector<PointPair> pairs_;
  std::optional<PickedPoint> pending_;
};

}  // namespace pare::ui
