#include <pare/eval/metrics.hpp>
#include <pare/widgets/model/alignment_metrics.hpp>

namespace pare::ui {

AlignmentMetrics computeAlignmentMetrics(const MetricsInput& input) {
  AlignmentMetrics out;
  if (input.result != nullptr) {
    out.numInliers = input.result->numInliers;
    out.numMatches = input.result->pointMatches.size();
    out.timings = input.result->timings;
    out.totalSeconds = input.result->totalSeconds();
    const double r2 = input.inlierRadius * input.inlierRadius;
    for (const PointMatch& m : input.result->pointMatches) {
      const Eigen::Vector3d moved = input.T_estimate * m.source.cast<double>();
      out.matchesWithin += (moved - m.target.cast<double>()).squaredNorm() <= r2 ? 1 : 0;
    }
    out.reFromResult = eval::rotationErrorDeg(input.result->T_target_source.rotation(),
                                              input.T_estimate.rotation());
    out.teFromResult = eval::translationError(input.result->T_target_source.translation(),
                                              input.T_estimate.translation());
  }
  if (!input.T_groundTruth) {
    return out;
  }
  const Eigen::Isometry3d& T_gt = *input.T_groundTruth;
  out.re = eval::rotationErrorDeg(T_gt.rotation(), input.T_estimate.rotation());
  out.te = eval::translationError(T_gt.translation(), input.T_estimate.translation());
  if (input.source != nullptr && !input.source->empty()) {
    out.rmse = eval::transformRmse(input.source->points, T_gt, input.T_estimate);
  }
  if (input.result != nullptr && !input.result->pointMatches.empty()) {
    std::vector<Eigen::Vector3f> source;
    std::vector<Eigen::Vector3f> target;
    source.reserve(out.numMatches);
    target.reserve(out.numMatches);
    for (const PointMatch& m : input.result->pointMatches) {
      source.push_back(m.source);
      target.push_back(m.target);
    }
    out.inlierRatio = eval::inlierRatio(source, target, T_gt, input.inlierRadius);
  }
  return out;
}

}  // namespace pare::ui
