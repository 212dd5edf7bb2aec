// Pose verification: refine several candidate poses with ICP and rank them by how much of the
// source then lies on the target. A synthetic room (always available) and a real 3DMatch pair.
// Also the consensus rule that chooses among several runs by their pooled point matches.
#include <pare/error.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/registration/consensus.hpp>
#include <pare/registration/pose_verification.hpp>

#include <cmath>

#include "test_support.hpp"

using namespace pare;

namespace {

/// Points on a 4 x 3 m floor, two walls and three boxes, on a grid of @p step with the grid
/// shifted by @p offset (so two samplings of the same room share no point).
PointCloud room(float step, float offset) {
  PointCloud c;
  const auto plane = [&](const Eigen::Vector3f& origin, const Eigen::Vector3f& u,
                         const Eigen::Vector3f& v, float lu, float lv) {
    for (float a = offset; a < lu; a += step)
      for (float b = offset; b < lv; b += step) c.points.push_back(origin + a * u + b * v);
  };
  const Eigen::Vector3f X = Eigen::Vector3f::UnitX(), Y = Eigen::Vector3f::UnitY(),
                        Z = Eigen::Vector3f::UnitZ();
  plane({0, 0, 0}, X, Y, 4.0f, 3.0f);  // floor
  plane({0, 0, 0}, X, Z, 4.0f, 2.5f);  // wall y = 0
  plane({0, 0, 0}, Y, Z, 3.0f, 2.5f);  // wall x = 0
  const auto box = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& size) {
    plane(lo + size.z() * Z, X, Y, size.x(), size.y());  // top
    plane(lo, X, Z, size.x(), size.z());
    plane(lo + size.y() * Y, X, Z, size.x(), size.z());
    plane(lo, Y, Z, size.y(), size.z());
    plane(lo + size.x() * X, Y, Z, size.y(), size.z());
  };
  box({0.5f, 0.6f, 0.0f}, {0.8f, 0.5f, 0.7f});
  box({2.4f, 1.5f, 0.0f}, {0.4f, 0.9f, 1.2f});
  box({1.2f, 2.0f, 0.0f}, {1.0f, 0.6f, 0.45f});
  return c;
}

}  // namespace

class TestPoseVerification : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void picksTheStartThatFitsOnASyntheticRoom();
  void mergesStartsThatConvergeToOnePose();
  void picksTheTrueAlignmentOnARealPair();
  void rejectsABadConfig();
  void cancelReturnsNothing();
  void pooledSupportFavoursThePoseRunsShare();
};

void TestPoseVerification::picksTheStartThatFitsOnASyntheticRoom() {
  // The source is the same room sampled on a shifted grid, moved by the inverse of a known pose.
  const PointCloud target = room(0.02f, 0.0f);
  const Eigen::Isometry3d gt = test::knownTransform();
  const PointCloud source = transformed(room(0.02f, 0.01f), gt.inverse());
  // Wrong starts first: a quarter turn about the vertical, the room shifted by 1 m, identity.
  Eigen::Isometry3d turned = gt;
  turned.linear() =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix() * gt.linear();
  Eigen::Isometry3d shifted = gt;
  shifted.translation() += Eigen::Vector3d(1.0, 0.0, 0.0);
  const std::vector<Eigen::Isometry3d> starts{turned, shifted, Eigen::Isometry3d::Identity(),
                                              perturbed(gt, 6.0, 0.12, 11)};
  PoseVerificationConfig c;
  c.voxelSize = 0.05;
  const PoseVerification v = verifyPoses(source, target, starts, c);
  QVERIFY(!v.cancelled);
  QVERIFY(v.poses.size() >= 2);
  QCOMPARE(v.poses.front().start, std::size_t(3));
  PARE_EXPECT_POSE_NEAR(gt, v.poses.front().T_target_source, 0.3, 0.01);
  QVERIFY2(v.poses.front().fitness > 0.9, qPrintable(QString::number(v.poses.front().fitness)));
  for (std::size_t i = 1; i < v.poses.size(); ++i) {
    QVERIFY(v.poses[i - 1].fit >= v.poses[i].fit);
    QVERIFY2(v.poses[i].fitness < 0.8 * v.poses.front().fitness,
             qPrintable(QString::number(v.poses[i].fitness)));
  }
  QCOMPARE(v.fineDistance, 0.4 * c.voxelSize);
}

void TestPoseVerification::mergesStartsThatConvergeToOnePose() {
  const PointCloud target = room(0.02f, 0.0f);
  const Eigen::Isometry3d gt = test::knownTransform();
  const PointCloud source = transformed(room(0.02f, 0.01f), gt.inverse());
  const std::vector<Eigen::Isometry3d> starts{
      perturbed(gt, 4.0, 0.08, 1), perturbed(gt, 5.0, 0.1, 2), perturbed(gt, 3.0, 0.05, 3)};
  const PoseVerification v = verifyPoses(source, target, starts, {});
  QCOMPARE(v.poses.size(), std::size_t(1));
  QCOMPARE(v.poses.front().start, std::size_t(0));
  PARE_EXPECT_POSE_NEAR(gt, v.poses.front().T_target_source, 0.3, 0.01);
}

void TestPoseVerification::picksTheTrueAlignmentOnARealPair() {
  // redkitchen cloud_bin_1 -> cloud_bin_0 (79 % overlap): the ground truth perturbed by 8 deg /
  // 0.15 m, placed after two wrong starts (a 40 deg turn and a 0.8 m slide along x).
  PARE_REQUIRE_SHARED("3dmatch-redkitchen-raw/pairs.txt");
  const auto pairs = io::readPairsFile(test::sharedDir() / "3dmatch-redkitchen-raw/pairs.txt");
  const auto& p = pairs.at(0);
  const PointCloud source = io::readCloud(p.source), target = io::readCloud(p.target);
  Eigen::Isometry3d turned = p.T_target_source;
  turned.linear() =
      Eigen::AngleAxisd(40.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix() *
      turned.linear();
  Eigen::Isometry3d slid = p.T_target_source;
  slid.translation() += Eigen::Vector3d(0.8, 0.0, 0.0);
  const std::vector<Eigen::Isometry3d> starts{turned, slid,
                                              perturbed(p.T_target_source, 8.0, 0.15, 5)};
  const PoseVerification v = verifyPoses(source, target, starts, {});
  QVERIFY(!v.poses.empty());
  QCOMPARE(v.poses.front().start, std::size_t(2));
  // The ground truth itself is good to about half a degree and 2 cm (FPFH + ICP: 0.5 deg / 0.02 m).
  PARE_EXPECT_POSE_NEAR(p.T_target_source, v.poses.front().T_target_source, 1.0, 0.04);
}

void TestPoseVerification::rejectsABadConfig() {
  const PointCloud c = room(0.05f, 0.0f);
  PoseVerificationConfig bad;
  bad.voxelSize = 0.0;
  QVERIFY_THROWS_EXCEPTION(InvalidInput,
                           (void)verifyPoses(c, c, {Eigen::Isometry3d::Identity()}, bad));
  bad.voxelSize = std::nan("");
  QVERIFY_THROWS_EXCEPTION(InvalidInput,
                           (void)verifyPoses(c, c, {Eigen::Isometry3d::Identity()}, bad));
  bad.voxelSize = 0.05;
  bad.fineFactor = -1.0;
  QVERIFY_THROWS_EXCEPTION(InvalidInput,
                           (void)verifyPoses(c, c, {Eigen::Isometry3d::Identity()}, bad));
}

void TestPoseVerification::cancelReturnsNothing() {
  const PointCloud c = room(0.05f, 0.0f);
  const PoseVerification v = verifyPoses(c, c, {Eigen::Isometry3d::Identity()}, {},
                                         [](float, const std::string&) { return false; });
  QVERIFY(v.cancelled);
  QVERIFY(v.poses.empty());
}

void TestPoseVerification::pooledSupportFavoursThePoseRunsShare() {
  // Three runs: two reach the identity with 3 and 2 matches of their own, one slides 1 m in x
  // with 4 matches that fit the slide. By its own matches the slide would win (4 > 3); pooled,
  // the identity has 3 + 2 = 5 against 4, and the first run reaching it wins the tie.
  const auto run = [](const Eigen::Vector3d& shift, int matches, float x0) {
    RegistrationResult r;
    r.status = RegistrationStatus::Ok;
    r.T_target_source = Eigen::Isometry3d::Identity();
    r.T_target_source.translation() = shift;
    for (int i = 0; i < matches; ++i) {
      const Eigen::Vector3f s(x0 + static_cast<float>(i), 0.5f * static_cast<float>(i), 0.0f);
      r.pointMatches.push_back(
          {s, s + shift.cast<float>() + Eigen::Vector3f(0.0f, 0.0f, 0.05f), 1.0f, -1});
    }
    return r;
  };
  std::vector<RegistrationResult> runs{run({0, 0, 0}, 3, 0.0f), run({1, 0, 0}, 4, 10.0f),
                                       run({0, 0, 0}, 2, 20.0f)};
  PooledSupport p = pooledSupport(runs, 0.1);
  QCOMPARE(p.pooled, std::size_t(9));
  QCOMPARE(p.support, (std::vector<std::size_t>{5, 4, 5}));
  QCOMPARE(p.best, 0);
  // The 0.05 m residual of every match is outside a 0.04 m radius: nothing supports anything.
  p = pooledSupport(runs, 0.04);
  QCOMPARE(p.support, (std::vector<std::size_t>{0, 0, 0}));
  QCOMPARE(p.best, 0);
  // A run without a pose lends its matches to the pool but cannot win.
  runs[0].status = RegistrationStatus::TooFewMatches;
  runs[2].status = RegistrationStatus::TooFewMatches;
  p = pooledSupport(runs, 0.1);
  QCOMPARE(p.support, (std::vector<std::size_t>{0, 4, 0}));
  QCOMPARE(p.best, 1);
  runs[1].status = RegistrationStatus::TooFewMatches;
  QCOMPARE(pooledSupport(runs, 0.1).best, -1);
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)pooledSupport(runs, 0.0));
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)pooledSupport(runs, std::nan("")));
}

QTEST_APPLESS_MAIN(TestPoseVerification)
#include "tst_pose_verification.moc"
