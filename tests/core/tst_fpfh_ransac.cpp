// FPFH + RANSAC on real 3DMatch scans against their ground truth (style.md rule 14).
#include <pare/engines/fpfh_ransac.hpp>
#include <pare/error.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/io/transform_io.hpp>
#include <pare/registration/input_check.hpp>

#include <fstream>
#include <sstream>

#include "test_support.hpp"

using namespace pare;

namespace {

std::shared_ptr<const PointCloud> load(const std::filesystem::path& p) {
  return std::make_shared<PointCloud>(io::readCloud(p));
}

/// T_world_scan of a Stanford bunny scan, from the data set's poses_world_from_scan.txt.
Eigen::Isometry3d bunnyPose(const std::string& scan) {
  std::ifstream in(test::sharedDir() / "stanford-bunny/poses_world_from_scan.txt");
  std::string name;
  for (std::string line; std::getline(in, line);) {
    std::istringstream row(line);
    double v[16];
    if (!(row >> name) || name != scan) continue;
    for (double& x : v) row >> x;
    return io::transformFromRowMajor(v, scan);
  }
  throw InvalidInput("no pose for " + scan);
}

RegistrationInput demoPair() {
  const auto dir = test::sharedDir() / "3dmatch-demo-geotr";
  return {load(dir / "src.npy"), load(dir / "ref.npy"), Eigen::Isometry3d::Identity()};
}

}  // namespace

class TestFpfhRansac : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void demoPairMatchesGroundTruth();
  void deterministicForSeedAndThreads();
  void redkitchenPairs_data();
  void redkitchenPairs();
  void cancelAtFirstCallback();
  void rejectsBadInput();
  void adaptsVoxelToASmallObject();
};

void TestFpfhRansac::demoPairMatchesGroundTruth() {
  PARE_REQUIRE_SHARED("3dmatch-demo-geotr/src.npy");
  const auto gt = io::readTransform(test::sharedDir() / "3dmatch-demo-geotr/gt.npy");
  const FpfhRansacEngine engine;
  RegistrationInput input = demoPair();
  std::vector<RegistrationResult> partials;
  input.onPartialResult = [&](const RegistrationResult& p) { partials.push_back(p); };
  const RegistrationResult r = engine.run(input);
  QCOMPARE(r.status, RegistrationStatus::Ok);
  PARE_EXPECT_POSE_NEAR(gt, r.T_target_source, 3.0, 0.10);
  // One partial result, after matching: the putative matches, no transform, no hypotheses.
  QCOMPARE(partials.size(), std::size_t{1});
  QCOMPARE(partials[0].message, std::string("partial: matching"));
  QCOMPARE(partials[0].status, RegistrationStatus::TooFewMatches);
  QCOMPARE(partials[0].pointMatches.size(), r.pointMatches.size());
  QVERIFY(partials[0].hypotheses.empty());
  // The result records what the GUI shows: correspondences, scored hypotheses, the winner.
  QVERIFY(r.pointMatches.size() > 300);  // mutual matches: ~800 on this pair
  QVERIFY(r.numInliers >= 50);
  QVERIFY(!r.hypotheses.empty());
  QCOMPARE(r.winningHypothesis, 0);
  QVERIFY(r.numHypothesesScored >= r.hypotheses.size());
  for (std::size_t i = 1; i < r.hypotheses.size(); ++i) {
    QVERIFY(r.hypotheses[i - 1].numInliers >= r.hypotheses[i].numInliers);
  }
  for (const auto& h : r.hypotheses) {
    QCOMPARE(h.fromMatches.size(), std::size_t(3));
    for (int m : h.fromMatches)
      QVERIFY(m >= 0 && static_cast<std::size_t>(m) < r.pointMatches.size());
  }
  QVERIFY(r.timings.size() >= 5);
}

void TestFpfhRansac::deterministicForSeedAndThreads() {
  PARE_REQUIRE_SHARED("3dmatch-demo-geotr/src.npy");
  const auto input = demoPair();
  FpfhRansacConfig c;
  c.refineWithIcp = false;
  c.numThreads = 1;
  const RegistrationResult a = FpfhRansacEngine(c).run(input);
  c.numThreads = 2;
  const RegistrationResult b = FpfhRansacEngine(c).run(input);
  QVERIFY(a.T_target_source.matrix() == b.T_target_source.matrix());
  QCOMPARE(a.numInliers, b.numInliers);
  QCOMPARE(a.numHypothesesScored, b.numHypothesesScored);
  c.seed = 1234;
  const RegistrationResult other = FpfhRansacEngine(c).run(input);
  // Another seed samples differently (scored count differs) but still finds the pose.
  QVERIFY(other.numHypothesesScored != a.numHypothesesScored ||
          other.T_target_source.matrix() != a.T_target_source.matrix());
  PARE_EXPECT_POSE_NEAR(a.T_target_source, other.T_target_source, 3.0, 0.1);
}

void TestFpfhRansac::redkitchenPairs_data() {
  QTest::addColumn<int>("row");
  QTest::addColumn<double>("degTol");
  QTest::addColumn<double>("mTol");
  // The 3DMatch-regime pairs (overlap 40-79 %) and the 28 % 3DLoMatch pair 7->0.
  QTest::newRow("1->0 (79%)") << 0 << 3.0 << 0.10;
  QTest::newRow("4->0 (48%)") << 1 << 3.0 << 0.10;
  QTest::newRow("7->0 (28%)") << 2 << 5.0 << 0.15;
  QTest::newRow("4->1 (40%)") << 3 << 3.0 << 0.10;
  QTest::newRow("7->4 (41%)") << 5 << 3.0 << 0.10;
}

void TestFpfhRansac::redkitchenPairs() {
  PARE_REQUIRE_SHARED("3dmatch-redkitchen-raw/pairs.txt");
  QFETCH(int, row);
  QFETCH(double, degTol);
  QFETCH(double, mTol);
  const auto pairs = io::readPairsFile(test::sharedDir() / "3dmatch-redkitchen-raw/pairs.txt");
  const auto& p = pairs.at(static_cast<std::size_t>(row));
  const RegistrationResult r =
      FpfhRansacEngine().run({load(p.source), load(p.target), Eigen::Isometry3d::Identity()});
  QCOMPARE(r.status, RegistrationStatus::Ok);
  PARE_EXPECT_POSE_NEAR(p.T_target_source, r.T_target_source, degTol, mTol);
}

void TestFpfhRansac::cancelAtFirstCallback() {
  PARE_REQUIRE_SHARED("3dmatch-demo-geotr/src.npy");
  int calls = 0;
  const RegistrationResult r =
      FpfhRansacEngine().run(demoPair(), [&calls](float, const std::string&) {
        ++calls;
        return false;
      });
  QCOMPARE(r.status, RegistrationStatus::Cancelled);
  QCOMPARE(calls, 1);
}

void TestFpfhRansac::rejectsBadInput() {
  auto empty = std::make_shared<PointCloud>();
  auto two = std::make_shared<PointCloud>();
  two->points = {{0, 0, 0}, {1, 0, 0}};
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)FpfhRansacEngine().run({empty, two, {}}));
  auto nan = std::make_shared<PointCloud>();
  nan->points = {{0, 0, 0}, {1, 0, 0}, {0, std::nanf(""), 0}, {0, 0, 1}};
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)FpfhRansacEngine().run({nan, nan, {}}));
  FpfhRansacConfig bad;
  bad.voxelSize = -1;
  QVERIFY(!validate(bad).empty());
  QVERIFY(validate(FpfhRansacConfig{}).empty());
  QVERIFY_THROWS_EXCEPTION(InvalidInput, FpfhRansacEngine{bad});
}

QTEST_APPLESS_MAIN(TestFpfhRansac)
#include "tst_fpfh_ransac.moc"

void TestFpfhRansac::adaptsVoxelToASmallObject() {
  // A 15 cm object: at the 3DMatch default (5 cm) each scan keeps a few dozen points and RANSAC
  // fails; with adaptVoxel (the CLI's default) the engine shrinks the voxel and says so. On a
  // room-scale pair the voxel stays 5 cm (the redkitchen rows above run with adaptVoxel off).
  PARE_REQUIRE_SHARED("stanford-bunny/poses_world_from_scan.txt");
  const auto dir = test::sharedDir() / "stanford-bunny";
  const RegistrationInput in{load(dir / "bun045.ply"), load(dir / "bun000.ply"),
                             Eigen::Isometry3d::Identity()};
  const Eigen::Isometry3d gt = bunnyPose("bun000.ply").inverse() * bunnyPose("bun045.ply");
  FpfhRansacConfig c;
  const RegistrationResult fixed = FpfhRansacEngine(c).run(in);
  QVERIFY2(fixed.status != RegistrationStatus::Ok ||
               test::rotationErrorDeg(gt, fixed.T_target_source) > 5.0,
           "the fixed 5 cm voxel was expected to fail on a 15 cm object");
  c.adaptVoxel = true;
  const RegistrationResult r = FpfhRansacEngine(c).run(in);
  QCOMPARE(r.status, RegistrationStatus::Ok);
  PARE_EXPECT_POSE_NEAR(gt, r.T_target_source, 1.0, 0.003);
  QCOMPARE(int(r.notes.size()), 1);
  QVERIFY2(r.notes[0].find("instead of 0.05 m") != std::string::npos, r.notes[0].c_str());
  const auto kitchenFile = test::sharedDir() / "3dmatch-redkitchen-raw/cloud_bin_0.ply";
  if (std::filesystem::exists(kitchenFile)) {
    const auto kitchen = load(kitchenFile);
    QCOMPARE(adaptedVoxelSize(*kitchen, *kitchen, 0.05, c.adaptMinPoints, c.adaptMaxPoints), 0.05);
  }
}
