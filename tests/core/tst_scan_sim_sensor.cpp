// ScanSim's parts: the ray caster against analytic solids, the Kinect-like sensor model, range
// and grazing dropout, the same seed giving the same scene, odometry drift, bad settings, and
// self-supervised pairs from a real 3DMatch fragment.

#include "scan_sim_helpers.hpp"

using namespace scan_sim_test;

class TestScanSimSensor : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void rayCasterHitsAnalyticSolids();
  void sensorNoiseFollowsTheKinectModel();
  void sensorRangeAndGrazingDropout();
  void sameSeedGivesIdenticalScenes();
  void odometryDriftBlursFragmentsNotPoses();
  void rejectsBadSettings();
  void selfSupervisedPairsFromRealScan();
};

void TestScanSimSensor::rayCasterHitsAnalyticSolids() {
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

void TestScanSimSensor::sensorNoiseFollowsTheKinectModel() {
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

void TestScanSimSensor::sensorRangeAndGrazingDropout() {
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

void TestScanSimSensor::sameSeedGivesIdenticalScenes() {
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
void TestScanSimSensor::odometryDriftBlursFragmentsNotPoses() {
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

void TestScanSimSensor::rejectsBadSettings() {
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

void TestScanSimSensor::selfSupervisedPairsFromRealScan() {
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

QTEST_APPLESS_MAIN(TestScanSimSensor)
#include "tst_scan_sim_sensor.moc"
