#pragma once
// Shared by the ScanSim tests: small configs, distances, cloud comparisons.

#include <pare/error.hpp>
#include <pare/geometry/kdtree.hpp>
#include <pare/geometry/overlap.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/sim/depth_sensor.hpp>
#include <pare/sim/furniture.hpp>
#include <pare/sim/ray_scene.hpp>
#include <pare/sim/scan_sim.hpp>
#include <pare/sim/self_supervised.hpp>

#include <QElapsedTimer>
#include <QTemporaryDir>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <numeric>

#include "test_support.hpp"

namespace scan_sim_test {

using namespace pare;
using namespace pare::sim;

inline constexpr std::uint64_t kBaseSeed = 20240611;
inline constexpr int kNumScenes = 3;

inline double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::infinity();
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Nearest-target distances [m] of the source points mapped by T.
inline std::vector<double> nnDistances(const std::vector<Eigen::Vector3f>& source,
                                       const KdTree& target, const Eigen::Isometry3d& T) {
  std::vector<double> d;
  d.reserve(source.size());
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (const auto& p : source)
    d.push_back(std::sqrt(static_cast<double>(target.nearest(Tf * p).second)));
  return d;
}

/// The source points (every @p stride-th) that overlap the target under T_gt (NN < radius).
inline std::vector<Eigen::Vector3f> overlappingPoints(const PointCloud& source,
                                                      const KdTree& target,
                                                      const Eigen::Isometry3d& T_gt, double radius,
                                                      std::size_t stride) {
  std::vector<Eigen::Vector3f> sampled;
  for (std::size_t i = 0; i < source.size(); i += stride) sampled.push_back(source.points[i]);
  const std::vector<double> d = nnDistances(sampled, target, T_gt);
  std::vector<Eigen::Vector3f> out;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i] < radius) out.push_back(sampled[i]);
  }
  return out;
}

/// Mean NN distance [m] of @p points mapped by T, each capped at 10 cm.
inline double meanDistance(const std::vector<Eigen::Vector3f>& points, const KdTree& target,
                           const Eigen::Isometry3d& T) {
  double sum = 0.0;
  for (const double d : nnDistances(points, target, T)) sum += std::min(d, 0.1);
  return sum / static_cast<double>(std::max<std::size_t>(1, points.size()));
}

/// Mean of meanDistance() under T turned by @p angleDeg about each axis of the target frame
/// (a rotation error of angleDeg).
inline double meanAfterTurns(const std::vector<Eigen::Vector3f>& points, const KdTree& target,
                             const Eigen::Isometry3d& T, double angleDeg) {
  double sum = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Isometry3d R(
        Eigen::AngleAxisd(angleDeg * M_PI / 180.0, Eigen::Vector3d::Unit(axis)));
    sum += meanDistance(points, target, R * T);
  }
  return sum / 3.0;
}

/// Checks that T_gt aligns the overlap to sensor noise (median NN distance < 1.5 cm) and that a
/// 2-degree rotation error is clearly worse. Returns the worse / good ratio of mean distances.
inline double checkGroundTruth(const PointCloud& source, const KdTree& target,
                               const Eigen::Isometry3d& T_gt, double radius) {
  const std::vector<Eigen::Vector3f> points = overlappingPoints(source, target, T_gt, radius, 2);
  const double med = median(nnDistances(points, target, T_gt));
  const double good = meanDistance(points, target, T_gt);
  const double turned = meanAfterTurns(points, target, T_gt, 2.0);
  if (!(med < 0.015))
    QTest::qFail(qPrintable(QString("median NN distance %1 m").arg(med)), __FILE__, __LINE__);
  if (!(turned > 1.3 * good))
    QTest::qFail(qPrintable(QString("turned %1 vs %2 m").arg(turned).arg(good)), __FILE__,
                 __LINE__);
  return turned / good;
}

inline ScanSimConfig smallConfig() {
  ScanSimConfig c;
  c.numFragments = 3;
  c.framesPerFragment = 20;
  return c;
}

inline QString xyz(const Eigen::Vector3f& v) {
  return QStringLiteral("(%1, %2, %3)")
      .arg(v.x(), 0, 'f', 3)
      .arg(v.y(), 0, 'f', 3)
      .arg(v.z(), 0, 'f', 3);
}

/// The first part of @p item outside its footprint (x within 1.1 cm, back -y within @p backSlack,
/// front +y within 5 cm for handles) or outside [floor, 2.5 m ceiling], described with @p label;
/// empty when every part is inside.
inline QString partOutsideFootprint(const FurnitureItem& item, const QString& label,
                                    float backSlack) {
  const Eigen::Vector2f h = item.halfSize;
  for (const Primitive& p : item.parts) {
    const Eigen::AlignedBox3f box = primitiveBounds(p);
    const bool inside = box.min().x() >= -h.x() - 0.011f && box.max().x() <= h.x() + 0.011f &&
                        box.min().y() >= -h.y() - backSlack && box.max().y() <= h.y() + 0.05f &&
                        box.min().z() >= -1e-4f && box.max().z() <= 2.5f + 1e-4f;
    if (!inside) {
      return QStringLiteral("%1: part %2..%3 (m), footprint half size %4 x %5")
          .arg(label, xyz(box.min()), xyz(box.max()))
          .arg(h.x())
          .arg(h.y());
    }
  }
  return {};
}

/// Rooms of scenes 0-5 made with @p base and with @p with (an option switched on): the option keeps
/// the outline, the camera path of the optioned room never enters a solid, and @p plain holds for
/// every room without it. Returns in how many rooms with it @p got holds.
inline int roomsWithOption(const RoomConfig& base, const RoomConfig& with,
                           const TrajectoryConfig& trajectory,
                           const std::function<bool(const Room&)>& plain,
                           const std::function<bool(const Room&)>& got) {
  int count = 0;
  for (int i = 0; i < 6; ++i) {
    SimRng rngA(sceneSeed(kBaseSeed, i));
    SimRng rngB(sceneSeed(kBaseSeed, i));
    const Room a = generateRoom(base, rngA);
    const Room b = generateRoom(with, rngB);
    if (b.outline != a.outline)
      QTest::qFail("the option changed the room's outline", __FILE__, __LINE__);
    if (!plain(a))
      QTest::qFail(qPrintable(QStringLiteral("room %1 without the option has it").arg(i)), __FILE__,
                   __LINE__);
    count += got(b);
    const RayScene scene(b.primitives);
    for (const auto& pose : generateTrajectory(b, 300, trajectory, rngB)) {
      if (scene.inside(pose.translation().cast<float>())) {
        QTest::qFail(qPrintable(QStringLiteral("room %1: the camera is inside a solid").arg(i)),
                     __FILE__, __LINE__);
        break;
      }
    }
  }
  return count;
}

inline bool sameCloud(const PointCloud& a, const PointCloud& b) {
  return a.points.size() == b.points.size() &&
         std::equal(a.points.begin(), a.points.end(), b.points.begin(),
                    [](const Eigen::Vector3f& p, const Eigen::Vector3f& q) { return p == q; });
}

}  // namespace scan_sim_test
