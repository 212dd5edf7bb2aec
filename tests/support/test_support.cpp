#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace pare::test {

std::filesystem::path sharedRoot() { return std::filesystem::path(PARE_SHARED_DIR); }
std::filesystem::path sharedDir() { return sharedRoot() / "data"; }
std::filesystem::path testDataDir() { return std::filesystem::path(PARE_TEST_DATA_DIR); }
std::filesystem::path resourcesDir() { return std::filesystem::path(PARE_RESOURCES_DIR); }

double rotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Matrix3d R = a.linear().transpose() * b.linear();
  const double c = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

double translationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

std::string poseErrorText(const Eigen::Isometry3d& expected, const Eigen::Isometry3d& actual) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "RE=%.4f deg TE=%.4f m", rotationErrorDeg(expected, actual),
                translationError(expected, actual));
  return buf;
}

std::vector<Eigen::Vector3f> floorGrid(int n, float spacing) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      points.emplace_back(spacing * static_cast<float>(i), spacing * static_cast<float>(j), 0.0f);
  return points;
}

std::vector<Eigen::Vector3f> uniformPoints(std::size_t n, std::uint32_t seed, float lo, float hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  std::vector<Eigen::Vector3f> pts(n);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  return pts;
}

Eigen::Isometry3d knownTransform() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.4, -1.2, 2.5);
  return T;
}

}  // namespace pare::test
