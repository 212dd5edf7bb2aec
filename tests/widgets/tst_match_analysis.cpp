// Pure helpers behind the layers and the metrics panel: match classification, colour ramps,
// per-point colours, and the metrics of one alignment.

#include <pare/eval/metrics.hpp>
#include <pare/widgets/model/alignment_metrics.hpp>
#include <pare/widgets/model/match_analysis.hpp>

#include <QCoreApplication>

#include <cmath>
#include <limits>

#include "test_support.hpp"

namespace {

pare::PointCloud line(int n) {
  pare::PointCloud cloud;
  for (int i = 0; i < n; ++i) {
    cloud.points.emplace_back(0.0f, 0.0f, static_cast<float>(i));
  }
  return cloud;
}

}  // namespace

class TestMatchAnalysis : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void classifiesUnderTheTransform();
  void inlierRadiusIsStrict();
  void rampEndsAndClamps();
  void heightColoursFollowThePose();
  void intensityScalesTheCloudColour();
  void ownColoursNeedRgb();
  void metricsWithoutGroundTruth();
  void metricsWithGroundTruthMatchCoreMetrics();
};

void TestMatchAnalysis::classifiesUnderTheTransform() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
  const std::vector<pare::PointMatch> matches{{{0, 0, 0}, {1, 0, 0}, 1.0f, -1},
                                              {{0, 0, 0}, {0, 0, 0}, 1.0f, -1}};
  QCOMPARE(pare::ui::classifyMatches(matches, T, 0.1), (std::vector<bool>{true, false}));
  QCOMPARE(pare::ui::countTrue(pare::ui::classifyMatches(matches, T, 2.0)), std::size_t{2});
  QVERIFY(pare::ui::classifyMatches({}, T, 0.1).empty());
}

void TestMatchAnalysis::inlierRadiusIsStrict() {
  const std::vector<pare::PointMatch> matches{{{0, 0, 0}, {0.5f, 0, 0}, 1.0f, -1}};
  QCOMPARE(pare::ui::classifyMatches(matches, Eigen::Isometry3d::Identity(), 0.5),
           std::vector<bool>{false});  // as eval::inlierRatio: distance < radius
  QCOMPARE(pare::ui::classifyMatches(matches, Eigen::Isometry3d::Identity(), 0.5000001),
           std::vector<bool>{true});
}

void TestMatchAnalysis::rampEndsAndClamps() {
  QVERIFY(pare::ui::rampColor(0.0) == pare::ui::rampColor(-3.0));
  QVERIFY(pare::ui::rampColor(1.0) == pare::ui::rampColor(7.0));
  QVERIFY(pare::ui::rampColor(std::numeric_limits<double>::quiet_NaN()) ==
          pare::ui::rampColor(0.0));
  QVERIFY(pare::ui::rampColor(0.0) != pare::ui::rampColor(1.0));
  QVERIFY(pare::ui::rampColor(1.0)[0] > 200 && pare::ui::rampColor(0.0)[2] > 150);
}

void TestMatchAnalysis::heightColoursFollowThePose() {
  const pare::PointCloud cloud = line(3);  // z = 0, 1, 2
  pare::ui::ColorRequest request;
  request.mode = pare::ui::ColorMode::Height;
  request.up = Eigen::Vector3d::UnitZ();
  request.heights = pare::ui::axisRange(cloud.points, Eigen::Isometry3d::Identity(), 2);
  QCOMPARE(request.heights.min, 0.0);
  QCOMPARE(request.heights.max, 2.0);
  auto colors = pare::ui::pointColors(cloud, request);
  QVERIFY(colors[0] == pare::ui::rampColor(0.0));
  QVERIFY(colors[1] == pare::ui::rampColor(0.5));
  QVERIFY(colors[2] == pare::ui::rampColor(1.0));
  // Lifted by 1 m: the first point now sits at the middle of the same range.
  request.T_view_cloud.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  colors = pare::ui::pointColors(cloud, request);
  QVERIFY(colors[0] == pare::ui::rampColor(0.5));
  QVERIFY(colors[2] == pare::ui::rampColor(1.0));  // clamped
  QVERIFY(pare::ui::axisRange({}, Eigen::Isometry3d::Identity(), 2).empty());
  // Up is -z (as -y is in a camera frame): the ramp runs the other way.
  request.up = -Eigen::Vector3d::UnitZ();
  request.T_view_cloud = Eigen::Isometry3d::Identity();
  request.heights = pare::ui::heightRange(cloud.points, Eigen::Isometry3d::Identity(), request.up);
  QCOMPARE(request.heights.min, -2.0);
  colors = pare::ui::pointColors(cloud, request);
  QVERIFY(colors[0] == pare::ui::rampColor(1.0));
  QVERIFY(colors[2] == pare::ui::rampColor(0.0));
}

void TestMatchAnalysis::intensityScalesTheCloudColour() {
  pare::PointCloud cloud = line(2);
  pare::ui::ColorRequest request;
  request.mode = pare::ui::ColorMode::Intensity;
  request.cloudColor = {200, 100, 40};
  QVERIFY(pare::ui::pointColors(cloud, request)[0] == request.cloudColor);  // no intensity
  cloud.intensity = {0.0f, 10.0f};
  const auto colors = pare::ui::pointColors(cloud, request);
  QVERIFY(colors[1] == request.cloudColor);       // brightest: the full colour
  QVERIFY(colors[0] == (pare::Rgb{50, 25, 10}));  // darkest: 25 %
}

void TestMatchAnalysis::ownColoursNeedRgb() {
  pare::PointCloud cloud = line(2);
  pare::ui::ColorRequest request;
  request.mode = pare::ui::ColorMode::Own;
  request.cloudColor = {1, 2, 3};
  QVERIFY(pare::ui::pointColors(cloud, request)[1] == request.cloudColor);
  cloud.colors = {{9, 9, 9}, {8, 8, 8}};
  QVERIFY(pare::ui::pointColors(cloud, request) == cloud.colors);
}

void TestMatchAnalysis::metricsWithoutGroundTruth() {
  pare::RegistrationResult result;
  result.numInliers = 7;
  result.pointMatches.resize(20);
  result.timings = {{"features", 0.5}, {"ransac", 0.25}};
  pare::ui::MetricsInput input;
  input.result = &result;
  const auto m = pare::ui::computeAlignmentMetrics(input);
  QVERIFY(!m.re && !m.te && !m.rmse && !m.inlierRatio);
  QCOMPARE(m.numInliers, std::size_t{7});
  QCOMPARE(m.numMatches, std::size_t{20});
  QCOMPARE(m.timings.size(), std::size_t{2});
  QCOMPARE(m.totalSeconds, 0.75);
}

void TestMatchAnalysis::metricsWithGroundTruthMatchCoreMetrics() {
  const pare::PointCloud source = line(10);
  pare::RegistrationResult result;
  result.pointMatches = {{{0, 0, 0}, {0, 0, 0}, 1.0f, -1}, {{0, 0, 0}, {3, 0, 0}, 1.0f, -1}};
  Eigen::Isometry3d T_est = Eigen::Isometry3d::Identity();
  T_est.rotate(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  T_est.translation() = Eigen::Vector3d(0.05, 0.0, 0.0);
  pare::ui::MetricsInput input;
  input.result = &result;
  input.source = &source;
  input.T_estimate = T_est;
  input.T_groundTruth = Eigen::Isometry3d::Identity();
  const auto m = pare::ui::computeAlignmentMetrics(input);
  QCOMPARE(*m.re, pare::eval::rotationErrorDeg(Eigen::Matrix3d::Identity(), T_est.rotation()));
  QCOMPARE(*m.te, 0.05);
  QCOMPARE(*m.rmse, pare::eval::transformRmse(source.points, Eigen::Isometry3d::Identity(), T_est));
  QCOMPARE(*m.inlierRatio, 0.5);
  QVERIFY(std::abs(*m.re - 0.1 * 180.0 / M_PI) < 1e-9);
}

QTEST_GUILESS_MAIN(TestMatchAnalysis)

#include "tst_match_analysis.moc"
