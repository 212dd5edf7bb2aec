#include <pare/engines/icp.hpp>
#include <pare/error.hpp>
#include <pare/geometry/kdtree.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/geometry/voxel_grid.hpp>
#include <pare/registration/input_check.hpp>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "engines/fpfh_features.hpp"
#include "engines/stage_timer.hpp"
#include "process_settings.hpp"

namespace pare {
namespace {

using PclNormalCloud = pcl::PointCloud<pcl::PointNormal>;

PclNormalCloud::Ptr toPcl(const std::vector<Eigen::Vector3f>& pts,
                          const std::vector<Eigen::Vector3f>& normals) {
  PclNormalCloud::Ptr c(new PclNormalCloud);
  c->resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    auto& q = (*c)[i];
    q.x = pts[i].x();
    q.y = pts[i].y();
    q.z = pts[i].z();
    const Eigen::Vector3f n = normals.empty() ? Eigen::Vector3f::UnitZ() : normals[i];
    q.normal_x = n.x();
    q.normal_y = n.y();
    q.normal_z = n.z();
  }
  return c;
}

std::unique_ptr<pcl::Registration<pcl::PointNormal, pcl::PointNormal>> makeIcp(IcpMethod method) {
  switch (method) {
    case IcpMethod::PointToPoint:
      return std::make_unique<pcl::IterativeClosestPoint<pcl::PointNormal, pcl::PointNormal>>();
    case IcpMethod::PointToPlane:
      return std::make_unique<
          pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal>>();
    case IcpMethod::Gicp:
      return std::make_unique<
          pcl::GeneralizedIterativeClosestPoint<pcl::PointNormal, pcl::PointNormal>>();
  }
  throw InvalidInput("unknown ICP method");
}

/// Final correspondences under T: fills numInliers / inlierRmse / fitness / pointMatches.
void describeFit(const std::vector<Eigen::Vector3f>& src, const KdTree& tgt,
                 const Eigen::Isometry3d& T, double maxDist, RegistrationResult& r) {
  const double d2max = maxDist * maxDist;
  std::vector<PointMatch> matches;
  double sum = 0.0;
  for (const auto& p : src) {
    const Eigen::Vector3f q = (T * p.cast<double>()).cast<float>();
    const auto [idx, d2] = tgt.nearest(q);
    if (idx < 0 || d2 >= d2max) continue;
    sum += d2;
    matches.push_back({p, tgt.points()[static_cast<std::size_t>(idx)],
                       static_cast<float>(1.0 - std::sqrt(d2) / maxDist), -1});
  }
  r.numInliers = matches.size();
  r.inlierRmse = matches.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(matches.size()));
  r.fitness =
      src.empty() ? 0.0 : static_cast<double>(matches.size()) / static_cast<double>(src.size());
  constexpr std::size_t kMaxShown = 5000;
  const std::size_t step = std::max<std::size_t>(1, (matches.size() + kMaxShown - 1) / kMaxShown);
  for (std::size_t i = 0; i < matches.size(); i += step) r.pointMatches.push_back(matches[i]);
}

/// How well T fits, by ICP's own measure on an even sample of the source: points with a target
/// point within maxDist, then their squared distances (lower is better).
struct FitScore {
  std::size_t inliers = 0;
  double sumSquared = 0.0;
  [[nodiscard]] bool betterThan(const FitScore& o) const {
    if (inliers != o.inliers) return inliers > o.inliers;
    return sumSquared < o.sumSquared;
  }
};

FitScore scoreFit(const std::vector<Eigen::Vector3f>& src, const KdTree& tgt,
                  const Eigen::Isometry3d& T, double maxDist) {
  constexpr std::size_t kSample = 5000;
  const std::size_t step = std::max<std::size_t>(1, src.size() / kSample);
  const double d2max = maxDist * maxDist;
  FitScore s;
  for (std::size_t i = 0; i < src.size(); i += step) {
    const auto [idx, d2] = tgt.nearest((T * src[i].cast<double>()).cast<float>());
    if (idx < 0 || d2 >= d2max) continue;
    ++s.inliers;
    s.sumSquared += d2;
  }
  return s;
}

}  // namespace

const char* toString(IcpMethod method) noexcept {
  switch (method) {
    case IcpMethod::PointToPoint:
      return "point-to-point";
    case IcpMethod::PointToPlane:
      return "point-to-plane";
    case IcpMethod::Gicp:
      return "gicp";
  }
  return "unknown";
}

IcpMethod icpMethodFromString(const std::string& name) {
  for (IcpMethod m : {IcpMethod::PointToPoint, IcpMethod::PointToPlane, IcpMethod::Gicp}) {
    if (name == toString(m)) return m;
  }
  throw InvalidInput("unknown ICP method '" + name +
                     "' (expected point-to-point, point-to-plane or gicp)");
}

std::vector<std::string> validate(const IcpConfig& c) {
  std::vector<std::string> problems;
  if (!(c.voxelSize >= 0.0) || !std::isfinite(c.voxelSize))
    problems.push_back("voxelSize must be >= 0");
  if (!(c.maxCorrespondenceDistance > 0.0))
    problems.push_back("maxCorrespondenceDistance must be > 0");
  if (c.maxIterations < 1) problems.push_back("maxIterations must be >= 1");
  if (!(c.translationEpsilon >= 0.0) || !(c.rotationEpsilonDeg >= 0.0))
    problems.push_back("epsilons must be >= 0");
  if (!(c.normalRadiusFactor > 0.0)) problems.push_back("normalRadiusFactor must be > 0");
  return problems;
}

IcpEngine::IcpEngine(IcpConfig config) : config_(config) {
  if (const auto p = validate(config_); !p.empty()) throw InvalidInput("ICP config: " + p.front());
}

RegistrationResult IcpEngine::run(const RegistrationInput& input,
                                  const ProgressFn& progressFn) const {
  validateInput(input);
  RegistrationResult r;
  r.engine = name();
  detail::StageTimer timer(r);
  ProgressScope progress(progressFn);
  double voxel = config_.voxelSize, maxDist = config_.maxCorrespondenceDistance;
  if (config_.adaptVoxel && voxel > 0.0) {
    const double adapted = adaptedVoxelSize(*input.source, *input.target, voxel,
                                            config_.adaptMinPoints, config_.adaptMaxPoints);
    if (adapted != voxel) {
      if (!config_.distanceFixed) maxDist *= adapted / voxel;
      char note[200];
      std::snprintf(note, sizeof note,
                    "voxel %.4g m instead of %.4g m (the clouds' scale), max distance %.4g m",
                    adapted, voxel, maxDist);
      r.notes.emplace_back(note);
      voxel = adapted;
    }
  }
  const auto v = static_cast<float>(voxel);
  const auto src = v > 0.0f ? gridSubsample(input.source->points, v) : input.source->points;
  const auto tgt = v > 0.0f ? gridSubsample(input.target->points, v) : input.target->points;
  r.sizes = {{"source points", input.source->size()},
             {"target points", input.target->size()},
             {"source points (voxelised)", src.size()},
             {"target points (voxelised)", tgt.size()}};
  timer.stop("voxelise");
  // Large clouds spend about a second in the set-up below: a cancel is looked at between its steps.
  const auto cancelledNow = [&] {
    if (progress.report(0.0f, "icp")) return false;
    r.status = RegistrationStatus::Cancelled;
    return true;
  };
  if (cancelledNow()) return r;
  const bool needNormals = config_.method == IcpMethod::PointToPlane;
  constexpr int kNormalFallback = 10;  // nearest points for a normal where the radius holds < 3
  const float normalRadius =
      static_cast<float>(config_.normalRadiusFactor * (v > 0.0f ? v : 0.025));
  const auto srcN = needNormals ? detail::estimateNormals(src, normalRadius, 30, config_.numThreads,
                                                          kNormalFallback)
                                : std::vector<Eigen::Vector3f>{};
  const auto tgtN = needNormals ? detail::estimateNormals(tgt, normalRadius, 30, config_.numThreads,
                                                          kNormalFallback)
                                : std::vector<Eigen::Vector3f>{};
  timer.stop("normals");
  if (cancelledNow()) return r;
  detail::silencePclConsole();
  auto icp = makeIcp(config_.method);
  icp->setInputSource(toPcl(src, srcN));
  icp->setInputTarget(toPcl(tgt, tgtN));
  icp->setMaxCorrespondenceDistance(maxDist);
  icp->setMaximumIterations(1);  // we drive the loop: progress, cancel, our convergence test
  PclNormalCloud aligned;
  const KdTree tgtTree(tgt);
  Eigen::Isometry3d T = input.T_initial, best = T;
  FitScore bestScore = scoreFit(src, tgtTree, T, maxDist),
           lastScore = bestScore;  // lastScore: of T
  int bestIteration = 0;
  if (cancelledNow()) return r;
  r.status = RegistrationStatus::NotConverged;
  for (int it = 0; it < config_.maxIterations; ++it) {
    icp->align(aligned, T.matrix().cast<float>());
    if (!icp->hasConverged()) {  // one iteration always "converges" unless PCL found no pairs
      r.status = RegistrationStatus::TooFewMatches;
      r.message = "no correspondences within " + std::to_string(maxDist) + " m";
      break;
    }
    const Eigen::Matrix4d step = icp->getFinalTransformation().cast<double>();
    if (!step.allFinite()) {
      // A singular system (all points on a plane or a line) solves to NaN: keep the start pose.
      r.status = RegistrationStatus::Degenerate;
      r.message =
          "ICP's update is not finite: the clouds do not determine the pose (planar or collinear "
          "data?); returning the start pose";
      T = input.T_initial;
      break;
    }
    const Eigen::Isometry3d next = orthonormalized(step);
    const Eigen::Isometry3d delta = next * T.inverse();
    T = next;
    lastScore = scoreFit(src, tgtTree, T, maxDist);
    if (lastScore.betterThan(bestScore)) {
      bestScore = lastScore;
      best = T;
      bestIteration = it + 1;
    }
    if (delta.translation().norm() < config_.translationEpsilon &&
        rotationAngleDeg(delta) < config_.rotationEpsilonDeg) {
      r.status = RegistrationStatus::Ok;
      break;
    }
    if (!progress.report(static_cast<float>(it + 1) / static_cast<float>(config_.maxIterations),
                         "icp")) {
      r.status = RegistrationStatus::Cancelled;
      break;
    }
  }
  // Only a clear loss counts (> 2 % of the sampled inliers): iterates near an optimum trade a
  // few boundary points back and forth. (When T is the best pose the two scores are equal.)
  if (r.status != RegistrationStatus::Cancelled && r.status != RegistrationStatus::Degenerate &&
      static_cast<double>(bestScore.inliers) >
          1.02 * static_cast<double>(lastScore.inliers) + 2.0) {
    char note[200];
    const std::string where = bestIteration == 0
                                  ? std::string("its starting pose")
                                  : "its pose after iteration " + std::to_string(bestIteration);
    std::snprintf(note, sizeof note,
                  "ICP moved away from %s (%zu vs %zu of the sampled source points within %.4g m); "
                  "returning that pose",
                  where.c_str(), bestScore.inliers, lastScore.inliers, maxDist);
    r.notes.emplace_back(note);
    T = best;
    if (r.status == RegistrationStatus::Ok) r.status = RegistrationStatus::NotConverged;
  }
  timer.stop("icp");
  r.T_target_source = T;
  describeFit(src, tgtTree, T, maxDist, r);
  if (r.status != RegistrationStatus::Cancelled && r.status != RegistrationStatus::Degenerate &&
      r.numInliers < 3) {
    r.status = RegistrationStatus::TooFewMatches;
    if (r.message.empty()) r.message = "fewer than 3 correspondences at the final pose";
  }
  timer.stop("evaluate");
  return r;
}

}  // namespace pare
