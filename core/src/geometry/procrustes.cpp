#include <pare/error.hpp>
#include <pare/geometry/procrustes.hpp>

#include <Eigen/SVD>

#include <string>

namespace pare {
namespace {

/// Rotation from a 3×3 cross-covariance H = sum w (src - cs)(tgt - ct)^T, reflection-safe.
Eigen::Matrix3d rotationFromCovariance(const Eigen::Matrix3d& H) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  return svd.matrixV() * D * svd.matrixU().transpose();
}

Eigen::Isometry3d assemble(const Eigen::Matrix3d& R, const Eigen::Vector3d& cs,
                           const Eigen::Vector3d& ct) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = ct - R * cs;
  return T;
}

}  // namespace

Eigen::Isometry3d weightedProcrustes(const std::vector<Eigen::Vector3f>& source,
                                     const std::vector<Eigen::Vector3f>& target,
                                     const std::vector<float>& weights) {
  if (source.size() != target.size() || (!weights.empty() && weights.size() != source.size())) {
    throw InvalidInput("procrustes: " + std::to_string(source.size()) + " source, " +
                       std::to_string(target.size()) + " target points and " +
                       std::to_string(weights.size()) + " weights do not match");
  }
  double wsum = 0.0;
  Eigen::Vector3d cs = Eigen::Vector3d::Zero();
  Eigen::Vector3d ct = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < source.size(); ++i) {
    const double w = weights.empty() ? 1.0 : std::max(0.0, static_cast<double>(weights[i]));
    wsum += w;
    cs += w * source[i].cast<double>();
    ct += w * target[i].cast<double>();
  }
  if (!(wsum > 0.0)) throw InvalidInput("procrustes: no pair with positive weight");
  cs /= wsum;
  ct /= wsum;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < source.size(); ++i) {
    const double w = weights.empty() ? 1.0 : std::max(0.0, static_cast<double>(weights[i]));
    if (w > 0.0)
      H += w * (source[i].cast<double>() - cs) * (target[i].cast<double>() - ct).transpose();
  }
  return assemble(rotationFromCovariance(H), cs, ct);
}

Eigen::Isometry3d kabsch(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target) {
  if (source.cols() != target.cols() || source.cols() == 0) {
    throw InvalidInput("kabsch: need equal, non-zero point counts");
  }
  const Eigen::Vector3d cs = source.rowwise().mean();
  const Eigen::Vector3d ct = target.rowwise().mean();
  const Eigen::Matrix3d H = (source.colwise() - cs) * (target.colwise() - ct).transpose();
  return assemble(rotationFromCovariance(H), cs, ct);
}

}  // namespace pare
