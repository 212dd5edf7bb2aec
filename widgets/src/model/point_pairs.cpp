#include <pare/geometry/procrustes.hpp>
#include <pare/widgets/model/point_pairs.hpp>

#include <Eigen/SVD>

#include <cmath>

namespace pare::ui {

namespace {

/// Points spread over a plane at least: the second singular value of the centred points is
/// not negligible next to the first (relative 1e-3, i.e. a 1 m spread allows 1 mm off-line).
bool spansAPlane(const Eigen::Matrix3Xd& points) {
  const Eigen::Vector3d mean = points.rowwise().mean();
  const Eigen::Matrix3Xd centred = points.colwise() - mean;
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred);
  const Eigen::Vector3d s = svd.singularValues();
  return s[0] > 0.0 && s[1] > 1e-3 * s[0];
}

}  // namespace

void PointPairs::add(const PickedPoint& pick) {
  if (pending_ && pending_->cloud != pick.cloud) {
    PointPair pair;
    pair.source = pick.cloud == PickedCloud::Source ? pick : *pending_;
    pair.target = pick.cloud == PickedCloud::Target ? pick : *pending_;
    pairs_.push_back(pair);
    pending_.reset();
    return;
  }
  pending_ = pick;
}

void PointPairs::removeLast() {
  if (pending_) {
    pending_.reset();
  } else if (!pairs_.empty()) {
    pairs_.pop_back();
  }
}

void PointPairs::clear() {
  pairs_.clear();
  pending_.reset();
}

PairAlignment PointPairs::solve() const {
  PairAlignment a;
  const auto n = static_cast<Eigen::Index>(pairs_.size());
  if (n < kMinPairs) {
    a.problem = "pick at least " + std::to_string(kMinPairs) + " point pairs (" +
                std::to_string(n) + " so far)";
    return a;
  }
  Eigen::Matrix3Xd src(3, n);
  Eigen::Matrix3Xd tgt(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    src.col(i) = pairs_[static_cast<std::size_t>(i)].source.position.cast<double>();
    tgt.col(i) = pairs_[static_cast<std::size_t>(i)].target.position.cast<double>();
  }
  if (!spansAPlane(src) || !spansAPlane(tgt)) {
    a.problem = "the picked points lie on a line: pick at least one pair off it";
    return a;
  }
  const Eigen::Isometry3d T = kabsch(src, tgt);
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r = (T * Eigen::Vector3d(src.col(i)) - tgt.col(i)).norm();
    a.residuals.push_back(r);
    sum += r * r;
  }
  a.rmse = std::sqrt(sum / static_cast<double>(n));
  a.T_target_source = T;
  return a;
}

}  // namespace pare::ui
