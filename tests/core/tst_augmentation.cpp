// 3DMatch training augmentation (parenet-spec.md §2.1, §7.2, §7.4, §7.5): rotations, point limit,
// noise, RandomCrop, overlap, determinism and input checks.
#include <pare/error.hpp>
#include <pare/geometry/kdtree.hpp>
#include <pare/train/augmentation.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "test_support.hpp"

using namespace pare;
using namespace pare::train;

namespace {

/// ref random; src = T⁻¹ ref point by point, so src[i] ↔ ref[i] exactly (up to float rounding).
TrainingSample exactPair(std::size_t n, std::uint32_t seed) {
  TrainingSample s;
  s.ref = test::uniformPoints(n, seed, 0.0f, 1.0f);
  s.T_ref_src = test::knownTransform();
  const Eigen::Isometry3d inv = s.T_ref_src.inverse();
  for (const auto& p : s.ref) s.src.push_back((inv * p.cast<double>()).cast<float>());
  return s;
}

/// Points (x, 0, 0), x = i / (n - 1).
std::vector<Eigen::Vector3f> lineX(std::size_t n) {
  std::vector<Eigen::Vector3f> pts;
  for (std::size_t i = 0; i < n; ++i) {
    pts.push_back({static_cast<float>(static_cast<double>(i) / static_cast<double>(n - 1)), 0, 0});
  }
  return pts;
}

Eigen::Matrix3d rotX(double c) {
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c);
  return R;
}
Eigen::Matrix3d rotY(double b) {
  Eigen::Matrix3d R;
  R << std::cos(b), 0, std::sin(b), 0, 1, 0, -std::sin(b), 0, std::cos(b);
  return R;
}
Eigen::Matrix3d rotZ(double a) {
  Eigen::Matrix3d R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}

/// The documented uniform of the header: (rng() >> 11) * 2^-53.
double docUniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double maxAbs(const Eigen::Matrix3d& M) { return M.cwiseAbs().maxCoeff(); }

void verifyProperRotation(const Eigen::Matrix3d& R) {
  QVERIFY2(maxAbs(R.transpose() * R - Eigen::Matrix3d::Identity()) < 1e-12, "not orthonormal");
  QVERIFY2(std::abs(R.determinant() - 1.0) < 1e-12, "det != +1");
}

/// Fraction of ref points with a transformed src point closer than @p tol.
double exactMatchFraction(const TrainingSample& s, double tol) {
  std::vector<Eigen::Vector3f> moved;
  for (const auto& p : s.src) moved.push_back((s.T_ref_src * p.cast<double>()).cast<float>());
  const KdTree tree(moved);
  std::size_t hits = 0;
  for (const auto& p : s.ref) hits += tree.nearest(p).second < tol * tol ? 1 : 0;
  return static_cast<double>(hits) / static_cast<double>(s.ref.size());
}

AugmentConfig quietConfig() {  // nothing random but what a test switches on
  AugmentConfig c;
  c.pointLimit = 0;
  c.noiseWidth = 0.0;
  c.rotate = false;
  c.crop = false;
  return c;
}

}  // namespace

class TestAugmentation : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void eulerZYXMatchesHandBuiltMatrices();
  void rotationsAreProperAndFollowTheStream();
  void pointLimitIndicesAreAUniformSubset();
  void percentileMatchesNumpyLinear();
  void cropCutsTheSlabRicherInOverlap();
  void overlapRatioAndMasksOnKnownCase();
  void rotationKeepsTheSampleAligned();
  void croppedSampleStaysAligned();
  void noiseIsBoundedByHalfWidth();
  void cropKeepsSeventyPercentAndRespectsStoredOverlap();
  void pointLimitKeepsMasksAligned();
  void lowOverlapAfterCropIsRejected();
  void deterministicForASeed();
  void rejectsBadInput();
};

void TestAugmentation::eulerZYXMatchesHandBuiltMatrices() {
  const double h = M_PI / 2;
  Eigen::Matrix3d Rz, Ry, Rx, Ryz;
  Rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  Ry << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  Rx << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  Ryz << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // R_y(90°) R_z(90°), multiplied out by hand
  QVERIFY(maxAbs(eulerZYX(h, 0, 0) - Rz) < 1e-15);
  QVERIFY(maxAbs(eulerZYX(0, h, 0) - Ry) < 1e-15);
  QVERIFY(maxAbs(eulerZYX(0, 0, h) - Rx) < 1e-15);
  QVERIFY(maxAbs(eulerZYX(h, h, 0) - Ryz) < 1e-15);
  QVERIFY(maxAbs(eulerZYX(h, h, 0) - Rz * Ry) > 0.5);  // the order matters
  const double a = 0.3, b = -1.1, c = 2.4;
  QVERIFY(maxAbs(eulerZYX(a, b, c) - rotX(c) * rotY(b) * rotZ(a)) < 1e-14);
  // Extrinsic z first: the z axis is moved by R_z only through the later R_y, R_x.
  const Eigen::Vector3d p(0.2, -0.5, 0.9);
  const Eigen::Vector3d stepwise = rotX(c) * (rotY(b) * (rotZ(a) * p));
  QVERIFY((eulerZYX(a, b, c) * p - stepwise).norm() < 1e-14);
}

void TestAugmentation::rotationsAreProperAndFollowTheStream() {
  std::mt19937_64 rng(11);
  double largest = 0.0;
  for (int i = 0; i < 200; ++i) {
    std::mt19937_64 replay = rng;
    const Eigen::Matrix3d R = randomTrainingRotation(rng);
    verifyProperRotation(R);
    const double a = docUniform(replay) * 2 * M_PI, b = docUniform(replay) * 2 * M_PI,
                 c = docUniform(replay) * 2 * M_PI;
    QVERIFY(maxAbs(R - eulerZYX(a, b, c)) < 1e-15);
    QVERIFY(replay == rng);  // exactly three draws
    largest = std::max(largest, std::acos(std::clamp((R.trace() - 1) / 2, -1.0, 1.0)));
  }
  QVERIFY2(largest > 0.9 * M_PI, "training rotations should reach large angles");

  for (int i = 0; i < 200; ++i) {
    std::mt19937_64 replay = rng;
    const Eigen::Matrix3d R = rotatedBenchmarkRotation(rng);
    verifyProperRotation(R);
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = docUniform(replay) - 0.5;
    const Eigen::Vector3d axis = v.normalized() + Eigen::Vector3d::Constant(1e-8);
    const double theta = M_PI * docUniform(replay);
    const Eigen::Vector3d e = axis * theta;
    QVERIFY(maxAbs(R - eulerZYX(e[0], e[1], e[2])) < 1e-14);
    if (i == 0) {  // the quirk: not the axis-angle rotation of the same numbers
      const Eigen::Matrix3d axisAngle = Eigen::AngleAxisd(theta, v.normalized()).toRotationMatrix();
      QVERIFY(theta < 0.2 || maxAbs(R - axisAngle) > 1e-3);
    }
  }
}

void TestAugmentation::pointLimitIndicesAreAUniformSubset() {
  std::mt19937_64 rng(5);
  const std::mt19937_64 before = rng;
  const auto all = pointLimitIndices(20, 30, rng);
  QCOMPARE(all.size(), std::size_t{20});
  for (std::size_t i = 0; i < all.size(); ++i) QCOMPARE(all[i], i);
  QVERIFY2(rng == before, "no draw when nothing is removed");
  QCOMPARE(pointLimitIndices(20, 0, rng).size(), std::size_t{20});

  const auto some = pointLimitIndices(1000, 500, rng);
  QCOMPARE(some.size(), std::size_t{500});
  QCOMPARE(std::set<std::size_t>(some.begin(), some.end()).size(), std::size_t{500});
  QVERIFY(*std::max_element(some.begin(), some.end()) < 1000);
  QVERIFY2(!std::is_sorted(some.begin(), some.end()), "draw order, like permutation(n)[:limit]");

  // Each of 10 indices kept with probability 3/10: 9000 of 30000 trials, sigma about 79.
  std::vector<int> count(10, 0);
  for (int trial = 0; trial < 30000; ++trial) {
    for (const std::size_t i : pointLimitIndices(10, 3, rng)) ++count[i];
  }
  for (std::size_t i = 0; i < count.size(); ++i) {
    QVERIFY2(std::abs(count[i] - 9000) < 400,
             qPrintable(QString("index %1 kept %2 times").arg(i).arg(count[i])));
  }
}

void TestAugmentation::percentileMatchesNumpyLinear() {
  // np.percentile([4, 1, 3, 2], q) = 1.9 (q=30), 3.1 (q=70), 1 (0), 4 (100), 2.5 (50).
  const std::vector<double> v{4, 1, 3, 2};
  QVERIFY(std::abs(percentileLinear(v, 30) - 1.9) < 1e-12);
  QVERIFY(std::abs(percentileLinear(v, 70) - 3.1) < 1e-12);
  QCOMPARE(percentileLinear(v, 0), 1.0);
  QCOMPARE(percentileLinear(v, 100), 4.0);
  QCOMPARE(percentileLinear(v, 50), 2.5);
  QCOMPARE(percentileLinear({5.0}, 30), 5.0);
  QVERIFY(std::abs(percentileLinear({0.0, 10.0, 10.0}, 25) - 5.0) < 1e-12);
}

void TestAugmentation::cropCutsTheSlabRicherInOverlap() {
  // 100 points x = 0..99; P30 = 29.7, P70 = 69.3: A = x >= 30 (70 points), B = x <= 69 (70).
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 100; ++i) pts.push_back({static_cast<float>(i), 0, 0});
  std::vector<std::uint8_t> highOverlap(100, 0), lowOverlap(100, 0);
  for (int i = 80; i < 100; ++i) highOverlap[static_cast<std::size_t>(i)] = 1;
  for (int i = 0; i < 20; ++i) lowOverlap[static_cast<std::size_t>(i)] = 1;
  std::vector<std::size_t> low(70), high(70);
  for (std::size_t i = 0; i < 70; ++i) {
    low[i] = i;
    high[i] = 30 + i;
  }
  const Eigen::Vector3d ux(1, 0, 0);
  // Overlap at high x: A holds 20 overlap points, B none -> B is kept, the rich side is cut.
  QVERIFY(cropAlongDirection(pts, highOverlap, ux, 0.7) == low);
  QVERIFY(cropAlongDirection(pts, highOverlap, -ux, 0.7) == low);  // same cut from the other side
  QVERIFY(cropAlongDirection(pts, lowOverlap, ux, 0.7) == high);
  QVERIFY(cropAlongDirection(pts, lowOverlap, 2.5 * ux, 0.7) == high);  // length is irrelevant
  // Tie (no overlap anywhere): B, the low-δ side.
  QVERIFY(cropAlongDirection(pts, std::vector<std::uint8_t>(100, 0), ux, 0.7) == low);
  QVERIFY(cropAlongDirection(pts, std::vector<std::uint8_t>(100, 0), -ux, 0.7) == high);
}

void TestAugmentation::overlapRatioAndMasksOnKnownCase() {
  // A 1 m line; src is the same line, mapped by +0.5 m in x: ref x >= 0.5 is covered exactly.
  TrainingSample s;
  s.ref = lineX(101);
  s.src = lineX(101);
  s.T_ref_src.translation() = Eigen::Vector3d(0.5, 0, 0);
  const double r = overlapRatio(s, 0.003);
  QVERIFY2(std::abs(r - 51.0 / 101.0) < 1e-12, qPrintable(QString::number(r)));
  const OverlapMasks m = computeOverlapMasks(s, 0.003);
  QCOMPARE(m.ref.size(), std::size_t{101});
  QCOMPARE(m.src.size(), std::size_t{101});
  for (std::size_t i = 0; i < 101; ++i) {
    QCOMPARE(m.ref[i] != 0, i >= 50);  // ref x in [0.5, 1]
    QCOMPARE(m.src[i] != 0, i <= 50);  // src x in [0, 0.5] lands on ref [0.5, 1]
  }
  // Strictly within the radius, as the reference's `distance < radius`.
  TrainingSample pair;
  pair.ref = {{0, 0, 0}};
  pair.src = {{0.5f, 0, 0}};
  QCOMPARE(overlapRatio(pair, 0.5), 0.0);
  QCOMPARE(overlapRatio(pair, 0.5001), 1.0);
  QCOMPARE(computeOverlapMasks(pair, 0.5).ref.front(), std::uint8_t{0});
}

void TestAugmentation::rotationKeepsTheSampleAligned() {
  const TrainingSample stored = exactPair(500, 3);
  AugmentConfig c = quietConfig();
  c.rotate = true;
  int refRotated = 0, srcRotated = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    std::mt19937_64 rng(seed);
    const auto out = augmentSample(stored, {}, 0.9, c, rng);
    QVERIFY(out.has_value());
    QCOMPARE(out->ref.size(), stored.ref.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < out->ref.size(); ++i) {
      const Eigen::Vector3d moved = out->T_ref_src * out->src[i].cast<double>();
      worst = std::max(worst, (moved - out->ref[i].cast<double>()).norm());
    }
    QVERIFY2(worst < 1e-5, qPrintable(QString("misaligned by %1 m").arg(worst)));
    QVERIFY(test::rotationErrorDeg(out->T_ref_src, stored.T_ref_src) > 0.1);
    const bool refSame = out->ref == stored.ref, srcSame = out->src == stored.src;
    QVERIFY2(refSame != srcSame, "exactly one cloud is rotated");
    refRotated += srcSame ? 1 : 0;
    srcRotated += refSame ? 1 : 0;
  }
  QVERIFY2(refRotated > 0 && srcRotated > 0, "both sides get rotated over 16 seeds");
}

void TestAugmentation::croppedSampleStaysAligned() {
  const TrainingSample stored = exactPair(2000, 4);
  const OverlapMasks masks = computeOverlapMasks(stored, 0.1);
  AugmentConfig c;  // defaults: rotate and crop
  c.noiseWidth = 0.0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    std::mt19937_64 rng(seed);
    const auto out = augmentSample(stored, masks, 0.9, c, rng);
    QVERIFY(out.has_value());
    // Both crops keep 70 %; the surviving ref points find their exact partner under the new T.
    const double f = exactMatchFraction(*out, 1e-4);
    QVERIFY2(f > 0.4, qPrintable(QString("seed %1: exact matches %2").arg(seed).arg(f)));
    TrainingSample stale = *out;
    stale.T_ref_src = stored.T_ref_src;  // the un-updated transform no longer aligns
    QVERIFY(exactMatchFraction(stale, 1e-4) < 0.01);
  }
}

void TestAugmentation::noiseIsBoundedByHalfWidth() {
  const TrainingSample stored = exactPair(2000, 5);
  AugmentConfig c = quietConfig();
  c.noiseWidth = 0.01;
  std::mt19937_64 rng(9);
  const auto out = augmentSample(stored, {}, 0.9, c, rng);
  QVERIFY(out.has_value());
  QVERIFY(out->T_ref_src.isApprox(stored.T_ref_src, 0.0));
  double largest = 0.0, sumAbs = 0.0, sum = 0.0;
  std::size_t count = 0;
  for (const auto* pair : {&out->ref, &out->src}) {
    const auto& before = pair == &out->ref ? stored.ref : stored.src;
    for (std::size_t i = 0; i < before.size(); ++i) {
      for (int a = 0; a < 3; ++a) {
        const double d = static_cast<double>((*pair)[i][a]) - static_cast<double>(before[i][a]);
        largest = std::max(largest, std::abs(d));
        sumAbs += std::abs(d);
        sum += d;
        ++count;
      }
    }
  }
  QVERIFY2(largest <= 0.005 + 1e-6, qPrintable(QString("noise %1 beyond ±0.005").arg(largest)));
  QVERIFY2(largest > 0.0049, "uniform noise should reach close to its bound");
  // Mean |d| of U(-w/2, w/2) is w/4 = 0.0025; the mean itself is 0 (12000 draws).
  QVERIFY(std::abs(sumAbs / static_cast<double>(count) - 0.0025) < 1e-4);
  QVERIFY(std::abs(sum / static_cast<double>(count)) < 1e-4);
}

void TestAugmentation::cropKeepsSeventyPercentAndRespectsStoredOverlap() {
  const TrainingSample stored = exactPair(1000, 6);
  const OverlapMasks masks = computeOverlapMasks(stored, 0.1);
  AugmentConfig c = quietConfig();
  c.crop = true;
  std::mt19937_64 rng(2);
  const auto cropped = augmentSample(stored, masks, 0.31, c, rng);
  QVERIFY(cropped.has_value());
  QCOMPARE(cropped->ref.size(), std::size_t{700});  // δ > P30 or δ < P70 of 1000 distinct values
  QCOMPARE(cropped->src.size(), std::size_t{700});
  const auto notCropped = augmentSample(stored, masks, 0.3, c, rng);  // needs overlap > 0.3
  QVERIFY(notCropped.has_value());
  QCOMPARE(notCropped->ref.size(), std::size_t{1000});
  QCOMPARE(notCropped->src.size(), std::size_t{1000});
}

void TestAugmentation::pointLimitKeepsMasksAligned() {
  // A line along x; overlap flagged at x > 0.5. The crop must cut the overlap-rich high-x side
  // of the limited cloud, which works only if the masks follow the kept indices.
  TrainingSample stored;
  stored.ref = lineX(2000);
  stored.src = lineX(2000);
  OverlapMasks masks;
  for (const auto& p : stored.ref) masks.ref.push_back(p.x() > 0.5f ? 1 : 0);
  masks.src = masks.ref;
  AugmentConfig c = quietConfig();
  c.pointLimit = 1000;
  c.crop = true;
  c.minOverlapAfterCrop = 0.0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    const auto out = augmentSample(stored, masks, 0.5, c, rng);
    QVERIFY(out.has_value());
    for (const auto* cloud : {&out->ref, &out->src}) {
      QCOMPARE(cloud->size(), std::size_t{700});
      float maxX = 0.0f;
      std::set<float> distinct;
      for (const auto& p : *cloud) {
        maxX = std::max(maxX, p.x());
        distinct.insert(p.x());
      }
      QCOMPARE(distinct.size(), cloud->size());  // a subset of the stored points, no repeats
      QVERIFY2(maxX < 0.8f, qPrintable(QString("seed %1 kept up to x=%2").arg(seed).arg(maxX)));
    }
  }
  c.crop = false;
  std::mt19937_64 rng(1);
  const auto limited = augmentSample(stored, masks, 0.5, c, rng);
  QCOMPARE(limited->ref.size(), std::size_t{1000});
  QCOMPARE(limited->src.size(), std::size_t{1000});
}

void TestAugmentation::lowOverlapAfterCropIsRejected() {
  // src is ref moved 1.05 m along x: at most about 5 % of ref overlaps, < 10 % after any crop.
  TrainingSample stored;
  stored.ref = test::uniformPoints(2000, 7, 0.0f, 1.0f);
  stored.src = stored.ref;
  stored.T_ref_src.translation() = Eigen::Vector3d(1.05, 0, 0);
  const OverlapMasks masks = computeOverlapMasks(stored, 0.1);
  AugmentConfig c;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    std::mt19937_64 rng(seed);
    QVERIFY(!augmentSample(stored, masks, 0.35, c, rng).has_value());
  }
  c.minOverlapAfterCrop = 0.0;  // the threshold is what rejects
  std::mt19937_64 rng(1);
  QVERIFY(augmentSample(stored, masks, 0.35, c, rng).has_value());
  // Without a crop there is no overlap test (the stored overlap gates it).
  c.minOverlapAfterCrop = 0.1;
  QVERIFY(augmentSample(stored, masks, 0.2, c, rng).has_value());
}

void TestAugmentation::deterministicForASeed() {
  const TrainingSample stored = exactPair(3000, 8);
  const OverlapMasks masks = computeOverlapMasks(stored, 0.1);
  AugmentConfig c;
  c.pointLimit = 2000;
  const auto run = [&](std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    return augmentSample(stored, masks, 0.9, c, rng);
  };
  const auto a = run(42), b = run(42), other = run(43);
  QVERIFY(a && b && other);
  QVERIFY(a->ref == b->ref);
  QVERIFY(a->src == b->src);
  QVERIFY(a->T_ref_src.isApprox(b->T_ref_src, 0.0));
  QCOMPARE(a->ref.size(), std::size_t{1400});  // 2000 limited, then 70 %
  QVERIFY(a->ref != other->ref);
  QVERIFY(!a->T_ref_src.isApprox(other->T_ref_src, 1e-6));
}

void TestAugmentation::rejectsBadInput() {
  const TrainingSample good = exactPair(50, 9);
  const OverlapMasks masks = computeOverlapMasks(good, 0.1);
  const AugmentConfig c;
  std::mt19937_64 rng(1);
  QVERIFY(validate(c).empty());

  TrainingSample noRef = good;
  noRef.ref.clear();
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)augmentSample(noRef, {}, 0.1, c, rng));
  TrainingSample noSrc = good;
  noSrc.src.clear();
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)augmentSample(noSrc, {}, 0.1, c, rng));

  OverlapMasks shortMask = masks;
  shortMask.src.pop_back();
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)augmentSample(good, shortMask, 0.9, c, rng));
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)augmentSample(good, shortMask, 0.1, c, rng));
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)augmentSample(good, {}, 0.9, c, rng));  // crop
  QVERIFY(augmentSample(good, {}, 0.2, c, rng).has_value());  // no crop: masks not needed

  TrainingSample nan = good;
  nan.src[3].y() = std::numeric_limits<float>::quiet_NaN();
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)augmentSample(nan, masks, 0.9, c, rng));
  TrainingSample scaled = good;
  scaled.T_ref_src.linear() *= 1.1;
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)augmentSample(scaled, masks, 0.9, c, rng));

  AugmentConfig bad = c;
  bad.cropKeepRatio = 0.0;
  bad.noiseWidth = -1.0;
  QCOMPARE(validate(bad).size(), std::size_t{2});
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)augmentSample(good, masks, 0.9, bad, rng));

  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)overlapRatio(noRef, 0.1));
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)overlapRatio(good, 0.0));
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)computeOverlapMasks(noSrc, 0.1));
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)computeOverlapMasks(good, -1.0));
  QVERIFY_THROWS_EXCEPTION(InvalidInput,
                           (void)cropAlongDirection(good.ref, shortMask.ref, {1, 0, 0}, 1.5));
  QVERIFY_THROWS_EXCEPTION(InvalidInput,
                           (void)cropAlongDirection(good.ref, shortMask.src, {1, 0, 0}, 0.7));
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)percentileLinear({}, 30));
  QVERIFY_THROWS_EXCEPTION(InvalidInput, (void)percentileLinear({1.0}, 101));
}

QTEST_APPLESS_MAIN(TestAugmentation)
#include "tst_augmentation.moc"
