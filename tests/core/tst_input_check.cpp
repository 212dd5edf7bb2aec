// The units / voxel-fit check of loaded clouds (input_check.hpp): stats on hand-made grids,
// pyramid counts against hand counts, and each warning firing only where it should.
#include <pare/registration/input_check.hpp>

#include <QTest>

#include <algorithm>
#include <string>

using namespace pare;

namespace {

/// Points on a regular nx × ny × nz grid with spacing @p step, scaled by @p scale.
PointCloud grid(int nx, int ny, int nz, float step, float scale = 1.0f) {
  PointCloud c;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        c.points.emplace_back(scale * step * i, scale * step * j, scale * step * k);
  return c;
}

/// A room-like shell: floor and two walls, 4 x 3 x 2.5 m, 2 cm spacing.
PointCloud room(float scale = 1.0f) {
  PointCloud c;
  const float s = 0.02f;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 150; ++j) c.points.emplace_back(scale * s * i, scale * s * j, 0.0f);
  for (int i = 0; i <= 200; ++i)
    for (int k = 1; k <= 125; ++k) c.points.emplace_back(scale * s * i, 0.0f, scale * s * k);
  for (int j = 1; j <= 150; ++j)
    for (int k = 1; k <= 125; ++k) c.points.emplace_back(0.0f, scale * s * j, scale * s * k);
  return c;
}

bool anyContains(const std::vector<std::string>& warnings, const char* text) {
  return std::any_of(warnings.begin(), warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

QString joined(const std::vector<std::string>& warnings) {
  QString s;
  for (const auto& w : warnings) s += QString::fromStdString(w) + QLatin1Char('\n');
  return s;
}

}  // namespace

class TestInputCheck : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void statsOfAGrid() {
    const PointCloud c = grid(10, 20, 5, 0.03f);
    const CloudStats s = cloudStats(c);
    QCOMPARE(s.points, std::size_t{1000});
    QVERIFY(std::abs(s.extent.x() - 0.27) < 1e-6);
    QVERIFY(std::abs(s.extent.y() - 0.57) < 1e-6);
    QVERIFY(std::abs(s.extent.z() - 0.12) < 1e-6);
    QVERIFY(std::abs(s.medianSpacing - 0.03) < 1e-6);  // every nearest neighbour is one step
    // Sampled spacing (fewer samples than points) is the same on a regular grid.
    QVERIFY(std::abs(cloudStats(c, 50, 3).medianSpacing - 0.03) < 1e-6);
  }

  void emptyAndSinglePointClouds() {
    const CloudStats empty = cloudStats(PointCloud{});
    QCOMPARE(empty.points, std::size_t{0});
    QCOMPARE(empty.medianSpacing, 0.0);
    QVERIFY(anyContains(inputWarnings("source", empty, {}), "empty"));
    PointCloud one;
    one.points.emplace_back(1.0f, 2.0f, 3.0f);
    QCOMPARE(cloudStats(one).medianSpacing, 0.0);
    QCOMPARE(cloudStats(one).extent.norm(), 0.0);
  }

  void pyramidCountsAreOccupiedVoxels() {
    // 10 x 10 x 1 points 1 cm apart: a 2.5 cm voxel holds 3 x 3 (or fewer at the edge) points,
    // so 4 x 4 voxels; a 20 cm voxel holds them all.
    const PointCloud c = grid(10, 10, 1, 0.01f);
    const PyramidCounts p = pyramidCounts(c, 0.025, 2.0, 3);
    QCOMPARE(p.inputPoints, std::size_t{16});
    QCOMPARE(p.superpoints, std::size_t{1});
    QCOMPARE(occupiedVoxels(c, 0.005), std::size_t{100});
    QCOMPARE(occupiedVoxels(PointCloud{}, 0.1), std::size_t{0});
  }

  void aRoomInMetresHasNoWarnings() {
    const PointCloud c = room();
    const auto w = inputWarnings("source", cloudStats(c), pyramidCounts(c, 0.025, 2.0, 3));
    QVERIFY2(w.empty(), qPrintable(joined(w)));
  }

  void millimetresAndCentimetresAreRecognised() {
    const PointCloud mm = room(1000.0f);
    const auto w = inputWarnings("scan.ply", cloudStats(mm), pyramidCounts(mm, 0.025, 2.0, 3));
    QVERIFY2(anyContains(w, "scan.ply: extent 4000 m") && anyContains(w, "millimetres") &&
                 anyContains(w, "0.001"),
             qPrintable(joined(w)));
    QVERIFY(!anyContains(w, "centimetres"));
    const PointCloud cm = room(100.0f);
    const auto wc = inputWarnings("scan.ply", cloudStats(cm), pyramidCounts(cm, 0.025, 2.0, 3));
    QVERIFY2(anyContains(wc, "centimetres") && anyContains(wc, "0.01"), qPrintable(joined(wc)));
    QVERIFY(!anyContains(wc, "millimetres"));
  }

  void aLidarSweepIsNotMistakenForMillimetres() {
    // 300 m wide, 0.4 m spacing at range: plausible metres for an outdoor scan.
    const PointCloud c = grid(750, 750, 1, 0.4f);
    const auto w = inputWarnings("sweep", cloudStats(c, 500), PyramidCounts{});
    QVERIFY2(!anyContains(w, "millimetres") && !anyContains(w, "centimetres"),
             qPrintable(joined(w)));
  }

  void voxelFitWarnings() {
    // Too few superpoints: a 30 cm object at a 20 cm superpoint voxel.
    const PointCloud small = grid(30, 30, 1, 0.01f);
    const auto ws = inputWarnings("obj", cloudStats(small), pyramidCounts(small, 0.025, 2.0, 3));
    QVERIFY2(anyContains(ws, "only 4 superpoints"), qPrintable(joined(ws)));
    // Too many: a 14 x 14 m floor at 20 cm gives 70 x 70 = 4900 superpoints.
    const PointCloud big = grid(350, 350, 1, 0.04f);
    const auto wb = inputWarnings("floor", cloudStats(big, 500), pyramidCounts(big, 0.025, 2.0, 3));
    QVERIFY2(anyContains(wb, "superpoints at 0.20 m; coarse attention"), qPrintable(joined(wb)));
    // Spacing far coarser than the input voxel.
    const PointCloud sparse = grid(40, 40, 1, 0.2f);
    const auto wp =
        inputWarnings("sparse", cloudStats(sparse), pyramidCounts(sparse, 0.025, 2.0, 3));
    QVERIFY2(anyContains(wp, "much coarser than the 0.025 m input voxel"), qPrintable(joined(wp)));
  }

  void adaptedVoxelFollowsTheScale() {
    const std::size_t lo = 2000, hi = 60000;
    // Room scale: 5 cm keeps a few thousand points of the shell; unchanged.
    const PointCloud r = room();
    QCOMPARE(adaptedVoxelSize(r, r, 0.05, lo, hi), 0.05);
    // The same shell at 1/40 scale (10 cm wide): 5 cm keeps a handful; the voxel shrinks by
    // 1.25 steps until at least 2000 points remain, and not further.
    const PointCloud tiny = room(1.0f / 40.0f);
    const double v = adaptedVoxelSize(tiny, r, 0.05, lo, hi);
    QVERIFY2(v < 0.05 / 10, qPrintable(QString::number(v)));  // ~2.7 mm
    QVERIFY(occupiedVoxels(tiny, v) >= lo);
    QVERIFY(occupiedVoxels(tiny, v * 1.25) < lo);
    // 20x larger (an 80 m site at 40 cm spacing): 5 cm keeps every point (> 60000); coarser.
    const PointCloud big = room(20.0f);
    const double w = adaptedVoxelSize(big, big, 0.05, lo, 40000);
    QVERIFY2(w > 0.05 && occupiedVoxels(big, w) <= 40000, qPrintable(QString::number(w)));
    QVERIFY(occupiedVoxels(big, w / 1.25) > 40000);
    // Shrinking stops at the cloud's own resolution: 50 points never reach 2000.
    const PointCloud few = grid(5, 5, 2, 0.001f);
    const double f = adaptedVoxelSize(few, few, 0.05, lo, hi);
    QVERIFY(occupiedVoxels(few, f) >= 45);
    QVERIFY(f > 1e-5);
  }
};

QTEST_APPLESS_MAIN(TestInputCheck)
#include "tst_input_check.moc"
