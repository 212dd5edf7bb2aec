#include <pare/error.hpp>
#include <pare/eval/metrics.hpp>
#include <pare/eval/pose_clusters.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace pare::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

/// A running mean; NaN when empty.
struct Mean {
  double sum = 0.0;
  int count = 0;
  void add(double value) {
    sum += value;
    ++count;
  }
  [[nodiscard]] double value() const { return count > 0 ? sum / count : kNaN; }
};

/// The per-pair rates that are averaged over pairs and over scenes.
struct Rates {
  Mean tr;
  Mean rr;
  Mean ir;
  Mean fmr;
};

/// The mean over scenes of each scene's mean (scenes where the rate has no pairs are skipped).
double sceneMean(const std::map<std::string, Rates>& scenes, Mean Rates::*rate) {
  Mean overScenes;
  for (const auto& [name, rates] : scenes) {
    if ((rates.*rate).count > 0) overScenes.add((rates.*rate).value());
  }
  return overScenes.value();
}

double median(std::vector<double> values) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 == 1 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

/// Everything summarize() collects in one pass.
struct Accumulator {
  Rates all;
  std::map<std::string, Rates> scenes;
  Mean reOk;
  Mean teOk;
  std::vector<double> re;
  std::vector<double> te;
  std::vector<double> seconds;
};

void accumulate(const PairMetrics& p, const MetricsConfig& config, bool withIr, Accumulator& acc,
                MetricsSummary& s) {
  Rates& scene = acc.scenes[p.scene];
  const bool transformOk = p.ran && p.transformOk;
  acc.all.tr.add(transformOk ? 1.0 : 0.0);
  scene.tr.add(transformOk ? 1.0 : 0.0);
  if (transformOk) {
    ++s.numTransformOk;
    acc.reOk.add(p.re);
    acc.teOk.add(p.te);
  }
  if (p.countsForRecall) {
    ++s.numRecallPairs;
    const bool registered = p.ran && p.rmseOk;
    if (registered) ++s.numRmseOk;
    acc.all.rr.add(registered ? 1.0 : 0.0);
    scene.rr.add(registered ? 1.0 : 0.0);
  }
  if (withIr) {
    const double ir = p.ran && p.ir ? *p.ir : 0.0;
    const double matched = ir >= config.fmrThreshold ? 1.0 : 0.0;
    acc.all.ir.add(ir);
    scene.ir.add(ir);
    acc.all.fmr.add(matched);
    scene.fmr.add(matched);
  }
  if (p.ran) {
    acc.re.push_back(p.re);
    acc.te.push_back(p.te);
    acc.seconds.push_back(p.seconds);
  }
}

}  // namespace

double rotationErrorDeg(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const double c = ((R_a.transpose() * R_b).trace() - 1.0) / 2.0;
  return std::acos(std::clamp(c, -1.0, 1.0)) * kRadToDeg;
}

double translationError(const Eigen::Vector3d& t_a, const Eigen::Vector3d& t_b) {
  return (t_a - t_b).norm();
}

double inlierRatio(const std::vector<Eigen::Vector3f>& source,
                   const std::vector<Eigen::Vector3f>& target, const Eigen::Isometry3d& T_gt,
                   double radius) {
  if (source.size() != target.size()) {
    throw InvalidInput("inlierRatio: " + std::to_string(source.size()) + " source but " +
                       std::to_string(target.size()) + " target correspondence points");
  }
  if (source.empty()) return 0.0;
  std::size_t inliers = 0;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3d mapped = T_gt * source[i].cast<double>();
    if ((mapped - target[i].cast<double>()).norm() < radius) ++inliers;
  }
  return static_cast<double>(inliers) / static_cast<double>(source.size());
}

double infoMatrixError(const Eigen::Isometry3d& T_gt, const Eigen::Isometry3d& T_est,
                       const InfoMatrix& info) {
  if (!(info(0, 0) > 0.0) || !info.allFinite()) {
    throw InvalidInput("information matrix: entry (0,0) must be a positive correspondence count");
  }
  const Eigen::Isometry3d delta = T_gt.inverse() * T_est;
  Eigen::Quaterniond q(delta.linear());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // the unit quaternion with non-negative w
  Eigen::Matrix<double, 6, 1> e;
  e << delta.translation(), q.x(), q.y(), q.z();
  return e.dot(info * e) / info(0, 0);
}

double transformRmse(const std::vector<Eigen::Vector3f>& sourcePoints,
                     const Eigen::Isometry3d& T_gt, const Eigen::Isometry3d& T_est) {
  if (sourcePoints.empty()) throw InvalidInput("transformRmse: no source points");
  double sum = 0.0;
  for (const Eigen::Vector3f& p : sourcePoints) {
    const Eigen::Vector3d x = p.cast<double>();
    sum += (T_est * x - T_gt * x).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(sourcePoints.size()));
}

PairMetrics evaluatePair(const Eigen::Isometry3d& T_gt, const Eigen::Isometry3d& T_est,
                         const MetricsConfig& config, const InfoMatrix* info,
                         const std::vector<Eigen::Vector3f>* sourcePoints) {
  PairMetrics m;
  m.ran = true;
  m.re = rotationErrorDeg(T_est.linear(), T_gt.linear());
  m.te = translationError(T_est.translation(), T_gt.translation());
  m.transformOk = m.re < config.reThresholdDeg && m.te < config.teThreshold;
  if (info != nullptr) {
    const double error = infoMatrixError(T_gt, T_est, *info);
    m.rmse = std::sqrt(std::max(0.0, error));
    m.rmseOk = error < config.rmseThreshold * config.rmseThreshold;
  } else if (sourcePoints != nullptr && !sourcePoints->empty()) {
    m.rmse = transformRmse(*sourcePoints, T_gt, T_est);
    m.rmseOk = *m.rmse < config.rmseThreshold;
  }
  return m;
}

MetricsSummary summarize(const std::vector<PairMetrics>& all, const MetricsConfig& config) {
  MetricsSummary s;
  std::vector<PairMetrics> pairs;
  pairs.reserve(all.size());
  for (const PairMetrics& p : all) {
    if (p.hasGroundTruth) pairs.push_back(p);
  }
  s.numWithoutGroundTruth = static_cast<int>(all.size() - pairs.size());
  s.numPairs = static_cast<int>(pairs.size());
  s.hasIr = std::any_of(pairs.begin(), pairs.end(),
                        [](const PairMetrics& p) { return p.ran && p.ir.has_value(); });
  s.hasRmse = std::any_of(pairs.begin(), pairs.end(),
                          [](const PairMetrics& p) { return p.ran && p.rmse.has_value(); });
  Accumulator acc;
  for (const PairMetrics& p : pairs) accumulate(p, config, s.hasIr, acc, s);

  s.trPair = acc.all.tr.value();
  s.trScene = sceneMean(acc.scenes, &Rates::tr);
  s.rrPair = s.hasRmse ? acc.all.rr.value() : kNaN;
  s.rrScene = s.hasRmse ? sceneMean(acc.scenes, &Rates::rr) : kNaN;
  s.irPair = s.hasIr ? acc.all.ir.value() : kNaN;
  s.irScene = s.hasIr ? sceneMean(acc.scenes, &Rates::ir) : kNaN;
  s.fmrPair = s.hasIr ? acc.all.fmr.value() : kNaN;
  s.fmrScene = s.hasIr ? sceneMean(acc.scenes, &Rates::fmr) : kNaN;
  s.meanReOk = acc.reOk.value();
  s.meanTeOk = acc.teOk.value();
  s.medianRe = median(acc.re);
  s.medianTe = median(acc.te);
  s.medianSeconds = median(acc.seconds);
  return s;
}

PairMetrics evaluateResult(const RegistrationResult& r, const Eigen::Isometry3d& T_gt,
                           const MetricsConfig& config, const InfoMatrix* info,
                           const std::vector<Eigen::Vector3f>* sourcePoints) {
  PairMetrics m = evaluatePair(T_gt, r.T_target_source, config, info, sourcePoints);
  m.ran = true;
  m.status = toString(r.status);
  m.seconds = r.totalSeconds();
  m.numInliers = static_cast<int>(r.numInliers);
  m.confidence = toString(estimateConfidence(r).level);
  if (!r.pointMatches.empty()) {
    std::vector<Eigen::Vector3f> a, b;
    a.reserve(r.pointMatches.size());
    b.reserve(r.pointMatches.size());
    for (const auto& pm : r.pointMatches) {
      a.push_back(pm.source);
      b.push_back(pm.target);
    }
    m.ir = inlierRatio(a, b, T_gt, config.inlierRadius);
  }
  if (r.status == RegistrationStatus::TooFewMatches || r.status == RegistrationStatus::Cancelled ||
      r.status == RegistrationStatus::Degenerate) {
    m.transformOk = m.rmseOk = false;
  }
  return m;
}

PairMetrics describeResult(const RegistrationResult& r) {
  PairMetrics m;
  m.ran = true;
  m.hasGroundTruth = false;
  m.re = m.te = std::numeric_limits<double>::quiet_NaN();
  m.status = toString(r.status);
  m.seconds = r.totalSeconds();
  m.numInliers = static_cast<int>(r.numInliers);
  m.confidence = toString(estimateConfidence(r).level);
  return m;
}

}  // namespace pare::eval
