// Grouping hypotheses into candidate poses, the ambiguity warning and the confidence indicator
// (pure functions, no display needed).

#include <pare/eval/pose_clusters.hpp>

#include <QCoreApplication>

#include <Eigen/Geometry>

#include "test_support.hpp"

namespace {

using pare::Hypothesis;

Eigen::Isometry3d pose(double angleDeg, double tx) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(angleDeg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  T.pretranslate(Eigen::Vector3d(tx, 0.0, 0.0));
  return T;
}

Hypothesis hypothesis(double angleDeg, double tx, int inliers) {
  Hypothesis h;
  h.T_target_source = pose(angleDeg, tx);
  h.numInliers = inliers;
  h.fromMatches = {0, 1, 2};
  return h;
}

/// Pose A (0 deg, 0 m) with 3 hypotheses of 100 + 90 + 80 inliers; pose B (180 deg, 0 m) with
/// 2 hypotheses of 95 + 60; pose C (30 deg, 1 m) with one of 10.
std::vector<Hypothesis> threePoses() {
  return {hypothesis(0.0, 0.0, 100), hypothesis(180.0, 0.0, 95), hypothesis(1.0, 0.02, 90),
          hypothesis(30.0, 1.0, 10), hypothesis(-2.0, 0.05, 80), hypothesis(181.0, 0.03, 60)};
}

}  // namespace

class TestPoseClusters : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void emptyInputGivesNoCluster();
  void groupsNearbyHypotheses();
  void supportByCount();
  void thresholdsAreStrict();
  void ambiguousRunnerUpIsReported();
  void clearWinnerIsNotAmbiguous();
  void confidenceLevels();
  void confidenceWithoutHypothesesUsesFitness();
  void confidenceUnknownWithoutTransform();
  void fitCheckOutranksTheVotes();
  void runnerUpFollowsTheFitCheck();
  void decisiveSupportOutvotesACloseFit();
};

void TestPoseClusters::emptyInputGivesNoCluster() {
  QVERIFY(pare::eval::clusterHypotheses({}).empty());
  const auto ambiguity = pare::eval::findAmbiguity({}, -1);
  QCOMPARE(ambiguity.winnerCluster, -1);
  QVERIFY(!ambiguity.ambiguous);
  QVERIFY(pare::eval::ambiguityWarning(ambiguity).empty());
}

void TestPoseClusters::groupsNearbyHypotheses() {
  const auto clusters = pare::eval::clusterHypotheses(threePoses());
  QCOMPARE(clusters.size(), std::size_t{3});
  QCOMPARE(clusters[0].representative, 0);
  QCOMPARE(clusters[0].members, (std::vector<int>{0, 2, 4}));
  QCOMPARE(clusters[0].inlierSum, 270L);
  QCOMPARE(clusters[0].support, 270.0);
  QCOMPARE(clusters[1].representative, 1);
  QCOMPARE(clusters[1].members, (std::vector<int>{1, 5}));
  QCOMPARE(clusters[1].support, 155.0);
  QCOMPARE(clusters[2].members, (std::vector<int>{3}));
  QCOMPARE(pare::eval::clusterOf(clusters, 5), 1);
  QCOMPARE(pare::eval::clusterOf(clusters, 42), -1);
}

void TestPoseClusters::supportByCount() {
  pare::eval::PoseClusterConfig config;
  config.support = pare::eval::SupportMeasure::Count;
  const auto clusters = pare::eval::clusterHypotheses(threePoses(), config);
  QCOMPARE(clusters[0].support, 3.0);
  QCOMPARE(clusters[1].support, 2.0);
}

void TestPoseClusters::thresholdsAreStrict() {
  // Just above 5 deg, or exactly 0.1 m (strict <), is another pose; just below is the same.
  const std::vector<Hypothesis> atLimit{hypothesis(0.0, 0.0, 10), hypothesis(5.001, 0.0, 9),
                                        hypothesis(0.0, 0.1, 8), hypothesis(4.99, 0.099, 7)};
  const auto clusters = pare::eval::clusterHypotheses(atLimit);
  QCOMPARE(clusters.size(), std::size_t{3});
  QCOMPARE(clusters[0].members, (std::vector<int>{0, 3}));
}

void TestPoseClusters::ambiguousRunnerUpIsReported() {
  std::vector<Hypothesis> symmetric{hypothesis(0.0, 0.0, 100), hypothesis(180.0, 0.0, 90)};
  const auto clusters = pare::eval::clusterHypotheses(symmetric);
  const auto ambiguity = pare::eval::findAmbiguity(clusters, 0);
  QCOMPARE(ambiguity.winnerCluster, 0);
  QCOMPARE(ambiguity.runnerUpCluster, 1);
  QCOMPARE(ambiguity.ratio, 0.9);
  QVERIFY(ambiguity.ambiguous);
  const std::string warning = pare::eval::ambiguityWarning(ambiguity);
  QVERIFY2(warning.find("90%") != std::string::npos, warning.c_str());
  QVERIFY2(warning.find("symmetric scene?") != std::string::npos, warning.c_str());
  // The engine's winner need not be the best-supported pose: the ratio is then above 1.
  const auto flipped = pare::eval::findAmbiguity(clusters, 1);
  QCOMPARE(flipped.winnerCluster, 1);
  QCOMPARE(flipped.runnerUpCluster, 0);
  QVERIFY(flipped.ratio > 1.0 && flipped.ambiguous);
}

void TestPoseClusters::clearWinnerIsNotAmbiguous() {
  const auto clusters = pare::eval::clusterHypotheses(threePoses());
  const auto ambiguity = pare::eval::findAmbiguity(clusters, 0);
  QCOMPARE(ambiguity.ratio, 155.0 / 270.0);
  QVERIFY(!ambiguity.ambiguous);  // 57 % < 80 %
  QVERIFY(pare::eval::ambiguityWarning(ambiguity).empty());
}

void TestPoseClusters::confidenceLevels() {
  pare::RegistrationResult result;
  result.hypotheses = {hypothesis(0.0, 0.0, 100)};
  result.winningHypothesis = 0;
  result.pointMatches.resize(400);
  result.numInliers = 100;
  const auto clusters = pare::eval::clusterHypotheses(result.hypotheses);
  auto confidence = pare::eval::estimateConfidence(result, pare::eval::findAmbiguity(clusters, 0));
  QCOMPARE(confidence.level, pare::eval::ConfidenceLevel::High);
  QCOMPARE(*confidence.inlierRatio, 0.25);
  QCOMPARE(*confidence.runnerUpRatio, 0.0);
  QVERIFY2(confidence.summary.rfind("high", 0) == 0, confidence.summary.c_str());

  pare::eval::PoseAmbiguity ambiguous;
  ambiguous.winnerCluster = 0;
  ambiguous.runnerUpCluster = 1;
  ambiguous.ratio = 0.95;
  ambiguous.ambiguous = true;
  QCOMPARE(pare::eval::estimateConfidence(result, ambiguous).level,
           pare::eval::ConfidenceLevel::Low);
  ambiguous.ratio = 0.6;
  ambiguous.ambiguous = false;
  QCOMPARE(pare::eval::estimateConfidence(result, ambiguous).level,
           pare::eval::ConfidenceLevel::Medium);
  result.status = pare::RegistrationStatus::NotConverged;
  QCOMPARE(pare::eval::estimateConfidence(result, pare::eval::findAmbiguity(clusters, 0)).level,
           pare::eval::ConfidenceLevel::Medium);
  result.status = pare::RegistrationStatus::Ok;
  result.numInliers = 5;  // too few inliers
  QCOMPARE(pare::eval::estimateConfidence(result, std::nullopt).level,
           pare::eval::ConfidenceLevel::Low);
}

void TestPoseClusters::confidenceWithoutHypothesesUsesFitness() {
  pare::RegistrationResult icp;
  icp.engine = "icp";
  icp.numInliers = 3000;
  icp.fitness = 0.6;
  icp.pointMatches.resize(3000);
  const auto confidence = pare::eval::estimateConfidence(icp, std::nullopt);
  QCOMPARE(*confidence.inlierRatio, 0.6);
  QVERIFY(!confidence.runnerUpRatio.has_value());
  // No hypotheses, so no runner-up to rule out a wrong local minimum: at most Medium.
  QCOMPARE(confidence.level, pare::eval::ConfidenceLevel::Medium);
  icp.fitness = 0.01;
  QCOMPARE(pare::eval::estimateConfidence(icp, std::nullopt).level,
           pare::eval::ConfidenceLevel::Low);
  // ICP that ran out of iterations has not settled anywhere: Low, however many inliers.
  icp.fitness = 0.6;
  icp.status = pare::RegistrationStatus::NotConverged;
  QCOMPARE(pare::eval::estimateConfidence(icp, std::nullopt).level,
           pare::eval::ConfidenceLevel::Low);
}

void TestPoseClusters::confidenceUnknownWithoutTransform() {
  pare::RegistrationResult failed;
  failed.status = pare::RegistrationStatus::TooFewMatches;
  QCOMPARE(pare::eval::estimateConfidence(failed, std::nullopt).level,
           pare::eval::ConfidenceLevel::Unknown);
}

void TestPoseClusters::fitCheckOutranksTheVotes() {
  // Two clearly different poses with equal votes (ambiguous by the hypotheses), but on the
  // clouds the runner-up fits only 40 % as well as the chosen one: High. And the other way round.
  pare::RegistrationResult result;
  result.hypotheses = {hypothesis(0.0, 0.0, 100), hypothesis(90.0, 1.0, 100)};
  result.winningHypothesis = 0;
  result.pointMatches.resize(400);
  result.numInliers = 100;
  const auto ambiguity =
      pare::eval::findAmbiguity(pare::eval::clusterHypotheses(result.hypotheses), 0);
  QVERIFY(ambiguity.ambiguous);
  QCOMPARE(pare::eval::estimateConfidence(result, ambiguity).level,
           pare::eval::ConfidenceLevel::Low);
  result.fitCheck = pare::PoseFitCheck{0.5, 0.2, 2, 0.02};
  auto confidence = pare::eval::estimateConfidence(result, ambiguity);
  QCOMPARE(confidence.level, pare::eval::ConfidenceLevel::High);
  QCOMPARE(*confidence.runnerUpRatio, 0.4);
  QVERIFY2(confidence.summary.rfind("high: runner-up fit 40", 0) == 0, confidence.summary.c_str());
  QVERIFY(pare::eval::ambiguityWarning(result, ambiguity).empty());  // the fit outranks the votes
  result.fitCheck = pare::PoseFitCheck{0.5, 0.3, 2, 0.02};           // 60 %: separated, not clearly
  QCOMPARE(pare::eval::estimateConfidence(result, ambiguity).level,
           pare::eval::ConfidenceLevel::Medium);
  result.fitCheck = pare::PoseFitCheck{0.19, 0.185, 16, 0.02};  // a slid pose fits as well
  QCOMPARE(pare::eval::estimateConfidence(result).level, pare::eval::ConfidenceLevel::Low);
  const std::string warning = pare::eval::ambiguityWarning(result, std::nullopt);
  QVERIFY2(warning.rfind("ambiguous: a clearly different pose fits the clouds 97", 0) == 0,
           warning.c_str());
  result.fitCheck.reset();  // without a fit check, the votes decide
  QCOMPARE(pare::eval::ambiguityWarning(result, ambiguity),
           pare::eval::ambiguityWarning(ambiguity));
  QVERIFY(!pare::eval::ambiguityWarning(result, ambiguity).empty());
  result.fitCheck = pare::PoseFitCheck{0.19, 0.185, 16, 0.02};
  result.hypotheses = {hypothesis(0.0, 0.0, 100)};  // one voted pose, the fit still decides
  QCOMPARE(pare::eval::estimateConfidence(result).level, pare::eval::ConfidenceLevel::Low);
  result.fitCheck = pare::PoseFitCheck{0.7, 0.0, 1, 0.02};  // every start converged to one pose
  QCOMPARE(pare::eval::estimateConfidence(result).level, pare::eval::ConfidenceLevel::High);
}

void TestPoseClusters::runnerUpFollowsTheFitCheck() {
  // Three voted poses; the votes rank hypothesis 1's pose second, the fit check names 2's.
  pare::RegistrationResult result;
  result.hypotheses = {hypothesis(0.0, 0.0, 100), hypothesis(90.0, 1.0, 80),
                       hypothesis(30.0, 0.5, 10)};
  result.winningHypothesis = 0;
  const auto clusters = pare::eval::clusterHypotheses(result.hypotheses);
  const auto ambiguity = pare::eval::findAmbiguity(clusters, 0);
  QCOMPARE(pare::eval::runnerUpHypothesis(result, ambiguity, clusters), 1);  // by the votes
  QCOMPARE(pare::eval::runnerUpHypothesis(result, std::nullopt, clusters), -1);
  result.fitCheck = pare::PoseFitCheck{0.5, 0.3, 3, 0.02, 2};
  QCOMPARE(pare::eval::runnerUpHypothesis(result, ambiguity, clusters), 2);  // by the fits
  result.fitCheck = pare::PoseFitCheck{0.5, 0.0, 1, 0.02, -1};  // no clearly different pose fits
  QCOMPARE(pare::eval::runnerUpHypothesis(result, ambiguity, clusters), -1);
  result.fitCheck = pare::PoseFitCheck{0.5, 0.3, 3, 0.02, 7};  // out of range: none, not a crash
  QCOMPARE(pare::eval::runnerUpHypothesis(result, ambiguity, clusters), -1);
}

void TestPoseClusters::decisiveSupportOutvotesACloseFit() {
  // The auto engine: a clearly different pose fits better (low overlap: a slide), but the chosen
  // pose has many more FPFH feature matches behind it. Medium, never High; Low without the margin.
  pare::RegistrationResult result;
  result.pointMatches.resize(400);
  result.numInliers = 100;
  result.fitCheck = pare::PoseFitCheck{0.15, 0.18, 6, 0.02};
  QCOMPARE(pare::eval::estimateConfidence(result).level, pare::eval::ConfidenceLevel::Low);
  result.pick = pare::EnginePick{"fpfh", "parenet", 30, 12};
  const auto confidence = pare::eval::estimateConfidence(result);
  QCOMPARE(confidence.level, pare::eval::ConfidenceLevel::Medium);
  QVERIFY2(confidence.summary.find("support 30 vs 12") != std::string::npos,
           confidence.summary.c_str());
  QVERIFY(pare::eval::ambiguityWarning(result, std::nullopt).empty());
  result.pick->runnerUpSupport = 16;  // less than twice the rival's support: the fit decides
  QCOMPARE(pare::eval::estimateConfidence(result).level, pare::eval::ConfidenceLevel::Low);
  QVERIFY(!pare::eval::ambiguityWarning(result, std::nullopt).empty());
  result.pick = pare::EnginePick{"fpfh", "parenet", 11, 2};  // too few matches to outvote anything
  QCOMPARE(pare::eval::estimateConfidence(result).level, pare::eval::ConfidenceLevel::Low);
}

QTEST_GUILESS_MAIN(TestPoseClusters)

#include "tst_pose_clusters.moc"
