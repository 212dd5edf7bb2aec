// PARE-Net preprocessing (spec §2) against the parity fixtures: the pyramid must reproduce the
// reference points exactly (same voxel order); k-NN tables must hold the same neighbours except
// where distances tie (the reference heap orders ties its own way, fixtures README §5.2); with
// KnnOrder::ReferenceHeap they must be bit-identical.
#include <pare/geometry/voxel_grid.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/learned/parenet.hpp>
#include <pare/learned/parenet_config.hpp>

#include "parity_support.hpp"
#include "preprocessing.hpp"

using namespace pare;

namespace {

std::vector<Eigen::Vector3f> toVec(const torch::Tensor& t) {
  std::vector<Eigen::Vector3f> v(static_cast<std::size_t>(t.size(0)));
  const auto a = t.accessor<float, 2>();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto r = static_cast<int64_t>(i);
    v[i] = {a[r][0], a[r][1], a[r][2]};
  }
  return v;
}

/// Rows of @p ours and @p theirs (same shape) that differ as sets, not explained by ties: a
/// neighbour in one list but not the other must lie at the same distance as the k-th neighbour.
int unexplainedDifferences(const torch::Tensor& ours, const torch::Tensor& theirs,
                           const torch::Tensor& queries, const torch::Tensor& support,
                           int* orderDiffs) {
  int bad = 0;
  *orderDiffs = 0;
  const auto q = queries.accessor<float, 2>();
  const auto s = support.accessor<float, 2>();
  const auto d2 = [&](int64_t qi, int64_t si) {
    float dx = q[qi][0] - s[si][0], dy = q[qi][1] - s[si][1], dz = q[qi][2] - s[si][2];
    return dx * dx + dy * dy + dz * dz;
  };
  for (int64_t r = 0; r < ours.size(0); ++r) {
    const auto a = ours[r], b = theirs[r];
    if (torch::equal(a, b)) continue;
    ++*orderDiffs;
    const float kth = d2(r, b[b.size(0) - 1].item<int64_t>());
    const auto sa = std::get<0>(a.sort()), sb = std::get<0>(b.sort());
    if (torch::equal(sa, sb)) continue;  // same set, tie order only
    for (int64_t j = 0; j < a.size(0); ++j) {
      const int64_t idx = a[j].item<int64_t>();
      if (!(b == idx).any().item<bool>() &&
          std::abs(d2(r, idx) - kth) > 1e-6f * std::max(1.0f, kth))
        ++bad;
    }
  }
  return bad;
}

/// Our pyramid from the fixture's raw (level-0) points of @p config.
learned::PyramidTensors pyramidFromFixturePoints(const std::string& config,
                                                 learned::KnnOrder order) {
  const std::string dir = config + "/inputs/";
  const torch::Tensor l0 = test::fixture(dir + "points_l0.npy");
  const int64_t nRef = test::fixture(dir + "lengths_l0.npy")[0].item<int64_t>();
  return learned::buildPyramid(toVec(l0.narrow(0, 0, nRef)),
                               toVec(l0.narrow(0, nRef, l0.size(0) - nRef)),
                               parenetConfigByName(config), order);
}

}  // namespace

class TestPreprocessing : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void pyramidMatchesReference_data();
  void pyramidMatchesReference();
  void tablesMatchReferenceUpToTies_data();
  void tablesMatchReferenceUpToTies();
  void referenceHeapTablesAreIdentical_data();
  void referenceHeapTablesAreIdentical();
  void referenceHeapSmallSupport();
  void runEstimateMatchesThePyramid();
  void sharedOriginNestsTheGrids();
};

void TestPreprocessing::pyramidMatchesReference_data() {
  QTest::addColumn<QString>("config");
  QTest::newRow("3dmatch") << "3dmatch";
  QTest::newRow("kitti") << "kitti";
}

void TestPreprocessing::pyramidMatchesReference() {
  QFETCH(QString, config);
  const std::string dir = config.toStdString() + "/inputs/";
  PARE_REQUIRE_FIXTURES(dir);
  const ParenetConfig c = parenetConfigByName(config.toStdString());
  const torch::Tensor l0 = test::fixture(dir + "points_l0.npy");
  const torch::Tensor len0 = test::fixture(dir + "lengths_l0.npy");
  const int64_t nRef = len0[0].item<int64_t>();
  const auto ref = learned::buildLevels(toVec(l0.narrow(0, 0, nRef)), c);
  const auto src = learned::buildLevels(toVec(l0.narrow(0, nRef, l0.size(0) - nRef)), c);
  for (int l = 1; l < 4; ++l) {
    const torch::Tensor expected = test::fixture(dir + "points_l" + std::to_string(l) + ".npy");
    const torch::Tensor lengths = test::fixture(dir + "lengths_l" + std::to_string(l) + ".npy");
    QCOMPARE(static_cast<int64_t>(ref[static_cast<std::size_t>(l)].size()),
             lengths[0].item<int64_t>());
    QCOMPARE(static_cast<int64_t>(src[static_cast<std::size_t>(l)].size()),
             lengths[1].item<int64_t>());
    std::vector<Eigen::Vector3f> both = ref[static_cast<std::size_t>(l)];
    both.insert(both.end(), src[static_cast<std::size_t>(l)].begin(),
                src[static_cast<std::size_t>(l)].end());
    const torch::Tensor ours =
        torch::from_blob(both.data(), {static_cast<int64_t>(both.size()), 3}, torch::kFloat32)
            .clone();
    // Bit-exact: same voxel order, same float32 sums, same reciprocal scaling.
    PARE_EXPECT_TENSOR_NEAR(ours, expected, 0.0);
  }
}

void TestPreprocessing::tablesMatchReferenceUpToTies_data() {
  QTest::addColumn<QString>("config");
  QTest::newRow("3dmatch") << "3dmatch";
  QTest::newRow("kitti") << "kitti";
}

void TestPreprocessing::tablesMatchReferenceUpToTies() {
  QFETCH(QString, config);
  const std::string dir = config.toStdString() + "/inputs/";
  PARE_REQUIRE_FIXTURES(dir);
  const learned::PyramidTensors p =
      pyramidFromFixturePoints(config.toStdString(), learned::KnnOrder::Fast);
  struct Table {
    const char* file;
    torch::Tensor ours;
    int queryLevel, supportLevel;
  };
  const std::vector<Table> tables = {
      {"neighbors_l1", p.neighbors[0], 1, 1},     {"neighbors_l2", p.neighbors[1], 2, 2},
      {"neighbors_l3", p.neighbors[2], 3, 3},     {"subsampling_l0", p.subsampling[0], 1, 0},
      {"subsampling_l1", p.subsampling[1], 2, 1}, {"subsampling_l2", p.subsampling[2], 3, 2},
      {"upsampling_l0", p.upsampling[0], 1, 2},   {"upsampling_l1", p.upsampling[1], 2, 3}};
  for (const auto& t : tables) {
    const torch::Tensor expected = test::fixture(dir + t.file + ".npy");
    QCOMPARE(t.ours.sizes(), expected.sizes());
    int orderDiffs = 0;
    const int bad =
        unexplainedDifferences(t.ours, expected, p.points[static_cast<std::size_t>(t.queryLevel)],
                               p.points[static_cast<std::size_t>(t.supportLevel)], &orderDiffs);
    qInfo("%s %s: %d of %lld rows ordered differently (ties), %d unexplained entries",
          qPrintable(config), t.file, orderDiffs, static_cast<long long>(expected.size(0)), bad);
    QVERIFY2(bad == 0, t.file);
  }
}

void TestPreprocessing::referenceHeapTablesAreIdentical_data() {
  tablesMatchReferenceUpToTies_data();
}

void TestPreprocessing::referenceHeapTablesAreIdentical() {
  QFETCH(QString, config);
  const std::string dir = config.toStdString() + "/inputs/";
  PARE_REQUIRE_FIXTURES(dir);
  const learned::PyramidTensors p =
      pyramidFromFixturePoints(config.toStdString(), learned::KnnOrder::ReferenceHeap);
  const std::vector<std::pair<const char*, torch::Tensor>> tables = {
      {"neighbors_l1", p.neighbors[0]},     {"neighbors_l2", p.neighbors[1]},
      {"neighbors_l3", p.neighbors[2]},     {"subsampling_l0", p.subsampling[0]},
      {"subsampling_l1", p.subsampling[1]}, {"subsampling_l2", p.subsampling[2]},
      {"upsampling_l0", p.upsampling[0]},   {"upsampling_l1", p.upsampling[1]}};
  for (const auto& [file, ours] : tables) {
    const torch::Tensor expected = test::fixture(dir + file + ".npy").to(torch::kLong);
    QCOMPARE(ours.sizes(), expected.sizes());
    const int64_t rows = (ours != expected).any(1).sum().item<int64_t>();
    QVERIFY2(rows == 0, qPrintable(QString("%1: %2 rows differ").arg(file).arg(rows)));
  }
}

void TestPreprocessing::referenceHeapSmallSupport() {
  // Fewer support points than k: the reference keeps its initial (1e10, index 0) slots at the
  // tail. Two queries, three support points, k = 5; ties at distance 1 keep the heap's order.
  const std::vector<Eigen::Vector3f> support = {{1, 0, 0}, {-1, 0, 0}, {0, 3, 0}};
  const std::vector<Eigen::Vector3f> queries = {{0, 0, 0}, {0, 3, 0}};
  const auto t = learned::referenceHeapKnn(queries, support, 5);
  QCOMPARE(t.size(), std::size_t(10));
  QCOMPARE(std::vector<int64_t>(t.begin() + 2, t.begin() + 5), (std::vector<int64_t>{2, 0, 0}));
  QVERIFY((t[0] == 0 && t[1] == 1) || (t[0] == 1 && t[1] == 0));
  QCOMPARE(t[5], int64_t(2));  // the query itself first
  QCOMPARE(std::vector<int64_t>(t.begin() + 8, t.end()), (std::vector<int64_t>{0, 0}));
}

void TestPreprocessing::runEstimateMatchesThePyramid() {
  // The bundled demo pair: the estimate's superpoint counts (one voxel grid at v0 r^3) against
  // the engine's pyramid (grid of grid of grid), and the memory fit at its calibration point
  // (pare bench measured 373 MB peak on this pair).
  const auto dir = test::resourcesDir() / "sample";
  const PointCloud src = io::readCloud((dir / "src.npy").string());
  const PointCloud ref = io::readCloud((dir / "ref.npy").string());
  const ParenetConfig c = parenetConfigByName("3dmatch");
  const ParenetRunEstimate e = estimateParenetRun(c, src, ref);
  const auto levelsOf = [&](const PointCloud& cloud) {
    return learned::buildLevels(voxelDownsample(cloud, static_cast<float>(c.initVoxelSize)).points,
                                c);
  };
  const auto s = levelsOf(src);
  const auto r = levelsOf(ref);
  QCOMPARE(e.source.inputPoints, s[0].size());
  QCOMPARE(e.target.inputPoints, r[0].size());
  const auto near = [](std::size_t estimate, std::size_t actual) {
    return std::abs(static_cast<double>(estimate) - static_cast<double>(actual)) <=
           0.05 * static_cast<double>(actual);
  };
  QVERIFY2(near(e.source.superpoints, s[3].size()) && near(e.target.superpoints, r[3].size()),
           qPrintable(QStringLiteral("estimate %1/%2, pyramid %3/%4")
                          .arg(e.source.superpoints)
                          .arg(e.target.superpoints)
                          .arg(s[3].size())
                          .arg(r[3].size())));
  const double mib = e.peakMemoryBytes / (1024.0 * 1024.0);
  QVERIFY2(mib > 340.0 && mib < 420.0, qPrintable(QString::number(mib)));
  const double fixed = estimateParenetRun(c, PointCloud{}, PointCloud{}).peakMemoryBytes;
  QVERIFY(e.peakMemoryBytes > fixed);
}

void TestPreprocessing::sharedOriginNestsTheGrids() {
  // The reference starts each level's grid at the minimum of the level below; centroids move
  // inward, so its grids do not nest and the cascade keeps fewer superpoints than one grid at the
  // coarsest voxel. With one origin for every level (the engine's other grid placements) the
  // grids nest: each level then equals a single grid of the input at that level's voxel.
  const auto dir = test::resourcesDir() / "sample";
  const PointCloud src = io::readCloud((dir / "src.npy").string());
  const ParenetConfig c = parenetConfigByName("3dmatch-5cm");
  const auto l0 = voxelDownsample(src, static_cast<float>(c.initVoxelSize)).points;
  const Eigen::Vector3f origin = computeBounds(l0).min - Eigen::Vector3f::Constant(0.13f);
  const auto nested = learned::buildLevels(l0, c, origin);
  const auto reference = learned::buildLevels(l0, c);
  for (int l = 1; l < 4; ++l) {
    const auto v = static_cast<float>(c.levelVoxel(l));
    const std::size_t single = gridSubsample(l0, v, VoxelOrder::AscendingKey, origin).size();
    QVERIFY2(nested[static_cast<std::size_t>(l)].size() == single,
             qPrintable(QStringLiteral("level %1: nested cascade %2, single grid %3")
                            .arg(l)
                            .arg(nested[static_cast<std::size_t>(l)].size())
                            .arg(single)));
  }
  const std::size_t singleAtMin = gridSubsample(l0, static_cast<float>(c.levelVoxel(3))).size();
  QVERIFY2(reference[3].size() < singleAtMin,
           qPrintable(QStringLiteral("reference cascade %1 superpoints, one grid %2")
                          .arg(reference[3].size())
                          .arg(singleAtMin)));
}

QTEST_APPLESS_MAIN(TestPreprocessing)
#include "tst_preprocessing.moc"
