// Registration metrics (parenet-spec.md §8) against values worked out by hand.

#include <pare/error.hpp>
#include <pare/eval/metrics.hpp>
#include <pare/eval/threedmatch.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

#include "test_support.hpp"

using pare::eval::InfoMatrix;
using pare::eval::MetricsConfig;
using pare::eval::PairMetrics;

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d rotation(double deg, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(deg * kPi / 180.0, axis.normalized()).toRotationMatrix();
}

Eigen::Isometry3d pose(double deg, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() = rotation(deg, axis);
  result.translation() = t;
  return result;
}

bool near(double a, double b, double tol) { return std::abs(a - b) <= tol; }

#define EXPECT_NEAR(actual, expected, tol)                                                        \
  QVERIFY2(near((actual), (expected), (tol)), qPrintable(QString("%1 = %2, expected %3 (tol %4)") \
                                                             .arg(#actual)                        \
                                                             .arg((actual), 0, 'g', 17)           \
                                                             .arg((expected), 0, 'g', 17)         \
                                                             .arg(tol)))

/// A non-trivial ground truth, so that T_gt⁻¹·T_est and T_est·T_gt⁻¹ differ.
const Eigen::Isometry3d kTgt = pose(33.0, {0.3, -1.0, 0.5}, {0.7, -0.2, 1.4});

/// One row of the hand-made table below.
struct Row {
  const char* name;
  const char* scene;
  bool ran;
  double re;
  double te;
  bool transformOk;
  double rmse;
  bool rmseOk;
  bool countsForRecall;
  double ir;
  double seconds;
};

PairMetrics toMetrics(const Row& r) {
  PairMetrics p;
  p.name = r.name;
  p.scene = r.scene;
  p.ran = r.ran;
  p.re = r.re;
  p.te = r.te;
  p.transformOk = r.transformOk;
  if (r.ran) p.rmse = r.rmse;
  p.rmseOk = r.rmseOk;
  p.countsForRecall = r.countsForRecall;
  if (r.ran) p.ir = r.ir;
  p.seconds = r.seconds;
  return p;
}

/// Two scenes of different sizes (A: 2 pairs, B: 5 pairs), see summarizeAveragesPairsAndScenes.
std::vector<PairMetrics> twoScenes() {
  const Row rows[] = {
      // name scene ran   RE    TE  TR-ok  rmse  ok   recall  IR   seconds
      {"A1", "A", true, 2.0, 0.05, true, 0.10, true, true, 0.50, 1.0},
      {"A2", "A", true, 10.0, 0.25, true, 0.50, false, false, 0.06, 3.0},
      {"B1", "B", true, 4.0, 0.10, true, 0.15, true, true, 0.05, 2.0},
      {"B2", "B", true, 30.0, 1.00, false, 0.90, false, true, 0.01, 5.0},
      {"B3", "B", false, 0.0, 0.0, false, 0.0, false, true, 0.0, 0.0},  // did not run
      {"B4", "B", true, 6.0, 0.20, true, 0.25, false, true, 0.20, 4.0},
      {"B5", "B", true, 8.0, 0.35, false, 0.19, true, false, 0.30, 6.0}};
  std::vector<PairMetrics> pairs;
  for (const Row& r : rows) pairs.push_back(toMetrics(r));
  return pairs;
}

}  // namespace

class TstMetrics : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void rotationErrorOfKnownRotations();
  void translationErrorIsTheDistance();
  void evaluatePairThresholds();
  void infoErrorDiagonal();
  void infoErrorFullSymmetricAndQuaternionSign();
  void infoErrorOnRealGtInfoIsSquaredTranslation();
  void infoErrorRejectsBadMatrix();
  void explicitRmse();
  void inlierRatioOfHandMadeSet();
  void fmrCountsTheBoundary();
  void summarizeAveragesPairsAndScenes();
  void summarizeHonoursCountsForRecall();
  void summarizeMediansWithEvenCounts();
  void summarizeWithoutRmseOrIr();
};

void TstMetrics::rotationErrorOfKnownRotations() {
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  EXPECT_NEAR(pare::eval::rotationErrorDeg(identity, rotation(10.0, {1, 2, 3})), 10.0, 1e-9);
  EXPECT_NEAR(pare::eval::rotationErrorDeg(rotation(10.0, {1, 2, 3}), identity), 10.0, 1e-9);
  // Relative to an arbitrary rotation Q: RE(Q, Q·R10) = 10.
  const Eigen::Matrix3d base = rotation(71.0, {-0.4, 0.1, 0.9});
  EXPECT_NEAR(pare::eval::rotationErrorDeg(base, base * rotation(10.0, {0, 1, 0})), 10.0, 1e-9);
  EXPECT_NEAR(pare::eval::rotationErrorDeg(base, base), 0.0, 1e-5);
  // (tr - 1)/2 reaches -1: the clamp keeps acos defined.
  EXPECT_NEAR(pare::eval::rotationErrorDeg(identity, rotation(180.0, {0, 0, 1})), 180.0, 1e-5);
  EXPECT_NEAR(pare::eval::rotationErrorDeg(identity, rotation(135.0, {1, 1, 0})), 135.0, 1e-9);
}

void TstMetrics::translationErrorIsTheDistance() {
  QCOMPARE(pare::eval::translationError({0, 0, 0}, {3, 4, 0}), 5.0);
  QCOMPARE(pare::eval::translationError({1, 2, 3}, {1, 2, 3.5}), 0.5);
  QCOMPARE(pare::eval::translationError({1, 1, 1}, {1, 1, 1}), 0.0);
}

void TstMetrics::evaluatePairThresholds() {
  const MetricsConfig config;
  // Right-multiplying by a rotation keeps the translation: RE 10, TE 0.
  auto m = pare::eval::evaluatePair(kTgt, kTgt * pose(10.0, {0, 0, 1}, {0, 0, 0}), config, nullptr,
                                    nullptr);
  QVERIFY(m.ran);
  EXPECT_NEAR(m.re, 10.0, 1e-9);
  EXPECT_NEAR(m.te, 0.0, 1e-12);
  QVERIFY(m.transformOk);
  QVERIFY(!m.rmse.has_value());  // neither gt.info nor points
  QVERIFY(!m.rmseOk);
  QVERIFY(!m.ir.has_value());  // the caller's job

  // Left-multiplying by a translation: RE 0, TE 0.2.
  m = pare::eval::evaluatePair(kTgt, pose(0.0, {0, 0, 1}, {0.2, 0, 0}) * kTgt, config, nullptr,
                               nullptr);
  EXPECT_NEAR(m.re, 0.0, 1e-5);
  EXPECT_NEAR(m.te, 0.2, 1e-12);
  QVERIFY(m.transformOk);

  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  m = pare::eval::evaluatePair(identity, pose(0.0, {0, 0, 1}, {0.3, 0, 0}), config, nullptr,
                               nullptr);
  QCOMPARE(m.te, 0.3);
  QVERIFY(!m.transformOk);  // TE < 0.3 is strict
  m = pare::eval::evaluatePair(identity, pose(14.9, {1, 0, 0}, {0, 0, 0}), config, nullptr,
                               nullptr);
  QVERIFY(m.transformOk);
  m = pare::eval::evaluatePair(identity, pose(15.1, {1, 0, 0}, {0, 0, 0}), config, nullptr,
                               nullptr);
  QVERIFY(!m.transformOk);
  MetricsConfig kitti;
  kitti.reThresholdDeg = 5.0;
  kitti.teThreshold = 2.0;
  m = pare::eval::evaluatePair(identity, pose(4.0, {1, 0, 0}, {1.5, 0, 0}), kitti, nullptr,
                               nullptr);
  QVERIFY(m.transformOk);
}

void TstMetrics::infoErrorDiagonal() {
  // Σ = diag(100, 100, 100, 400, 400, 400). ΔT = T_gt⁻¹·T_est = [R_x(θ) | (0.03, 0.04, 0)] with
  // θ = 2·asin(0.05) ≈ 5.732°, so q = (w, x, y, z) = (√(1 − 0.05²), 0.05, 0, 0) and
  // e = (0.03, 0.04, 0, 0.05, 0, 0):
  //   eᵀΣe = 100·(0.03² + 0.04²) + 400·0.05² = 0.25 + 1 = 1.25;  / Σ00 = 0.0125  (rmse 0.1118 m).
  InfoMatrix info = InfoMatrix::Zero();
  info.diagonal() << 100, 100, 100, 400, 400, 400;
  const double theta = 2.0 * std::asin(0.05) * 180.0 / kPi;
  const Eigen::Isometry3d delta = pose(theta, {1, 0, 0}, {0.03, 0.04, 0.0});
  const Eigen::Isometry3d estimate = kTgt * delta;
  EXPECT_NEAR(pare::eval::infoMatrixError(kTgt, estimate, info), 0.0125, 1e-12);
  // The other order (T_est·T_gt⁻¹) would give another value: ΔT must be T_gt⁻¹·T_est.
  const Eigen::Isometry3d wrong = estimate * kTgt.inverse();
  QVERIFY(
      !near(pare::eval::infoMatrixError(Eigen::Isometry3d::Identity(), wrong, info), 0.0125, 1e-4));

  const auto m = pare::eval::evaluatePair(kTgt, estimate, MetricsConfig{}, &info, nullptr);
  QVERIFY(m.rmse.has_value());
  EXPECT_NEAR(*m.rmse, std::sqrt(0.0125), 1e-12);
  QVERIFY(m.rmseOk);  // 0.0125 < 0.2² = 0.04
  // Twice the translation and the angle: e = (0.06, 0.08, 0, ~0.1, 0, 0) → ≈ 0.05 > 0.04.
  const Eigen::Isometry3d far = kTgt * pose(2 * theta, {1, 0, 0}, {0.06, 0.08, 0.0});
  const auto bad = pare::eval::evaluatePair(kTgt, far, MetricsConfig{}, &info, nullptr);
  QVERIFY(!bad.rmseOk);
  QVERIFY(*bad.rmse > 0.2);
}

void TstMetrics::infoErrorFullSymmetricAndQuaternionSign() {
  // A full symmetric Σ coupling t_x with q_z (entries (0,5) = (5,0) = 1), positive definite:
  //   Σ = [4 0 0 0 0 1; 0 4 0 0 0 0; 0 0 4 0 0 0; 0 0 0 2 0 0; 0 0 0 0 2 0; 1 0 0 0 0 2].
  // ΔT = [R_z(−150°) | (0.1, 0, 0)]. Its unit quaternion with w ≥ 0 is (cos 75°, 0, 0, −sin 75°)
  // (Eigen's matrix→quaternion returns the other sign here: w = −cos 75°).
  // e = (0.1, 0, 0, 0, 0, −s) with s = sin 75° = (√6 + √2)/4, s² = (2 + √3)/4:
  //   eᵀΣe = 4·0.1² + 2·s² + 2·1·0.1·(−s) = 0.04 + 1.8660254 − 0.1931852 = 1.7128402
  //   / Σ00 = 4  →  0.42821006.   (With the wrong sign, +s: (0.04 + 1.8660254 + 0.1931852)/4 =
  //   0.5248.)
  InfoMatrix info = InfoMatrix::Zero();
  info.diagonal() << 4, 4, 4, 2, 2, 2;
  info(0, 5) = info(5, 0) = 1.0;
  const double s = (std::sqrt(6.0) + std::sqrt(2.0)) / 4.0;
  const double expected = (0.04 + 2.0 * s * s - 0.2 * s) / 4.0;
  EXPECT_NEAR(expected, 0.42821005963165624, 1e-15);
  const Eigen::Isometry3d delta = pose(-150.0, {0, 0, 1}, {0.1, 0.0, 0.0});
  EXPECT_NEAR(pare::eval::infoMatrixError(kTgt, kTgt * delta, info), expected, 1e-12);
  // The same rotation written as +210°.
  const Eigen::Isometry3d same = pose(210.0, {0, 0, 1}, {0.1, 0.0, 0.0});
  EXPECT_NEAR(pare::eval::infoMatrixError(kTgt, kTgt * same, info), expected, 1e-12);
  // Identity estimate error: zero.
  EXPECT_NEAR(pare::eval::infoMatrixError(kTgt, kTgt, info), 0.0, 1e-20);
}

void TstMetrics::infoErrorOnRealGtInfoIsSquaredTranslation() {
  // In the 3DMatch gt.info the translation block is Σ00·I (5000 correspondences), so a pure
  // translation error d in the source frame gives eᵀΣe/Σ00 = |d|² exactly: here 0.1² + 0.05² +
  // 0.02² = 0.0129 (rmse 0.1136 m).
  const char* const scene = "3dmatch-benchmark-meta/3DMatch/7-scenes-redkitchen";
  PARE_REQUIRE_SHARED(scene);
  const auto sceneData = pare::eval::readBenchmarkScene(pare::test::sharedDir() / scene);
  const auto& gt = sceneData.gtLog[0];
  const InfoMatrix& info = sceneData.gtInfo.at({gt.id0, gt.id1});
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() << 0.1, -0.05, 0.02;
  // gt.log rotations are orthonormal to ~1e-8 only: allow that in ΔR.
  EXPECT_NEAR(pare::eval::infoMatrixError(gt.T_target_source, gt.T_target_source * shift, info),
              0.0129, 1e-7);
  shift.translation() << 0.15, 0, 0;
  auto m = pare::eval::evaluatePair(gt.T_target_source, gt.T_target_source * shift, MetricsConfig{},
                                    &info, nullptr);
  EXPECT_NEAR(*m.rmse, 0.15, 1e-6);
  QVERIFY(m.rmseOk);
  shift.translation() << 0, 0.25, 0;
  m = pare::eval::evaluatePair(gt.T_target_source, gt.T_target_source * shift, MetricsConfig{},
                               &info, nullptr);
  EXPECT_NEAR(*m.rmse, 0.25, 1e-6);
  QVERIFY(!m.rmseOk);
}

void TstMetrics::infoErrorRejectsBadMatrix() {
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  QVERIFY_THROWS_EXCEPTION(pare::InvalidInput, (void)pare::eval::infoMatrixError(
                                                   identity, identity, InfoMatrix::Zero()));
  InfoMatrix nan = InfoMatrix::Identity();
  nan(2, 3) = std::numeric_limits<double>::quiet_NaN();
  QVERIFY_THROWS_EXCEPTION(pare::InvalidInput,
                           (void)pare::eval::infoMatrixError(identity, identity, nan));
}

void TstMetrics::explicitRmse() {
  // T_gt = I, T_est = R_z(90°): (1,0,0)→(0,1,0): |Δ|² = 2; (0,1,0)→(−1,0,0): 2; (0,0,1) and the
  // origin stay: 0, 0. Mean 1 → RMSE 1.
  const std::vector<Eigen::Vector3f> pts{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}};
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  EXPECT_NEAR(pare::eval::transformRmse(pts, identity, pose(90.0, {0, 0, 1}, {0, 0, 0})), 1.0,
              1e-12);
  // A source-frame shift of 0.1 m moves every point by 0.1 m, whatever T_gt is.
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() << 0, 0.1, 0;
  EXPECT_NEAR(pare::eval::transformRmse(pts, kTgt, kTgt * shift), 0.1, 1e-12);
  QVERIFY_THROWS_EXCEPTION(pare::InvalidInput,
                           (void)pare::eval::transformRmse({}, identity, identity));

  // evaluatePair: points give the explicit RMSE; gt.info, when given, wins.
  const MetricsConfig config;
  auto m = pare::eval::evaluatePair(kTgt, kTgt * shift, config, nullptr, &pts);
  EXPECT_NEAR(*m.rmse, 0.1, 1e-12);
  QVERIFY(m.rmseOk);
  // Σ = diag(50, 200, 50, 50, 50, 50), shift (0, 0.3, 0): error = 200·0.09/50 = 0.36 → rmse 0.6,
  // where the explicit RMSE would be 0.3.
  InfoMatrix info = InfoMatrix::Identity() * 50.0;
  info(1, 1) = 200.0;
  shift.translation() << 0, 0.3, 0;
  EXPECT_NEAR(pare::eval::transformRmse(pts, kTgt, kTgt * shift), 0.3, 1e-12);
  m = pare::eval::evaluatePair(kTgt, kTgt * shift, config, &info, &pts);
  EXPECT_NEAR(*m.rmse, 0.6, 1e-12);
  QVERIFY(!m.rmseOk);
  const std::vector<Eigen::Vector3f> none;
  m = pare::eval::evaluatePair(kTgt, kTgt * shift, config, nullptr, &none);
  QVERIFY(!m.rmse.has_value());
}

void TstMetrics::inlierRatioOfHandMadeSet() {
  // T_gt = [R_z(90°) | (1, 0, 0)]; target_i = T_gt·source_i + offset_i with |offset| =
  // 0, 0.05, 0.0992, 0.3, 0.11, 0.173: within 0.1 m → 3 of 6 = 0.5; within 0.2 m → 5 of 6.
  const Eigen::Isometry3d gt = pose(90.0, {0, 0, 1}, {1, 0, 0});
  std::vector<Eigen::Vector3f> src{{0, 0, 0}, {1, 0, 0}, {0, 1, 0},
                                   {1, 1, 1}, {2, 0, 0}, {0, 0, 3}};
  const std::vector<Eigen::Vector3d> offsets{{0, 0, 0},   {0.05, 0, 0}, {0, 0.06, 0.079},
                                             {0.3, 0, 0}, {0, 0, 0.11}, {0.1, 0.1, 0.1}};
  std::vector<Eigen::Vector3f> tgt;
  for (std::size_t i = 0; i < src.size(); ++i) {
    tgt.push_back((gt * src[i].cast<double>() + offsets[i]).cast<float>());
  }
  // (0,1,0) → (0,0,0), plus its offset.
  QVERIFY((tgt[2] - Eigen::Vector3f(0.0f, 0.06f, 0.079f)).norm() < 1e-6f);
  QCOMPARE(pare::eval::inlierRatio(src, tgt, gt, 0.1), 0.5);
  QCOMPARE(pare::eval::inlierRatio(src, tgt, gt, 0.2), 5.0 / 6.0);
  QCOMPARE(pare::eval::inlierRatio(src, tgt, Eigen::Isometry3d::Identity(), 0.1), 0.0);
  QCOMPARE(pare::eval::inlierRatio({}, {}, gt, 0.1), 0.0);
  src.pop_back();
  QVERIFY_THROWS_EXCEPTION(pare::InvalidInput, (void)pare::eval::inlierRatio(src, tgt, gt, 0.1));
}

void TstMetrics::fmrCountsTheBoundary() {
  // 1 inlier in 20 correspondences: IR = 1/20 = 0.05 (the same double as the literal) and
  // FMR counts it (IR >= 0.05, not >).
  std::vector<Eigen::Vector3f> src(20, Eigen::Vector3f(1, 2, 3));
  std::vector<Eigen::Vector3f> tgt(20, Eigen::Vector3f(5, 5, 5));
  tgt[7] = src[7];
  const double ir = pare::eval::inlierRatio(src, tgt, Eigen::Isometry3d::Identity(), 0.1);
  QVERIFY(ir == 0.05);
  std::vector<PairMetrics> pairs(2);
  pairs[0].ran = pairs[1].ran = true;
  pairs[0].ir = ir;
  pairs[1].ir = std::nextafter(0.05, 0.0);  // just below
  const auto s = pare::eval::summarize(pairs, MetricsConfig{});
  QVERIFY(s.hasIr);
  QCOMPARE(s.fmrPair, 0.5);
  QCOMPARE(s.fmrScene, 0.5);  // one common scene ""
}

void TstMetrics::summarizeAveragesPairsAndScenes() {
  // Scene A has 2 pairs, scene B 5 (B3 did not run: a failure everywhere, IR 0). By hand:
  //  TR:  ok = A1 A2 B1 B4 → pair 4/7 = 0.5714; scene (A 2/2 + B 2/5)/2 = (1 + 0.4)/2 = 0.7
  //  RR:  recall pairs A1 B1 B2 B3 B4; ok A1 B1 → pair 2/5 = 0.4; scene (1/1 + 1/4)/2 = 0.625
  //  IR:  A (0.5 + 0.06)/2 = 0.28; B (0.05 + 0.01 + 0 + 0.2 + 0.3)/5 = 0.112
  //       pair 1.12/7 = 0.16; scene (0.28 + 0.112)/2 = 0.196
  //  FMR: IR >= 0.05: A1 A2 B1 (=0.05) B4 B5 → pair 5/7 = 0.7143; scene (2/2 + 3/5)/2 = 0.8
  //  mean RE/TE over TR-ok pairs: (2 + 10 + 4 + 6)/4 = 5.5; (0.05 + 0.25 + 0.1 + 0.2)/4 = 0.15
  const auto s = pare::eval::summarize(twoScenes(), MetricsConfig{});
  QCOMPARE(s.numPairs, 7);
  QCOMPARE(s.numRecallPairs, 5);
  QCOMPARE(s.numTransformOk, 4);
  QCOMPARE(s.numRmseOk, 2);
  QVERIFY(s.hasRmse);
  QVERIFY(s.hasIr);
  EXPECT_NEAR(s.trPair, 4.0 / 7.0, 1e-15);
  EXPECT_NEAR(s.trScene, 0.7, 1e-15);
  EXPECT_NEAR(s.rrPair, 0.4, 1e-15);
  EXPECT_NEAR(s.rrScene, 0.625, 1e-15);
  EXPECT_NEAR(s.irPair, 0.16, 1e-15);
  EXPECT_NEAR(s.irScene, 0.196, 1e-15);
  EXPECT_NEAR(s.fmrPair, 5.0 / 7.0, 1e-15);
  EXPECT_NEAR(s.fmrScene, 0.8, 1e-15);
  EXPECT_NEAR(s.meanReOk, 5.5, 1e-15);
  EXPECT_NEAR(s.meanTeOk, 0.15, 1e-15);
}

void TstMetrics::summarizeHonoursCountsForRecall() {
  // A2 (rmse failed) and B5 (rmse ok) are adjacent-fragment pairs. Counting them anyway would
  // give pair 3/7 = 0.4286 and scene (1/2 + 2/5)/2 = 0.45 instead of 0.4 and 0.625.
  auto pairs = twoScenes();
  for (auto& p : pairs) p.countsForRecall = true;
  const auto all = pare::eval::summarize(pairs, MetricsConfig{});
  QCOMPARE(all.numRecallPairs, 7);
  QCOMPARE(all.numRmseOk, 3);
  EXPECT_NEAR(all.rrPair, 3.0 / 7.0, 1e-15);
  EXPECT_NEAR(all.rrScene, 0.45, 1e-15);
  const auto filtered = pare::eval::summarize(twoScenes(), MetricsConfig{});
  EXPECT_NEAR(filtered.rrPair, 0.4, 1e-15);
  // TR, IR and FMR use every pair either way.
  QCOMPARE(filtered.trPair, all.trPair);
  QCOMPARE(filtered.fmrScene, all.fmrScene);
  // A failed pair that did not run stays a failure even if its flags say otherwise.
  pairs = twoScenes();
  pairs[4].transformOk = pairs[4].rmseOk = true;  // B3, ran == false
  const auto s = pare::eval::summarize(pairs, MetricsConfig{});
  QCOMPARE(s.numTransformOk, 4);
  QCOMPARE(s.numRmseOk, 2);
}

void TstMetrics::summarizeMediansWithEvenCounts() {
  // Six pairs ran (B3 did not). RE 2 4 6 8 10 30 → (6 + 8)/2 = 7; TE 0.05 0.1 0.2 0.25 0.35 1 →
  // (0.2 + 0.25)/2 = 0.225; seconds 1..6 → 3.5.
  const auto s = pare::eval::summarize(twoScenes(), MetricsConfig{});
  EXPECT_NEAR(s.medianRe, 7.0, 1e-15);
  EXPECT_NEAR(s.medianTe, 0.225, 1e-15);
  EXPECT_NEAR(s.medianSeconds, 3.5, 1e-15);
  // Four unsorted values: 4 1 3 2 → 2.5; one value → itself.
  std::vector<PairMetrics> four(4);
  const double re[] = {4, 1, 3, 2};
  for (int i = 0; i < 4; ++i) {
    four[static_cast<std::size_t>(i)].ran = true;
    four[static_cast<std::size_t>(i)].re = re[i];
  }
  QCOMPARE(pare::eval::summarize(four, MetricsConfig{}).medianRe, 2.5);
  four.resize(1);
  QCOMPARE(pare::eval::summarize(four, MetricsConfig{}).medianRe, 4.0);
}

void TstMetrics::summarizeWithoutRmseOrIr() {
  // An engine without correspondences and no gt.info: TR is known, RR/IR/FMR are NaN.
  std::vector<PairMetrics> pairs(3);
  for (auto& p : pairs) p.ran = true;
  pairs[0].transformOk = true;
  const auto s = pare::eval::summarize(pairs, MetricsConfig{});
  QVERIFY(!s.hasRmse);
  QVERIFY(!s.hasIr);
  EXPECT_NEAR(s.trPair, 1.0 / 3.0, 1e-15);
  QVERIFY(std::isnan(s.rrPair) && std::isnan(s.rrScene));
  QVERIFY(std::isnan(s.irPair) && std::isnan(s.fmrScene));
  const auto empty = pare::eval::summarize({}, MetricsConfig{});
  QCOMPARE(empty.numPairs, 0);
  QVERIFY(std::isnan(empty.trPair) && std::isnan(empty.medianRe) && std::isnan(empty.meanReOk));
}

QTEST_APPLESS_MAIN(TstMetrics)
#include "tst_metrics.moc"
