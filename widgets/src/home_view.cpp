#include "home_view.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace pare::ui::detail {

namespace {

constexpr std::size_t kSamples = 20000;  // the shape is clear long before every point counts
constexpr double kInFrontShare = 0.99;   // share of points at z > 0 that marks a camera frame
constexpr double kFlatRatio = 0.5;       // thinnest spread below half the middle one: flat
constexpr double kUpCosine = 0.8;        // thinnest axis within 37 deg of z: z is up
constexpr double kEdgeOnCosine = 0.5;    // the view within 60 deg of the flat plane: edge-on

Eigen::Vector3d projectedUp(const Eigen::Vector3d& forward, const Eigen::Vector3d& wanted,
                            const Eigen::Vector3d& fallback) {
  Eigen::Vector3d up = wanted - wanted.dot(forward) * forward;
  if (up.norm() < 0.3) {
    up = fallback - fallback.dot(forward) * forward;
  }
  if (up.norm() < 1e-9) {
    up = forward.unitOrthogonal();
  }
  return up.normalized();
}

/// From above for z-up data (vertical +z), the front for y-up objects (vertical +y).
HomeDirection alongMinusZ(const Eigen::Vector3d& vertical) {
  return {-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), vertical};
}

}  // namespace

HomeDirection homeDirection(const PointCloud& cloud) {
  if (!cloud.origin.isZero()) {
    return alongMinusZ(Eigen::Vector3d::UnitZ());
  }
  HomeDirection home;
  if (cloud.size() < 3) {
    return home;
  }
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / kSamples);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  std::size_t inFront = 0;
  for (std::size_t i = 0; i < cloud.size(); i += stride, ++count) {
    mean += cloud.points[i].cast<double>();
    inFront += cloud.points[i].z() > 0.0f ? 1 : 0;
  }
  mean /= static_cast<double>(count);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < cloud.size(); i += stride) {
    const Eigen::Vector3d d = cloud.points[i].cast<double>() - mean;
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  if (solver.info() != Eigen::Success) {
    return home;
  }
  // Eigenvalues ascend: column 0 is the thinnest axis, 2 the widest.
  const Eigen::Vector3d spread = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Eigen::Vector3d thinnest = solver.eigenvectors().col(0);
  const bool flat = spread(0) < kFlatRatio * spread(1);
  const bool cameraFrame =
      static_cast<double>(inFront) >= kInFrontShare * static_cast<double>(count);
  if (!cameraFrame) {
    if (flat && std::abs(thinnest.z()) > kUpCosine) {
      return alongMinusZ(Eigen::Vector3d::UnitZ());
    }
    home = alongMinusZ(Eigen::Vector3d::UnitY());
  }
  if (flat && std::abs(thinnest.dot(home.forward)) < kEdgeOnCosine) {
    const Eigen::Vector3d wantedUp = home.up;
    home.forward = thinnest;
    // The camera sits at mean - t * forward: put it on the side of the sensor at the origin.
    if (mean.dot(home.forward) < 0.0) {
      home.forward = -home.forward;
    }
    home.up = projectedUp(home.forward, wantedUp, solver.eigenvectors().col(2));
  }
  return home;
}

}  // namespace pare::ui::detail
