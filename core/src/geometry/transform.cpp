#include <pare/geometry/transform.hpp>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <random>

namespace pare {

PointCloud transformed(const PointCloud& cloud, const Eigen::Isometry3d& T) {
  PointCloud out = cloud;
  transformInPlace(out.points, T);
  const Eigen::Matrix3f R = T.linear().cast<float>();
  for (auto& n : out.normals) n = R * n;
  return out;
}

Eigen::Isometry3d toFileFrame(const Eigen::Isometry3d& T_local, const Eigen::Vector3d& sourceOrigin,
                              const Eigen::Vector3d& targetOrigin) {
  Eigen::Isometry3d T = T_local;
  T.translation() = targetOrigin + T_local.translation() - T_local.linear() * sourceOrigin;
  return T;
}

Eigen::Isometry3d toLocalFrame(const Eigen::Isometry3d& T_file, const Eigen::Vector3d& sourceOrigin,
                               const Eigen::Vector3d& targetOrigin) {
  Eigen::Isometry3d T = T_file;
  T.translation() = T_file.translation() + T_file.linear() * sourceOrigin - targetOrigin;
  return T;
}

void transformInPlace(std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  for (auto& p : points) p = (R * p.cast<double>() + t).cast<float>();
}

bool isRigid(const Eigen::Matrix4d& M, double tolerance) {
  if (!M.allFinite()) return false;
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6) return false;
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= tolerance &&
         R.determinant() > 0.0;
}

Eigen::Isometry3d orthonormalized(const Eigen::Matrix4d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(Eigen::Matrix3d(M.topLeftCorner<3, 3>()),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixU() * D * svd.matrixV().transpose();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

double rotationAngleDeg(const Eigen::Isometry3d& T) {
  const double c = std::clamp((T.linear().trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

bool posesWithin(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double maxRotationDeg,
                 double maxTranslation) {
  return rotationAngleDeg(a.inverse() * b) < maxRotationDeg &&
         (a.translation() - b.translation()).norm() < maxTranslation;
}

Eigen::Matrix3d randomRotation(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  return q.toRotationMatrix();
}

Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T, double angleDeg, double translation,
                            std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
  Eigen::Vector3d dir(normal(rng), normal(rng), normal(rng));
  axis.normalize();
  dir.normalize();
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  delta.linear() = Eigen::AngleAxisd(angleDeg * M_PI / 180.0, axis).toRotationMatrix();
  delta.translation() = translation * dir;
  return delta * T;
}

Eigen::Vector3d centroid(const std::vector<Eigen::Vector3f>& points) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p.cast<double>();
  return points.empty() ? c : Eigen::Vector3d(c / static_cast<double>(points.size()));
}

}  // namespace pare
