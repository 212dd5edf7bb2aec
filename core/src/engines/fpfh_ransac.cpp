#include <pare/engines/fpfh_ransac.hpp>
#include <pare/error.hpp>
#include <pare/geometry/voxel_grid.hpp>
#include <pare/registration/input_check.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engines/correspondence_ransac.hpp"
#include "engines/fpfh_features.hpp"
#include "engines/stage_timer.hpp"

namespace pare {
namespace {

struct Putative {
  std::vector<Eigen::Vector3f> source;
  std::vector<Eigen::Vector3f> target;
  std::vector<float> featureDistance;
};

/// Nearest-descriptor correspondences source → target (optionally mutual).
Putative matchClouds(const std::vector<Eigen::Vector3f>& src, const std::vector<detail::Fpfh>& fs,
                     const std::vector<Eigen::Vector3f>& tgt, const std::vector<detail::Fpfh>& ft,
                     bool mutual) {
  std::vector<int> s2t, t2s;
  std::vector<float> d, dBack;
  detail::matchFeatures(fs, ft, s2t, d);
  if (mutual) detail::matchFeatures(ft, fs, t2s, dBack);
  Putative out;
  for (std::size_t i = 0; i < src.size(); ++i) {
    const int j = s2t[i];
    if (j < 0 || (mutual && t2s[static_cast<std::size_t>(j)] != static_cast<int>(i))) continue;
    out.source.push_back(src[i]);
    out.target.push_back(tgt[static_cast<std::size_t>(j)]);
    out.featureDistance.push_back(d[i]);
  }
  return out;
}

void fillMatches(const Putative& m, RegistrationResult& r) {
  r.pointMatches.reserve(m.source.size());
  for (std::size_t i = 0; i < m.source.size(); ++i) {
    r.pointMatches.push_back({m.source[i], m.target[i], 1.0f / (1.0f + m.featureDistance[i]), -1});
  }
}

}  // namespace

std::vector<std::string> validate(const FpfhRansacConfig& c) {
  std::vector<std::string> p;
  if (!(c.voxelSize > 0.0) || !std::isfinite(c.voxelSize)) p.push_back("voxelSize must be > 0");
  if (!(c.normalRadiusFactor > 0.0) || !(c.featureRadiusFactor > 0.0))
    p.push_back("radius factors must be > 0");
  if (c.normalMaxNeighbors < 0 || c.featureMaxNeighbors < 0)
    p.push_back("max neighbours must be >= 0");
  if (!(c.distanceFactor > 0.0)) p.push_back("distanceFactor must be > 0");
  if (!(c.edgeLengthRatio > 0.0 && c.edgeLengthRatio <= 1.0))
    p.push_back("edgeLengthRatio must be in (0, 1]");
  if (c.maxIterations < 1) p.push_back("maxIterations must be >= 1");
  if (!(c.confidence > 0.0 && c.confidence < 1.0)) p.push_back("confidence must be in (0, 1)");
  if (c.maxRecordedHypotheses < 1) p.push_back("maxRecordedHypotheses must be >= 1");
  if (!(c.icpDistanceFactor > 0.0)) p.push_back("icpDistanceFactor must be > 0");
  return p;
}

FpfhRansacEngine::FpfhRansacEngine(FpfhRansacConfig config) : config_(config) {
  if (const auto p = validate(config_); !p.empty()) throw InvalidInput("FPFH config: " + p.front());
}

RegistrationResult FpfhRansacEngine::run(const RegistrationInput& input,
                                         const ProgressFn& progressFn) const {
  validateInput(input);
  const auto& c = config_;
  RegistrationResult r;
  r.engine = name();
  double voxel = c.voxelSize;
  if (c.adaptVoxel) {
    voxel = adaptedVoxelSize(*input.source, *input.target, c.voxelSize, c.adaptMinPoints,
                             c.adaptMaxPoints);
    if (voxel != c.voxelSize) {
      char note[200];
      std::snprintf(note, sizeof note,
                    "voxel %.4g m instead of %.4g m (the clouds' scale); radii scale with it",
                    voxel, c.voxelSize);
      r.notes.emplace_back(note);
    }
  }
  const auto v = static_cast<float>(voxel);
  detail::StageTimer timer(r);
  ProgressScope progress(progressFn);
  const auto cancelled = [&r] {
    r.status = RegistrationStatus::Cancelled;
    return r;
  };
  // Sec. "voxelise": both clouds at the engine's voxel size.
  const auto src = gridSubsample(input.source->points, v);
  const auto tgt = gridSubsample(input.target->points, v);
  r.sizes = {{"source points", input.source->size()},
             {"target points", input.target->size()},
             {"source points (voxelised)", src.size()},
             {"target points (voxelised)", tgt.size()}};
  timer.stop("voxelise");
  if (!progress.report(0.05f, "normals")) return cancelled();
  const auto ns = detail::estimateNormals(src, v * static_cast<float>(c.normalRadiusFactor),
                                          c.normalMaxNeighbors, c.numThreads);
  const auto nt = detail::estimateNormals(tgt, v * static_cast<float>(c.normalRadiusFactor),
                                          c.normalMaxNeighbors, c.numThreads);
  timer.stop("normals");
  if (!progress.report(0.1f, "features")) return cancelled();
  const float fr = v * static_cast<float>(c.featureRadiusFactor);
  const auto fs = detail::computeFpfh(src, ns, fr, c.featureMaxNeighbors, c.numThreads);
  const auto ft = detail::computeFpfh(tgt, nt, fr, c.featureMaxNeighbors, c.numThreads);
  timer.stop("features");
  if (!progress.report(0.25f, "matching")) return cancelled();
  const Putative putative = matchClouds(src, fs, tgt, ft, c.mutualFilter);
  fillMatches(putative, r);
  r.sizes.push_back({"correspondences", putative.source.size()});
  timer.stop("matching");
  if (input.onPartialResult) {
    RegistrationResult partial = r;
    partial.status = RegistrationStatus::TooFewMatches;
    partial.message = "partial: matching";
    input.onPartialResult(partial);
  }
  if (putative.source.size() < 3) {
    r.status = RegistrationStatus::TooFewMatches;
    r.message = "only " + std::to_string(putative.source.size()) + " feature correspondences";
    return r;
  }
  const double dist = voxel * c.distanceFactor;
  detail::RansacSettings rs{dist,   c.edgeLengthRatio, c.maxIterations,        c.confidence,
                            c.seed, c.numThreads,      c.maxRecordedHypotheses};
  ProgressScope ransacProgress = progress.sub(0.3f, 0.9f);
  const detail::RansacOutcome ransac =
      detail::runCorrespondenceRansac(putative.source, putative.target, rs, ransacProgress);
  r.hypotheses = ransac.hypotheses;
  r.numHypothesesScored = ransac.numScored;
  r.winningHypothesis = r.hypotheses.empty() ? -1 : 0;
  r.sizes.push_back({"ransac iterations", static_cast<std::size_t>(ransac.iterations)});
  timer.stop("ransac");
  if (ransac.cancelled) return cancelled();
  if (ransac.numInliers < 3) {
    r.status = RegistrationStatus::TooFewMatches;
    r.message = "RANSAC found no hypothesis with 3 or more inliers";
    return r;
  }
  Eigen::Isometry3d T =
      detail::refineOnInliers(putative.source, putative.target, ransac.T_target_source, dist);
  timer.stop("refine");
  // Support of the pose: the putative matches it explains (recounted only if the pose changes).
  double rmse = 0.0;
  std::size_t inliers =
      detail::correspondenceInliers(putative.source, putative.target, T, dist, &rmse).size();
  if (c.refineWithIcp) {
    IcpConfig icpConfig;
    icpConfig.voxelSize = voxel;
    icpConfig.maxCorrespondenceDistance = voxel * c.icpDistanceFactor;
    icpConfig.numThreads = c.numThreads;
    const ProgressFn icpProgress = [&progress](float f, const std::string&) {
      return progress.sub(0.9f, 1.0f).report(f, "icp");
    };
    const RegistrationResult icp =
        IcpEngine(icpConfig).run({input.source, input.target, T}, icpProgress);
    if (icp.status == RegistrationStatus::Cancelled) return cancelled();
    // ICP is a local polish: keep it only when it found pairs and does not lose the RANSAC
    // pose's support (a polish that drops most feature inliers slid into another basin).
    if (icp.status == RegistrationStatus::Ok || icp.status == RegistrationStatus::NotConverged) {
      double rmseAfter = 0.0;
      const std::size_t after = detail::correspondenceInliers(putative.source, putative.target,
                                                              icp.T_target_source, dist, &rmseAfter)
                                    .size();
      if (2 * after >= inliers && after >= 3) {
        T = icp.T_target_source;
        inliers = after;
        rmse = rmseAfter;
      } else {
        r.notes.push_back("ICP polish discarded: it kept " + std::to_string(after) + " of the " +
                          std::to_string(inliers) + " feature inliers");
      }
    }
    timer.stop("icp");
  }
  r.T_target_source = T;
  r.numInliers = inliers;
  r.inlierRmse = rmse;
  if (inliers < 3) {
    r.status = RegistrationStatus::TooFewMatches;
    r.message = "only " + std::to_string(inliers) +
                " feature matches agree with the refined pose (3 are needed)";
    return r;
  }
  r.status = RegistrationStatus::Ok;
  return r;
}

}  // namespace pare
