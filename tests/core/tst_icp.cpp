// ICP refinement from perturbed starts, both directions, every method; compared with PCL's own
// pcl::IterativeClosestPoint run directly on the same inputs.
#include <pare/engines/icp.hpp>
#include <pare/error.hpp>
#include <pare/geometry/kdtree.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/geometry/voxel_grid.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/io/transform_io.hpp>

#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include "test_support.hpp"

using namespace pare;

namespace {

struct Pair {
  std::shared_ptr<const PointCloud> source, target;
  Eigen::Isometry3d gt;
};

Pair redkitchen(bool reversed) {
  static const Pair forward = [] {  // read once for all test rows
    const auto pairs = io::readPairsFile(test::sharedDir() / "3dmatch-redkitchen-raw/pairs.txt");
    const auto& p = pairs.at(0);  // cloud_bin_1 -> cloud_bin_0, 79 % overlap
    return Pair{std::make_shared<PointCloud>(io::readCloud(p.source)),
                std::make_shared<PointCloud>(io::readCloud(p.target)), p.T_target_source};
  }();
  if (reversed) return {forward.target, forward.source, forward.gt.inverse()};
  return forward;
}

}  // namespace

class TestIcp : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void recoversFromPerturbedStart_data();
  void recoversFromPerturbedStart();
  void agreesWithPclReference();
  void farStartGivesTooFewMatches();
  void cancelStopsPromptly();
  void methodNames();
  void keepsACorrectStartOnSparseLidar();
  void flatCloudGivesAFinitePose();
  void absurdStartIsRefused();
};

void TestIcp::flatCloudGivesAFinitePose() {
  // An exactly planar cloud leaves three of the six pose parameters free: point-to-plane solves a
  // singular system (NaN), which used to reach the k-d tree and abort. A NaN query finds nothing,
  // and ICP returns its start with status Degenerate.
  auto floor = std::make_shared<PointCloud>();
  floor->points = test::floorGrid(60, 0.02f);
  const KdTree tree(floor->points);
  QCOMPARE(tree.nearest(Eigen::Vector3f::Constant(std::nanf(""))).first, -1);
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.translation() = Eigen::Vector3d(0.01, 0.0, 0.005);
  for (const IcpMethod m : {IcpMethod::PointToPlane, IcpMethod::PointToPoint, IcpMethod::Gicp}) {
    IcpConfig c;
    c.method = m;
    const RegistrationResult r = IcpEngine(c).run({floor, floor, start});
    QVERIFY2(r.T_target_source.matrix().allFinite(), toString(m));
    if (r.status == RegistrationStatus::Degenerate) {
      QVERIFY(r.T_target_source.isApprox(start));
      QVERIFY(!r.message.empty());
    }
    qInfo("%s on a plane: %s", toString(m), toString(r.status));
  }
}

void TestIcp::absurdStartIsRefused() {
  auto cloud = std::make_shared<PointCloud>();
  cloud->points = test::uniformPoints(500, 1, 0.0f, 2.0f);
  for (const double t : {1e30, 1e20, 100.0}) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation().x() = t;
    QVERIFY(!initialPoseProblem(*cloud, *cloud, T).empty());
    QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)IcpEngine().run({cloud, cloud, T}));
  }
  Eigen::Isometry3d near = Eigen::Isometry3d::Identity();
  near.translation().x() = 5.0;  // a few cloud sizes: a (bad) start, not an error
  QVERIFY(initialPoseProblem(*cloud, *cloud, near).empty());
  QVERIFY(initialPoseProblem(*cloud, *cloud, Eigen::Isometry3d::Identity()).empty());
}

void TestIcp::keepsACorrectStartOnSparseLidar() {
  // An outdoor LiDAR pair started at its reference alignment. Far returns are sparser than the
  // normal radius: with (0, 0, 1) normals there, point-to-plane slid 5 deg / 0.37 m away; with
  // the k-NN fallback it stays, and the drift guard would return the start if it did not.
  PARE_REQUIRE_SHARED("lidar-koide3/small_gicp/T_target_source.txt");
  const auto dir = test::sharedDir() / "lidar-koide3/small_gicp";
  const Eigen::Isometry3d ref = io::readTransform(dir / "T_target_source.txt");
  const auto src = std::make_shared<PointCloud>(io::readCloud(dir / "source.ply"));
  const auto tgt = std::make_shared<PointCloud>(io::readCloud(dir / "target.ply"));
  IcpConfig c;
  c.maxIterations = 30;
  const RegistrationResult r = IcpEngine(c).run({src, tgt, ref});
  QVERIFY2(r.status == RegistrationStatus::Ok || r.status == RegistrationStatus::NotConverged,
           toString(r.status));
  PARE_EXPECT_POSE_NEAR(ref, r.T_target_source, 0.5, 0.03);
}

void TestIcp::recoversFromPerturbedStart_data() {
  QTest::addColumn<QString>("method");
  QTest::addColumn<bool>("reversed");
  QTest::addColumn<int>("seed");
  for (const char* m : {"point-to-point", "point-to-plane", "gicp"}) {
    for (bool rev : {false, true}) {
      for (int seed : {1, 2, 3}) {
        QTest::addRow("%s %s seed %d", m, rev ? "0->1" : "1->0", seed) << QString(m) << rev << seed;
      }
    }
  }
}

void TestIcp::recoversFromPerturbedStart() {
  PARE_REQUIRE_SHARED("3dmatch-redkitchen-raw/pairs.txt");
  QFETCH(QString, method);
  QFETCH(bool, reversed);
  QFETCH(int, seed);
  const Pair p = redkitchen(reversed);
  IcpConfig c;
  c.method = icpMethodFromString(method.toStdString());
  c.maxCorrespondenceDistance = 0.15;  // must cover the perturbation below
  const Eigen::Isometry3d start = perturbed(p.gt, 4.0, 0.08, static_cast<std::uint64_t>(seed));
  const RegistrationResult r = IcpEngine(c).run({p.source, p.target, start});
  QVERIFY2(r.status == RegistrationStatus::Ok || r.status == RegistrationStatus::NotConverged,
           toString(r.status));
  // gt.log poses are themselves estimates (about 1 cm); ICP lands within that of them.
  PARE_EXPECT_POSE_NEAR(p.gt, r.T_target_source, 1.0, 0.03);
  QVERIFY(r.numInliers > 1000);
  QVERIFY(r.fitness > 0.5);
}

void TestIcp::agreesWithPclReference() {
  PARE_REQUIRE_SHARED("3dmatch-redkitchen-raw/pairs.txt");
  const Pair p = redkitchen(false);
  IcpConfig c;
  c.method = IcpMethod::PointToPoint;
  c.maxCorrespondenceDistance = 0.1;
  c.maxIterations = 30;
  c.translationEpsilon = 0.0;  // run exactly maxIterations, like the reference below
  c.rotationEpsilonDeg = 0.0;
  const Eigen::Isometry3d start = perturbed(p.gt, 3.0, 0.05, 11);
  const RegistrationResult ours = IcpEngine(c).run({p.source, p.target, start});

  // Reference: PCL's ICP, same voxelised clouds, same distance, 30 iterations in one call.
  pcl::PointCloud<pcl::PointXYZ>::Ptr s(new pcl::PointCloud<pcl::PointXYZ>),
      t(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& q : gridSubsample(p.source->points, static_cast<float>(c.voxelSize)))
    s->push_back({q.x(), q.y(), q.z()});
  for (const auto& q : gridSubsample(p.target->points, static_cast<float>(c.voxelSize)))
    t->push_back({q.x(), q.y(), q.z()});
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setInputSource(s);
  icp.setInputTarget(t);
  icp.setMaxCorrespondenceDistance(c.maxCorrespondenceDistance);
  icp.setMaximumIterations(c.maxIterations);
  icp.setTransformationEpsilon(0.0);
  icp.setEuclideanFitnessEpsilon(-1.0);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  icp.align(aligned, start.matrix().cast<float>());
  const Eigen::Isometry3d ref(icp.getFinalTransformation().cast<double>());
  PARE_EXPECT_POSE_NEAR(ref, ours.T_target_source, 0.05, 0.002);
}

void TestIcp::farStartGivesTooFewMatches() {
  PARE_REQUIRE_SHARED("3dmatch-redkitchen-raw/pairs.txt");
  const Pair p = redkitchen(false);
  // 10 m off (the fragments are about 4 m across): a start, too far for any correspondence.
  Eigen::Isometry3d far = p.gt;
  far.translation() += Eigen::Vector3d(10, 0, 0);
  const RegistrationResult r = IcpEngine().run({p.source, p.target, far});
  QCOMPARE(r.status, RegistrationStatus::TooFewMatches);
  QVERIFY(!r.message.empty());
  // 50 m off is more than ten cloud sizes: no start for these clouds at all (initialPoseProblem).
  far.translation() += Eigen::Vector3d(40, 0, 0);
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)IcpEngine().run({p.source, p.target, far}));
}

void TestIcp::cancelStopsPromptly() {
  PARE_REQUIRE_SHARED("3dmatch-redkitchen-raw/pairs.txt");
  const Pair p = redkitchen(false);
  int calls = 0;
  IcpConfig c;
  c.translationEpsilon = 0.0;
  c.rotationEpsilonDeg = 0.0;
  const RegistrationResult r =
      IcpEngine(c).run({p.source, p.target, perturbed(p.gt, 3, 0.05, 1)},
                       [&calls](float, const std::string&) { return ++calls < 3; });
  QCOMPARE(r.status, RegistrationStatus::Cancelled);
  QCOMPARE(calls, 3);
}

void TestIcp::methodNames() {
  QCOMPARE(icpMethodFromString("gicp"), IcpMethod::Gicp);
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)icpMethodFromString("nope"));
  IcpConfig bad;
  bad.maxIterations = 0;
  QVERIFY(!validate(bad).empty());
  QVERIFY(validate(IcpConfig{}).empty());
}

QTEST_APPLESS_MAIN(TestIcp)
#include "tst_icp.moc"
