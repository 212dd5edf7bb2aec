// ScanSim scenes: free-space trajectories, furniture that stands in the room, exact ground truth,
// overlap regimes, 3DMatch-like fragments and dataset files. The sensor, the ray caster,
// determinism, drift and self-supervised pairs: tst_scan_sim_sensor.

#include <QElapsedTimer>

#include "scan_sim_helpers.hpp"

using namespace scan_sim_test;

class TestScanSim : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void initTestCase();
  void trajectoryStaysInFreeSpace();
  void extraClutterKeepsRoomAndPath();
  void kitchenRunsStandInTheRoom();
  void officesStandInTheRoom();
  void softFurnishingsStandInTheRoom();
  void groundTruthAlignsPairs();
  void overlapCoversBothRegimes();
  void fragmentsLookLike3DMatch();
  void datasetFilesRoundTrip();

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

QTEST_APPLESS_MAIN(TestScanSim)
#include "tst_scan_sim.moc"
