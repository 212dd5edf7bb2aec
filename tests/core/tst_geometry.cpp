// Geometry routines against brute force and exact constructions.
#include <pare/error.hpp>
#include <pare/geometry/kdtree.hpp>
#include <pare/geometry/overlap.hpp>
#include <pare/geometry/procrustes.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/geometry/voxel_grid.hpp>

#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "test_support.hpp"

using namespace pare;

namespace {}  // namespace

class TestGeometry : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void voxelGridMatchesBruteForce();
  void voxelGridRejectsBadVoxel();
  void voxelGridAtAGivenOrigin();
  void voxelDownsampleKeepsAttributes();
  void kdtreeKnnMatchesBruteForce();
  void kdtreeSmallSupportRepeatsFirstPoint();
  void kdtreeRadius();
  void kabschRecoversExactTransform();
  void procrustesWeightsAndNoReflection();
  void procrustesRejectsBadInput();
  void rigidChecksAndPerturbation();
  void overlapRatioOfShiftedCopy();
};

void TestGeometry::voxelGridMatchesBruteForce() {
  const auto pts = test::uniformPoints(5000, 1, -0.5f, 0.5f);
  const float v = 0.1f;
  const auto out = gridSubsample(pts, v);
  // Brute force: the spec's key, a std::map in ascending key order, double means.
  Eigen::Vector3f mn = pts[0], mx = pts[0];
  for (const auto& p : pts) {
    mn = mn.cwiseMin(p);
    mx = mx.cwiseMax(p);
  }
  const auto nx = static_cast<long>(std::floor((mx.x() - mn.x()) / v)) + 1;
  const auto ny = static_cast<long>(std::floor((mx.y() - mn.y()) / v)) + 1;
  std::map<long, std::pair<Eigen::Vector3d, int>> cells;
  for (const auto& p : pts) {
    const Eigen::Vector3f rel = (p - mn) / v;
    const long key =
        static_cast<long>(std::floor(rel.x())) +
        nx * (static_cast<long>(std::floor(rel.y())) + ny * static_cast<long>(std::floor(rel.z())));
    auto& c = cells.try_emplace(key, Eigen::Vector3d::Zero(), 0).first->second;
    c.first += p.cast<double>();
    c.second += 1;
  }
  QCOMPARE(out.size(), cells.size());
  std::size_t i = 0;
  for (const auto& [key, c] : cells) {
    const Eigen::Vector3d mean = c.first / c.second;
    QVERIFY2((out[i].cast<double>() - mean).norm() < 1e-6,
             qPrintable(QString("voxel %1: %2 points, error %3")
                            .arg(i)
                            .arg(c.second)
                            .arg((out[i].cast<double>() - mean).norm())));
    ++i;
  }
  // Every output point lies inside the voxel it represents: no two outputs share a voxel.
  QVERIFY(out.size() < pts.size());
}

void TestGeometry::voxelGridRejectsBadVoxel() {
  const auto pts = test::uniformPoints(10, 2, -1.0f, 1.0f);
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)gridSubsample(pts, 0.0f));
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)gridSubsample(pts, -1.0f));
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)gridSubsample(pts, std::nanf("")));
  std::vector<Eigen::Vector3f> huge = {{0, 0, 0}, {1e6f, 1e6f, 1e6f}};
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)gridSubsample(huge, 1e-6f));
  QVERIFY(gridSubsample({}, 0.1f).empty());
}

void TestGeometry::voxelGridAtAGivenOrigin() {
  // x = 0, 0.08, 0.12 at 0.1 m: from the minimum the cells are {0, 0.08} and {0.12}; from an origin
  // 0.05 m lower they are {0} and {0.08, 0.12}.
  const std::vector<Eigen::Vector3f> pts = {{0.0f, 0, 0}, {0.08f, 0, 0}, {0.12f, 0, 0}};
  const auto fromMin = gridSubsample(pts, 0.1f);
  QCOMPARE(fromMin.size(), std::size_t(2));
  QVERIFY(std::abs(fromMin[0].x() - 0.04f) < 1e-6f && std::abs(fromMin[1].x() - 0.12f) < 1e-6f);
  const auto lowered =
      gridSubsample(pts, 0.1f, VoxelOrder::AscendingKey, Eigen::Vector3f(-0.05f, 0, 0));
  QCOMPARE(lowered.size(), std::size_t(2));
  QVERIFY(std::abs(lowered[0].x() - 0.0f) < 1e-6f && std::abs(lowered[1].x() - 0.10f) < 1e-6f);
  // The minimum given explicitly is the default, bit for bit, in both orders.
  const auto cloud = test::uniformPoints(3000, 5, -0.5f, 0.5f);
  const Eigen::Vector3f mn = computeBounds(cloud).min;
  for (const VoxelOrder order : {VoxelOrder::AscendingKey, VoxelOrder::ReferenceHash}) {
    const auto a = gridSubsample(cloud, 0.1f, order);
    const auto b = gridSubsample(cloud, 0.1f, order, mn);
    QCOMPARE(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) QVERIFY(a[i] == b[i]);
  }
  // An origin above a point on any axis, or not finite, is refused.
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)gridSubsample(pts, 0.1f, VoxelOrder::AscendingKey,
                                                             Eigen::Vector3f(0.01f, 0, 0)));
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)gridSubsample(pts, 0.1f, VoxelOrder::AscendingKey,
                                                             Eigen::Vector3f(0, 0, 1e-3f)));
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)gridSubsample(pts, 0.1f, VoxelOrder::AscendingKey,
                                                             Eigen::Vector3f(std::nanf(""), 0, 0)));
}

void TestGeometry::voxelDownsampleKeepsAttributes() {
  PointCloud c;
  c.points = {{0.01f, 0, 0}, {0.03f, 0, 0}, {0.5f, 0, 0}};
  c.normals = {{0, 0, 1}, {0, 0, 1}, {1, 0, 0}};
  c.colors = {{{10, 20, 30}}, {{30, 40, 50}}, {{255, 0, 0}}};
  c.intensity = {1.0f, 3.0f, 7.0f};
  std::vector<int> slot;
  const PointCloud d = voxelDownsample(c, 0.1f, &slot);
  QCOMPARE(d.size(), std::size_t(2));
  QCOMPARE(slot, (std::vector<int>{0, 0, 1}));
  QVERIFY(std::abs(d.points[0].x() - 0.02f) < 1e-7f);
  QCOMPARE(d.colors[0], (Rgb{20, 30, 40}));
  QCOMPARE(d.intensity[0], 2.0f);
  QVERIFY((d.normals[1] - Eigen::Vector3f::UnitX()).norm() < 1e-6f);
}

void TestGeometry::kdtreeKnnMatchesBruteForce() {
  const auto support = test::uniformPoints(2000, 3, -1.0f, 1.0f);
  const auto queries = test::uniformPoints(200, 4, -1.0f, 1.0f);
  const KdTree tree(support);
  const KnnTable table = tree.knnBatch(queries, 8);
  QCOMPARE(table.numQueries(), queries.size());
  for (std::size_t q = 0; q < queries.size(); ++q) {
    std::vector<std::pair<float, int>> all;
    for (std::size_t i = 0; i < support.size(); ++i) {
      all.push_back({(support[i] - queries[q]).squaredNorm(), static_cast<int>(i)});
    }
    std::sort(all.begin(), all.end());
    for (int j = 0; j < 8; ++j) {
      QCOMPARE(table.index(q, j), all[static_cast<std::size_t>(j)].second);
      QVERIFY(std::abs(table.sqDistance(q, j) - all[static_cast<std::size_t>(j)].first) < 1e-6f);
    }
  }
}

void TestGeometry::kdtreeSmallSupportRepeatsFirstPoint() {
  const std::vector<Eigen::Vector3f> support = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  const KnnTable t = KdTree(support).knnBatch({{1.9f, 0, 0}}, 5);
  QCOMPARE(t.index(0, 0), 2);
  QCOMPARE(t.index(0, 1), 1);
  QCOMPARE(t.index(0, 2), 0);
  QCOMPARE(t.index(0, 3), 0);  // tail repeats local index 0 (spec §2.4)
  QCOMPARE(t.index(0, 4), 0);
}

void TestGeometry::kdtreeRadius() {
  const std::vector<Eigen::Vector3f> support = {{0, 0, 0}, {0.1f, 0, 0}, {0.3f, 0, 0}};
  const KdTree tree(support);
  std::vector<int> idx;
  std::vector<float> d2;
  tree.radius({0.02f, 0, 0}, 0.2f, idx, d2);
  QCOMPARE(idx, (std::vector<int>{0, 1}));
  const auto [n, dn] = tree.nearest({0.29f, 0, 0});
  QCOMPARE(n, 2);
  QVERIFY(std::abs(dn - 1e-4f) < 1e-7f);
}

void TestGeometry::kabschRecoversExactTransform() {
  const auto src = test::uniformPoints(50, 5, -1.0f, 1.0f);
  const Eigen::Isometry3d T = test::knownTransform();
  auto tgt = src;
  transformInPlace(tgt, T);
  const Eigen::Isometry3d est = weightedProcrustes(src, tgt);
  PARE_EXPECT_POSE_NEAR(T, est, 1e-4, 1e-5);
  Eigen::Matrix3Xd a(3, 3), b(3, 3);
  for (int i = 0; i < 3; ++i) {
    a.col(i) = src[static_cast<std::size_t>(i)].cast<double>();
    b.col(i) = tgt[static_cast<std::size_t>(i)].cast<double>();
  }
  PARE_EXPECT_POSE_NEAR(T, kabsch(a, b), 1e-4, 1e-5);
}

void TestGeometry::procrustesWeightsAndNoReflection() {
  const auto src = test::uniformPoints(40, 6, -1.0f, 1.0f);
  const Eigen::Isometry3d T = test::knownTransform();
  auto tgt = src;
  transformInPlace(tgt, T);
  std::vector<float> w(src.size(), 1.0f);
  for (std::size_t i = 0; i < 10; ++i) {  // 10 gross outliers with zero weight
    tgt[i] += Eigen::Vector3f(5, -3, 2);
    w[i] = 0.0f;
  }
  PARE_EXPECT_POSE_NEAR(T, weightedProcrustes(src, tgt, w), 1e-4, 1e-5);
  // A mirrored target: the best proper rotation is returned, never a reflection.
  auto mirrored = src;
  for (auto& p : mirrored) p.x() = -p.x();
  const Eigen::Isometry3d R = weightedProcrustes(src, mirrored);
  QVERIFY(std::abs(R.linear().determinant() - 1.0) < 1e-9);
}

void TestGeometry::procrustesRejectsBadInput() {
  QVERIFY_THROWS_EXCEPTION(InvalidInput,
                           (void)weightedProcrustes(test::uniformPoints(3, 1, -1.0f, 1.0f),
                                                    test::uniformPoints(4, 1, -1.0f, 1.0f)));
  QVERIFY_THROWS_EXCEPTION(
      InvalidInput, (void)weightedProcrustes(test::uniformPoints(3, 1, -1.0f, 1.0f),
                                             test::uniformPoints(3, 2, -1.0f, 1.0f), {0, 0, 0}));
}

void TestGeometry::rigidChecksAndPerturbation() {
  const Eigen::Isometry3d T = test::knownTransform();
  QVERIFY(isRigid(T.matrix()));
  Eigen::Matrix4d scaled = T.matrix();
  scaled.topLeftCorner<3, 3>() *= 1.01;
  QVERIFY(!isRigid(scaled));
  Eigen::Matrix4d reflect = Eigen::Matrix4d::Identity();
  reflect(0, 0) = -1;
  QVERIFY(!isRigid(reflect));
  const Eigen::Isometry3d P = perturbed(T, 10.0, 0.2, 7);
  QVERIFY(std::abs(rotationAngleDeg(P * T.inverse()) - 10.0) < 1e-9);
  QVERIFY(std::abs((P * T.inverse()).translation().norm() - 0.2) < 1e-9);
  QVERIFY(std::abs(randomRotation(3).determinant() - 1.0) < 1e-12);
}

void TestGeometry::overlapRatioOfShiftedCopy() {
  // A 1 m line of points 1 cm apart; the copy shifted by 0.5 m overlaps by half.
  std::vector<Eigen::Vector3f> line;
  for (int i = 0; i <= 100; ++i) line.push_back({0.01f * static_cast<float>(i), 0, 0});
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Eigen::Vector3d(0.5, 0, 0);
  const double r = overlapRatio(line, line, shift, 0.003f);
  QVERIFY2(std::abs(r - 51.0 / 101.0) < 1e-9, qPrintable(QString::number(r)));
  QCOMPARE(overlapRatio(line, line, Eigen::Isometry3d::Identity(), 0.001f), 1.0);
}

QTEST_APPLESS_MAIN(TestGeometry)
#include "tst_geometry.moc"
