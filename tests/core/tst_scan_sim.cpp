// ScanSim: determinism, exact ground truth, overlap regimes, 3DMatch-like fragments, the sensor
// and ray caster, dataset files, and self-supervised pairs from a real 3DMatch fragment.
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

using namespace pare;
using namespace pare::sim;

namespace {

constexpr std::uint64_t kBaseSeed = 20240611;
constexpr int kNumScenes = 3;

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::infinity();
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Nearest-target distances [m] of the source points mapped by T.
std::vector<double> nnDistances(const std::vector<Eigen::Vector3f>& source, const KdTree& target,
                                const Eigen::Isometry3d& T) {
  std::vector<double> d;
  d.reserve(source.size());
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (const auto& p : source)
    d.push_back(std::sqrt(static_cast<double>(target.nearest(Tf * p).second)));
  return d;
}

/// The source points (every @p stride-th) that overlap the target under T_gt (NN < radius).
std::vector<Eigen::Vector3f> overlappingPoints(const PointCloud& source, const KdTree& target,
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
double meanDistance(const std::vector<Eigen::Vector3f>& points, const KdTree& target,
                    const Eigen::Isometry3d& T) {
  double sum = 0.0;
  for (const double d : nnDistances(points, target, T)) sum += std::min(d, 0.1);
  return sum / static_cast<double>(std::max<std::size_t>(1, points.size()));
}

/// Mean of meanDistance() under T turned by @p angleDeg about each axis of the target frame
/// (a rotation error of angleDeg).
double meanAfterTurns(const std::vector<Eigen::Vector3f>& points, const KdTree& target,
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
double checkGroundTruth(const PointCloud& source, const KdTree& target,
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

ScanSimConfig smallConfig() {
  ScanSimConfig c;
  c.numFragments = 3;
  c.framesPerFragment = 20;
  return c;
}

QString xyz(const Eigen::Vector3f& v) {
  return QStringLiteral("(%1, %2, %3)")
      .arg(v.x(), 0, 'f', 3)
      .arg(v.y(), 0, 'f', 3)
      .arg(v.z(), 0, 'f', 3);
}

/// The first part of @p item outside its footprint (x within 1.1 cm, back -y within @p backSlack,
/// front +y within 5 cm for handles) or outside [floor, 2.5 m ceiling], described with @p label;
/// empty when every part is inside.
QString partOutsideFootprint(const FurnitureItem& item, const QString& label, float backSlack) {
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
int roomsWithOption(const RoomConfig& base, const RoomConfig& with,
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

bool sameCloud(const PointCloud& a, const PointCloud& b) {
  return a.points.size() == b.points.size() &&
         std::equal(a.points.begin(), a.points.end(), b.points.begin(),
                    [](const Eigen::Vector3f& p, const Eigen::Vector3f& q) { return p == q; });
}

}  // namespace

class TestScanSim : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void initTestCase();
  void rayCasterHitsAnalyticSolids();
  void sensorNoiseFollowsTheKinectModel();
  void sensorRangeAndGrazingDropout();
  void trajectoryStaysInFreeSpace();
  void sameSeedGivesIdenticalScenes();
  void extraClutterKeepsRoomAndPath();
  void kitchenRunsStandInTheRoom();
  void officesStandInTheRoom();
  void softFurnishingsStandInTheRoom();
  void odometryDriftBlursFragmentsNotPoses();
  void groundTruthAlignsPairs();
  void overlapCoversBothRegimes();
  void fragmentsLookLike3DMatch();
  void datasetFilesRoundTrip();
  void rejectsBadSettings();
  void selfSupervisedPairsFromRealScan();

private:
  std::vector<SimScene> scenes_;
  ScanSimConfig config_;
};

void TestScanSim::initTestCase() {
  for (int i = 0; i < kNumScenes; ++i) {
    QElapsedTimer timer;
    timer.start();
    scenes_.push_back(simulateScene(config_, sceneSeed(kBaseSeed, i)));
    const SimScene& s = scenes_.back();
    qInfo("scene %d: %.2f s, room %.1f x %.1f x %.1f m, %d primitives, %zu fragments, %zu pairs", i,
          timer.elapsed() / 1000.0, s.info.roomSize.x(), s.info.roomSize.y(), s.info.roomSize.z(),
          s.info.numPrimitives, s.fragments.size(), s.pairs.size());
    QVERIFY(!s.cancelled);
  }
}

void TestScanSim::rayCasterHitsAnalyticSolids() {
  const RayScene scene({makeBox(Eigen::Vector3f(0, 0, 5), Eigen::Vector3f(2, 2, 2)),
                        makeCylinder(Eigen::Vector3f(3, 0, -1), 0.5f, 2.0f),
                        makeSphere(Eigen::Vector3f(-3, 0, 0), 1.0f)});
  const Eigen::Vector3f o = Eigen::Vector3f::Zero();
  const RayHit box = scene.intersect(o, Eigen::Vector3f::UnitZ());
  QCOMPARE(box.primitive, 0);
  QVERIFY(std::abs(box.t - 4.0f) < 1e-5f);
  QVERIFY((box.normal - Eigen::Vector3f(0, 0, -1)).norm() < 1e-5f);
  const RayHit cyl = scene.intersect(o, Eigen::Vector3f::UnitX());
  QCOMPARE(cyl.primitive, 1);
  QVERIFY(std::abs(cyl.t - 2.5f) < 1e-5f);
  const RayHit sph = scene.intersect(o, -Eigen::Vector3f::UnitX());
  QCOMPARE(sph.primitive, 2);
  QVERIFY(std::abs(sph.t - 2.0f) < 1e-5f);
  // The cylinder's top cap, from above.
  const RayHit cap = scene.intersect(Eigen::Vector3f(3.2f, 0, 4), -Eigen::Vector3f::UnitZ());
  QCOMPARE(cap.primitive, 1);
  QVERIFY(std::abs(cap.t - 3.0f) < 1e-5f);
  QVERIFY(!scene.intersect(o, -Eigen::Vector3f::UnitZ()).hit());
  QVERIFY(!scene.intersect(o, Eigen::Vector3f::UnitZ(), 1e-4f, 3.9f).hit());  // tMax respected
  QVERIFY(scene.inside(Eigen::Vector3f(0, 0, 5)));
  QVERIFY(!scene.inside(Eigen::Vector3f(0, 0, 0)));
  // An ellipsoid with semi-axes 1, 0.5, 0.25 at (0, 4, 0), turned 90 deg: its 1 m axis along y.
  const RayScene egg(
      {makeEllipsoid(Eigen::Vector3f(0, 4, 0), Eigen::Vector3f(1.0f, 0.5f, 0.25f), 1.5707963f)});
  const RayHit e = egg.intersect(o, Eigen::Vector3f::UnitY());
  QCOMPARE(e.primitive, 0);
  QVERIFY(std::abs(e.t - 3.0f) < 1e-5f);
  QVERIFY((e.normal - Eigen::Vector3f(0, -1, 0)).norm() < 1e-5f);
  const RayHit top = egg.intersect(Eigen::Vector3f(0, 4, 3), -Eigen::Vector3f::UnitZ());
  QVERIFY(std::abs(top.t - 2.75f) < 1e-5f);
  QVERIFY((top.normal - Eigen::Vector3f(0, 0, 1)).norm() < 1e-5f);
  // Off-axis: at (0.3, 4, z) the surface is at z = 0.25 sqrt(1 - (0.3 / 0.5)^2) = 0.2 (x is the 0.5
  // m axis now).
  const RayHit side = egg.intersect(Eigen::Vector3f(0.3f, 4, 3), -Eigen::Vector3f::UnitZ());
  QVERIFY(std::abs(side.t - 2.8f) < 1e-5f);
  QVERIFY(!egg.intersect(Eigen::Vector3f(0.6f, 4, 3), -Eigen::Vector3f::UnitZ()).hit());
  QVERIFY(egg.inside(Eigen::Vector3f(0, 4.9f, 0)));
  QVERIFY(!egg.inside(Eigen::Vector3f(0.6f, 4, 0)));
  const Eigen::AlignedBox3f eb = primitiveBounds(egg.primitives()[0]);
  QVERIFY((eb.min() - Eigen::Vector3f(-0.5f, 3.0f, -0.25f)).norm() < 1e-5f);
  QVERIFY((eb.max() - Eigen::Vector3f(0.5f, 5.0f, 0.25f)).norm() < 1e-5f);
}

void TestScanSim::sensorNoiseFollowsTheKinectModel() {
  // A wall 2 m in front of the camera, facing it.
  const RayScene scene({makeBox(Eigen::Vector3f(0, 0, 2.05f), Eigen::Vector3f(20, 20, 0.1f))});
  SensorConfig s;
  s.distortion = 0.0f;
  s.lateralNoisePx = 0.0f;
  const DepthSensor sensor(DepthCamera{}, s, 1);
  const DepthFrame frame = sensor.render(scene, Eigen::Isometry3d::Identity(), 2);
  QVERIFY(frame.points.size() > 0.9 * frame.width * frame.height);  // ~2 % random dropout only
  double sum = 0.0, sum2 = 0.0;
  for (const auto& p : frame.points) {
    sum += p.z() - 2.0;
    sum2 += (p.z() - 2.0) * (p.z() - 2.0);
  }
  const double n = static_cast<double>(frame.points.size());
  const double sigma = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  // Nguyen et al.: 0.0012 + 0.0019 * 1.6^2 = 6.1 mm; quantisation adds about 3.4 mm rms.
  qInfo("depth noise at 2 m: mean %.4f m, sigma %.4f m", sum / n, sigma);
  QVERIFY2(sigma > 0.005 && sigma < 0.009, qPrintable(QString::number(sigma)));
  QVERIFY(std::abs(sum / n) < 0.002);
  for (std::size_t i = 0; i < frame.points.size(); ++i)
    QVERIFY(std::abs(frame.truePoints[i].z() - 2.0f) < 1e-4f);
}

void TestScanSim::sensorRangeAndGrazingDropout() {
  const DepthSensor sensor(DepthCamera{}, SensorConfig{}, 1);
  const RayScene far({makeBox(Eigen::Vector3f(0, 0, 5.05f), Eigen::Vector3f(20, 20, 0.1f))});
  QCOMPARE(sensor.render(far, Eigen::Isometry3d::Identity(), 3).points.size(), std::size_t(0));
  const RayScene near({makeBox(Eigen::Vector3f(0, 0, 0.35f), Eigen::Vector3f(20, 20, 0.1f))});
  QCOMPARE(sensor.render(near, Eigen::Isometry3d::Identity(), 3).points.size(), std::size_t(0));
  // A floor seen from 1 m above, looking horizontally: the far floor is grazing (no returns
  // beyond 75 degrees incidence, i.e. within 15 degrees of the horizon).
  const RayScene floor({makeBox(Eigen::Vector3f(0, 0, -0.05f), Eigen::Vector3f(40, 40, 0.1f))});
  const Eigen::Isometry3d T = cameraPose(Eigen::Vector3d(0, 0, 1.0), 0.0, 0.0, 0.0);
  const DepthFrame frame = sensor.render(floor, T, 4);
  QVERIFY(!frame.points.empty());
  for (const auto& p : frame.points) {
    const double belowHorizon = std::atan2(p.y(), p.z()) * 180.0 / M_PI;  // camera y points down
    QVERIFY2(belowHorizon > 14.0, qPrintable(QString::number(belowHorizon)));
  }
}

void TestScanSim::trajectoryStaysInFreeSpace() {
  SimRng rng(sceneSeed(kBaseSeed, 0));
  const Room room = generateRoom(config_.room, rng);
  const RayScene scene(room.primitives);
  const auto poses = generateTrajectory(room, 500, config_.trajectory, rng);
  QCOMPARE(poses.size(), std::size_t(500));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d p = poses[i].translation();
    QVERIFY(room.contains(p.head<2>().cast<float>()));
    QVERIFY(room.wallDistance(p.head<2>().cast<float>()) > 0.2f);
    QVERIFY(!scene.inside(p.cast<float>()));
    QVERIFY(p.z() > 0.95 && p.z() < 1.85);
    QVERIFY(isRigid(poses[i].matrix(), 1e-9));
    if (i > 0) {  // smooth: at most a few cm and a few degrees per frame
      QVERIFY((p - poses[i - 1].translation()).norm() < 0.04);
      QVERIFY(rotationAngleDeg(poses[i - 1].inverse() * poses[i]) < 3.0);
    }
  }
}

void TestScanSim::sameSeedGivesIdenticalScenes() {
  const ScanSimConfig cfg = smallConfig();
  const SimScene a = simulateScene(cfg, 77);
  const SimScene b = simulateScene(cfg, 77);
  const SimScene c = simulateScene(cfg, 78);
  QCOMPARE(a.fragments.size(), b.fragments.size());
  for (std::size_t f = 0; f < a.fragments.size(); ++f) {
    QVERIFY(sameCloud(a.fragments[f].cloud, b.fragments[f].cloud));
    QVERIFY(a.fragments[f].T_world_fragment.matrix() == b.fragments[f].T_world_fragment.matrix());
  }
  QCOMPARE(a.pairs.size(), b.pairs.size());
  for (std::size_t p = 0; p < a.pairs.size(); ++p) {
    QCOMPARE(a.pairs[p].source, b.pairs[p].source);
    QCOMPARE(a.pairs[p].target, b.pairs[p].target);
    QCOMPARE(a.pairs[p].overlap, b.pairs[p].overlap);
    QVERIFY(a.pairs[p].T_target_source.matrix() == b.pairs[p].T_target_source.matrix());
  }
  QVERIFY(!sameCloud(a.fragments[0].cloud, c.fragments[0].cloud));
}

// RoomConfig::extraClutter appends objects to the same room and leaves the camera path alone, so
// a seed's scene differs only by them (and the scenes made before the option are unchanged).
void TestScanSim::extraClutterKeepsRoomAndPath() {
  RoomConfig cluttered = config_.room;
  cluttered.extraClutter = 20.0f;
  for (int i = 0; i < 4; ++i) {
    SimRng rngA(sceneSeed(kBaseSeed, i));
    SimRng rngB(sceneSeed(kBaseSeed, i));
    const Room a = generateRoom(config_.room, rngA);
    const Room b = generateRoom(cluttered, rngB);
    QCOMPARE(b.outline.size(), a.outline.size());
    QCOMPARE(b.obstacles.size(), a.obstacles.size());
    QCOMPARE(b.numFurniture, a.numFurniture);
    QVERIFY2(
        b.primitives.size() >= a.primitives.size() + 20,
        qPrintable(QStringLiteral("%1 vs %2").arg(b.primitives.size()).arg(a.primitives.size())));
    for (std::size_t k = 0; k < a.primitives.size(); ++k) {
      QVERIFY(a.primitives[k].T_world_local.matrix() == b.primitives[k].T_world_local.matrix());
      QVERIFY(a.primitives[k].halfExtents == b.primitives[k].halfExtents);
    }
    const auto posesA = generateTrajectory(a, 300, config_.trajectory, rngA);
    const auto posesB = generateTrajectory(b, 300, config_.trajectory, rngB);
    QCOMPARE(posesB.size(), posesA.size());
    const RayScene sceneB(b.primitives);
    for (std::size_t k = 0; k < posesA.size(); ++k) {
      QVERIFY(posesA[k].matrix() == posesB[k].matrix());
      QVERIFY2(!sceneB.inside(posesB[k].translation().cast<float>()),
               "the camera is inside the clutter");
    }
  }
  ScanSimConfig bad = smallConfig();
  bad.room.extraClutter = -1.0f;
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)simulateScene(bad, 1));
}

void TestScanSim::kitchenRunsStandInTheRoom() {
  // The fitted kitchen on its own: every part inside its footprint (against the wall at -y,
  // handles at most a few cm proud at the front) and under the ceiling; many small parts.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SimRng rng(seed);
    const float length = static_cast<float>(rng.uniform(1.2, 4.5));
    const FurnitureItem k = kitchenRun(length, 2.5f, seed % 4 != 0, rng);
    QVERIFY2(k.parts.size() >= 25, qPrintable(QStringLiteral("%1 parts").arg(k.parts.size())));
    QCOMPARE(k.halfSize.x(), 0.5f * length);
    const QString outside = partOutsideFootprint(k, QStringLiteral("seed %1").arg(seed), 0.0f);
    QVERIFY2(outside.isEmpty(), qPrintable(outside));
  }
  // In rooms: a kitchen in (nearly) every room, none without the option, the camera never inside
  // one.
  RoomConfig withKitchen = config_.room;
  withKitchen.kitchenProbability = 1.0;
  const int kitchens = roomsWithOption(
      config_.room, withKitchen, config_.trajectory,
      [](const Room& r) { return r.numKitchenRuns == 0; },
      [](const Room& r) { return r.numKitchenRuns >= 1; });
  QVERIFY2(kitchens >= 5, qPrintable(QStringLiteral("%1 of 6 rooms got a kitchen").arg(kitchens)));
  ScanSimConfig bad = smallConfig();
  bad.room.kitchenProbability = 1.5;
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)simulateScene(bad, 1));
}

void TestScanSim::officesStandInTheRoom() {
  // Each office and soft-furnishing item on its own: every part inside its footprint (handles at
  // most a few cm proud at the front, +y) and between the floor and a 2.5 m ceiling; tipped parts
  // among the screens and backrests.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SimRng rng(seed);
    const std::array<FurnitureItem, 8> items = {
        workstation(rng), swivelChair(rng), filingCabinet(rng),   binderShelf(2.5f, rng),
        softBed(rng),     nightstand(rng),  softSofa(rng, false), softSofa(rng, true)};
    for (const FurnitureItem& item : items) {
      QVERIFY(item.parts.size() >= 3);
      const QString outside = partOutsideFootprint(
          item, QStringLiteral("seed %1, kind %2").arg(seed).arg(static_cast<int>(item.kind)),
          0.011f);
      QVERIFY2(outside.isEmpty(), qPrintable(outside));
    }
    // The screens and the backrest are tipped: their local z is not the world's.
    const auto tipped = [](const FurnitureItem& item) {
      return std::count_if(item.parts.begin(), item.parts.end(), [](const Primitive& p) {
        return std::abs(p.T_world_local.linear()(2, 2)) < 0.9999f;
      });
    };
    QVERIFY2(tipped(items[0]) + tipped(items[1]) >= 1,
             qPrintable(QStringLiteral("seed %1: nothing tipped").arg(seed)));
  }
  // In rooms: desks in (nearly) every room, none without the option, the camera never inside.
  RoomConfig office = config_.room;
  office.officeProbability = 1.0;
  const int offices = roomsWithOption(
      config_.room, office, config_.trajectory,
      [](const Room& r) { return r.numWorkstations == 0; },
      [](const Room& r) { return r.numWorkstations >= 2; });
  QVERIFY2(offices >= 5,
           qPrintable(QStringLiteral("%1 of 6 rooms got two or more desks").arg(offices)));
  ScanSimConfig bad = smallConfig();
  bad.room.officeProbability = -0.1;
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)simulateScene(bad, 1));
}

void TestScanSim::softFurnishingsStandInTheRoom() {
  // Soft rooms: ellipsoids (bedding, cushions, bags) and curtain folds in (nearly) every room,
  // none without the option, and the camera never inside anything.
  RoomConfig soft = config_.room;
  soft.softProbability = 1.0;
  const auto ellipsoids = [](const Room& r) {
    return std::count_if(r.primitives.begin(), r.primitives.end(),
                         [](const Primitive& p) { return p.shape == Shape::Ellipsoid; });
  };
  const int furnished = roomsWithOption(
      config_.room, soft, config_.trajectory,
      [&](const Room& r) { return r.numSoftItems == 0 && ellipsoids(r) == 0; },
      [&](const Room& r) { return r.numSoftItems >= 1 && ellipsoids(r) >= 5; });
  QVERIFY2(furnished >= 5,
           qPrintable(QStringLiteral("%1 of 6 rooms got soft furniture").arg(furnished)));
  ScanSimConfig bad = smallConfig();
  bad.room.softProbability = 2.0;
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)simulateScene(bad, 1));
}

// The fusion's odometry error (driftRotationDeg / driftTranslation, pare sim --drift) moves the
// points of a fragment's later frames, so a fragment lies further from the one fused with exact
// poses the larger the drift; the fragments' ground-truth poses are the same at every setting.
void TestScanSim::odometryDriftBlursFragmentsNotPoses() {
  const auto withDrift = [](float scale) {
    ScanSimConfig c = smallConfig();
    c.driftRotationDeg *= scale;
    c.driftTranslation *= scale;
    return simulateScene(c, 4242);
  };
  const SimScene exact = withDrift(0.0f), usual = withDrift(1.0f), large = withDrift(8.0f);
  QCOMPARE(usual.fragments.size(), exact.fragments.size());
  QCOMPARE(large.fragments.size(), exact.fragments.size());
  for (std::size_t f = 0; f < exact.fragments.size(); ++f) {
    QVERIFY(usual.fragments[f].T_world_fragment.matrix() ==
            exact.fragments[f].T_world_fragment.matrix());
    QVERIFY(large.fragments[f].T_world_fragment.matrix() ==
            exact.fragments[f].T_world_fragment.matrix());
    const KdTree tree(exact.fragments[f].cloud.points);
    const double dUsual =
        meanDistance(usual.fragments[f].cloud.points, tree, Eigen::Isometry3d::Identity());
    const double dLarge =
        meanDistance(large.fragments[f].cloud.points, tree, Eigen::Isometry3d::Identity());
    qInfo("fragment %zu: mean distance to the exact fusion %.2f mm (default drift), %.2f mm (8x)",
          f, 1e3 * dUsual, 1e3 * dLarge);
    QVERIFY(dLarge > dUsual + 0.002);
  }
}

void TestScanSim::groundTruthAlignsPairs() {
  int checked = 0;
  std::vector<double> ratios;
  for (const SimScene& scene : scenes_) {
    std::vector<std::unique_ptr<KdTree>> trees;
    for (const auto& f : scene.fragments) trees.push_back(std::make_unique<KdTree>(f.cloud.points));
    for (const SimPair& p : scene.pairs) {
      const PointCloud& src = scene.fragments[static_cast<std::size_t>(p.source)].cloud;
      const KdTree& tgt = *trees[static_cast<std::size_t>(p.target)];
      const Eigen::Isometry3d T_world_s =
          scene.fragments[static_cast<std::size_t>(p.source)].T_world_fragment;
      const Eigen::Isometry3d T_world_t =
          scene.fragments[static_cast<std::size_t>(p.target)].T_world_fragment;
      PARE_EXPECT_POSE_NEAR(T_world_t.inverse() * T_world_s, p.T_target_source, 1e-5, 1e-9);
      ratios.push_back(checkGroundTruth(src, tgt, p.T_target_source, config_.overlapRadius));
      if (QTest::currentTestFailed()) return;
      ++checked;
    }
  }
  QVERIFY(checked >= 10);
  qInfo("%d pairs: 2-degree turns raise the mean NN distance %.2f x (median over pairs)", checked,
        median(ratios));
  QVERIFY(median(ratios) > 1.8);
}

void TestScanSim::overlapCoversBothRegimes() {
  std::array<int, 10> histogram{};
  int lo = 0, hi = 0;
  for (const SimScene& scene : scenes_) {
    for (const SimPair& p : scene.pairs) {
      QVERIFY(p.overlap >= config_.minOverlap && p.overlap <= config_.maxOverlap);
      histogram[static_cast<std::size_t>(std::min(9, static_cast<int>(p.overlap * 10)))] += 1;
      (p.overlap < 0.3 ? lo : hi) += 1;
    }
    // The sampled overlap agrees with the overlap of all points.
    for (std::size_t k = 0; k < scene.pairs.size(); k += 5) {
      const SimPair& p = scene.pairs[k];
      const double exact =
          overlapRatio(scene.fragments[static_cast<std::size_t>(p.source)].cloud.points,
                       scene.fragments[static_cast<std::size_t>(p.target)].cloud.points,
                       p.T_target_source, config_.overlapRadius);
      QVERIFY2(std::abs(exact - p.overlap) < 0.03,
               qPrintable(QString("%1 vs %2").arg(exact).arg(p.overlap)));
    }
  }
  QString text;
  for (std::size_t b = 0; b < histogram.size(); ++b)
    text += QString(" [%1,%2):%3").arg(b / 10.0).arg((b + 1) / 10.0).arg(histogram[b]);
  qInfo("overlap histogram:%s", qPrintable(text));
  QVERIFY2(lo >= 3, "too few 3DLoMatch-like pairs (overlap 0.1-0.3)");
  QVERIFY2(hi >= 10, "too few 3DMatch-like pairs (overlap > 0.3)");
}

void TestScanSim::fragmentsLookLike3DMatch() {
  std::vector<double> counts;
  int inRange = 0;
  for (const SimScene& scene : scenes_) {
    QCOMPARE(static_cast<int>(scene.fragments.size()), config_.numFragments);
    for (const SimFragment& f : scene.fragments) {
      QVERIFY(f.cloud.firstNonFinitePoint() < 0);
      QCOMPARE(static_cast<int>(f.T_world_camera.size()), config_.framesPerFragment);
      QVERIFY(f.T_world_camera.front().matrix() == f.T_world_fragment.matrix());
      counts.push_back(static_cast<double>(f.cloud.size()));
      inRange += f.cloud.size() >= 5000 && f.cloud.size() <= 60000;
      // Extent of a few metres, inside the 3DMatch fusion volume, in front of the camera.
      const Eigen::Vector3f e = computeBounds(f.cloud.points).extent();
      QVERIFY2(e.maxCoeff() > 1.0f && e.maxCoeff() < 4.0f,
               qPrintable(QString::number(e.maxCoeff())));
      for (const auto& p : f.cloud.points) QVERIFY(config_.fusionVolume.exteriorDistance(p) < 0.1f);
      // Voxelised at 2.5 cm: neighbours about one voxel apart.
      const KdTree tree(f.cloud.points);
      std::vector<double> spacing;
      for (std::size_t i = 0; i < f.cloud.size(); i += 50) {
        std::vector<int> idx;
        std::vector<float> d2;
        tree.knn(f.cloud.points[i], 2, idx, d2);
        spacing.push_back(std::sqrt(static_cast<double>(d2[1])));
      }
      const double s = median(spacing);
      QVERIFY2(s > 0.012 && s < 0.03, qPrintable(QString::number(s)));
    }
  }
  std::sort(counts.begin(), counts.end());
  qInfo("fragment points: min %.0f median %.0f max %.0f", counts.front(), counts[counts.size() / 2],
        counts.back());
  QVERIFY(counts[counts.size() / 2] >= 8000 && counts[counts.size() / 2] <= 40000);
  QVERIFY(inRange >= static_cast<int>(0.9 * static_cast<double>(counts.size())));
}

void TestScanSim::datasetFilesRoundTrip() {
  QTemporaryDir tmp;
  QVERIFY(tmp.isValid());
  const std::filesystem::path dir = tmp.path().toStdString();
  writeSimDataset(dir, {scenes_[0], scenes_[1]}, 5);
  QVERIFY(std::filesystem::exists(dir / "scene_0005" / "fragment_000.ply"));
  QVERIFY(std::filesystem::exists(dir / "scene_0006" / "fragment_009.ply"));
  const auto entries = io::readPairsFile(dir / "pairs.txt");
  QCOMPARE(entries.size(), scenes_[0].pairs.size() + scenes_[1].pairs.size());
  const SimPair& p = scenes_[0].pairs.front();
  const io::PairEntry& e = entries.front();
  QVERIFY(e.labels == std::vector<std::string>{"sim"});
  QVERIFY(std::abs(e.overlap - p.overlap) < 1e-12);
  PARE_EXPECT_POSE_NEAR(p.T_target_source, e.T_target_source, 1e-5, 1e-9);
  const PointCloud src = io::readCloud(e.source);
  QVERIFY(sameCloud(src, scenes_[0].fragments[static_cast<std::size_t>(p.source)].cloud));
  // Paths are written relative to the pairs file.
  std::ifstream in(dir / "pairs.txt");
  std::string line;
  while (std::getline(in, line) && (line.empty() || line[0] == '#')) {
  }
  QVERIFY2(line.rfind("scene_0005/fragment_", 0) == 0, line.c_str());
}

void TestScanSim::rejectsBadSettings() {
  ScanSimConfig cfg = smallConfig();
  cfg.numFragments = 0;
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)simulateScene(cfg, 1));
  cfg = smallConfig();
  cfg.voxelSize = 0.0f;
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)simulateScene(cfg, 1));
  PointCloud tiny;
  tiny.points.assign(10, Eigen::Vector3f::Zero());
  QVERIFY_THROWS_EXCEPTION(InvalidInput,
                           (void)makeSelfSupervisedPairs(tiny, 1, SelfSupervisedConfig{}, 1));
  // Cancelling stops promptly and says so.
  int calls = 0;
  const SimScene s =
      simulateScene(smallConfig(), 1, [&calls](float, const std::string&) { return ++calls < 2; });
  QVERIFY(s.cancelled);
  QVERIFY(s.fragments.size() < 3);
}

void TestScanSim::selfSupervisedPairsFromRealScan() {
  PARE_REQUIRE_SHARED("3dmatch-redkitchen-raw/cloud_bin_0.ply");
  const PointCloud scan =
      io::readCloud(test::sharedDir() / "3dmatch-redkitchen-raw/cloud_bin_0.ply");
  const SelfSupervisedConfig cfg;
  const auto pairs = makeSelfSupervisedPairs(scan, 8, cfg, 11);
  QCOMPARE(pairs.size(), std::size_t(8));
  const auto again = makeSelfSupervisedPairs(scan, 2, cfg, 11);
  QVERIFY(sameCloud(again[0].source, pairs[0].source) &&
          sameCloud(again[1].target, pairs[1].target));
  int low = 0;
  for (const auto& p : pairs) {
    QVERIFY(p.overlap >= cfg.minOverlap && p.overlap <= cfg.maxOverlap);
    low += p.overlap < 0.3;
    const KdTree tgt(p.target.points);
    checkGroundTruth(p.source, tgt, p.T_target_source, cfg.overlapRadius);
    if (QTest::currentTestFailed()) return;
    QVERIFY(std::abs(overlapRatio(p.source.points, p.target.points, p.T_target_source,
                                  cfg.overlapRadius) -
                     p.overlap) < 1e-12);
  }
  qInfo("self-supervised: %d of %zu pairs below 0.3 overlap", low, pairs.size());
}

QTEST_APPLESS_MAIN(TestScanSim)
#include "tst_scan_sim.moc"
