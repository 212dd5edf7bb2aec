#pragma once
/// @file metrics.hpp
/// @brief Registration metrics exactly as the official PARE-Net evaluation computes them
///        (parenet-spec.md §8): IR, FMR, RR (via gt.info, or explicit RMSE), RE, TE, TR.

#include <pare/eval/threedmatch.hpp>
#include <pare/registration/result.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace pare::eval {

/// @brief Thresholds; defaults are the 3DMatch family's (spec §1, §8).
struct MetricsConfig {
  double inlierRadius = 0.1;     ///< [m] IR radius (KITTI 1.0)
  double fmrThreshold = 0.05;    ///<     FMR: pair counts when IR >= this
  double rmseThreshold = 0.2;    ///< [m] RR success: info-matrix / explicit RMSE < this
  double reThresholdDeg = 15.0;  ///< [deg] TR rotation threshold (KITTI 5)
  double teThreshold = 0.3;      ///< [m] TR translation threshold (KITTI 2)
};

/// @brief Relative rotation error in degrees: arccos(clamp((tr(Ra^T Rb) - 1) / 2)).
[[nodiscard]] double rotationErrorDeg(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);
/// @brief ||t_a - t_b|| in metres.
[[nodiscard]] double translationError(const Eigen::Vector3d& t_a, const Eigen::Vector3d& t_b);

/// @brief Inlier ratio of correspondences (src_i, tgt_i) under T_gt: fraction with
///        ||T_gt src - tgt|| < radius (strict, as the official script). 0 for an empty set.
/// @throws pare::InvalidInput when the two lists differ in length.
[[nodiscard]] double inlierRatio(const std::vector<Eigen::Vector3f>& source,
                                 const std::vector<Eigen::Vector3f>& target,
                                 const Eigen::Isometry3d& T_gt, double radius);

/// @brief The gt.info error eᵀΣe/Σ00 of spec §8.3 (an approximate squared RMSE, m²):
///        ΔT = T_gt⁻¹ T_est, e = [t_Δ; q_x; q_y; q_z] with q the unit quaternion of R_Δ whose w is
///        non-negative. With the 3DMatch gt.info (translation block = Σ00·I) a pure translation
///        error t gives exactly ||t||².
/// @throws pare::InvalidInput when Σ00 is not a positive finite number.
[[nodiscard]] double infoMatrixError(const Eigen::Isometry3d& T_gt, const Eigen::Isometry3d& T_est,
                                     const InfoMatrix& info);

/// @brief Explicit RMSE of points mapped by T_est vs T_gt: sqrt(mean ||T_est p - T_gt p||²).
/// @throws pare::InvalidInput on an empty point list.
[[nodiscard]] double transformRmse(const std::vector<Eigen::Vector3f>& sourcePoints,
                                   const Eigen::Isometry3d& T_gt, const Eigen::Isometry3d& T_est);

/// @brief One evaluated pair.
struct PairMetrics {
  std::string name;             ///< e.g. "cloud_bin_1->cloud_bin_0"
  std::string scene;            ///< scene for scene-averaging ("" = one common scene)
  bool ran = false;             ///< false when the engine could not run (error); counts as failure
  std::string status;           ///< engine status or error text
  double re = 0.0;              ///< [deg]
  double te = 0.0;              ///< [m]
  bool transformOk = false;     ///< RE < reThreshold && TE < teThreshold
  std::optional<double> ir;     ///< inlier ratio of the engine's correspondences, when it has any
  std::optional<double> rmse;   ///< [m] sqrt(info error) or explicit RMSE, when computable
  bool rmseOk = false;          ///< rmse < rmseThreshold (info case: error < rmseThreshold², as
                                ///< the official script compares the squared error)
  bool countsForRecall = true;  ///< 3DMatch rule: only pairs with id1 > id0 + 1
  double seconds = 0.0;         ///< engine wall time
  int numInliers = 0;
  std::string confidence;  ///< the result's confidence level (estimateConfidence), "" if none
  /// False for a pair without ground truth (describeResult()): reported, counted in no rate.
  bool hasGroundTruth = true;
};

/// @brief Fills RE/TE/TR/RMSE for one pair and sets ran = true. RE = rotationErrorDeg(R_est,
///        R_gt), TE = ||t_est - t_gt||. @p info (gt.info) takes precedence over @p sourcePoints
///        (explicit RMSE) for the RMSE: rmse = sqrt(max(0, infoMatrixError())); with neither (or
///        an empty point list), rmse stays empty and rmseOk false. IR needs the engine's
///        correspondences: the caller sets `ir` with inlierRatio(); name, scene, status,
///        countsForRecall, seconds and numInliers are the caller's too.
[[nodiscard]] PairMetrics evaluatePair(const Eigen::Isometry3d& T_gt,
                                       const Eigen::Isometry3d& T_est, const MetricsConfig& config,
                                       const InfoMatrix* info,
                                       const std::vector<Eigen::Vector3f>* sourcePoints);

/// @brief evaluatePair() for an engine result, plus what the result itself tells: ran = true,
///        status, seconds, numInliers, confidence, and IR of its point matches under @p T_gt (when
///        it has any). A result that is TooFewMatches, Cancelled or Degenerate counts as a failure
///        (TR and RR false).
[[nodiscard]] PairMetrics evaluateResult(const RegistrationResult& result,
                                         const Eigen::Isometry3d& T_gt, const MetricsConfig& config,
                                         const InfoMatrix* info,
                                         const std::vector<Eigen::Vector3f>* sourcePoints);

/// @brief What a result tells without ground truth (status, seconds, inliers, confidence);
///        hasGroundTruth false, RE / TE NaN.
[[nodiscard]] PairMetrics describeResult(const RegistrationResult& result);

/// @brief Summary over pairs. "pair" values average over pairs; "scene" values average the
///        per-scene averages (the 3DMatch convention; scenes are PairMetrics::scene, "" is one
///        scene; a scene with no pair for a rate is left out of that rate's scene average).
///        A pair that did not run (ran == false) is a failure for TR, RR, FMR and has IR 0, and
///        is left out of the means and medians of RE/TE/seconds. An average over no pairs is NaN.
struct MetricsSummary {
  int numPairs = 0;
  int numRecallPairs = 0;  ///< pairs with countsForRecall
  double trPair = 0.0;     ///< fraction transformOk over all pairs (not only recall pairs)
  double trScene = 0.0;
  double rrPair = 0.0;  ///< fraction rmseOk over recall pairs (NaN when no pair has rmse)
  double rrScene = 0.0;
  double irPair = 0.0;  ///< mean IR over all pairs, a pair without IR counting 0 (NaN
                        ///< when no pair has IR, e.g. an engine without correspondences)
  double irScene = 0.0;
  double fmrPair = 0.0;  ///< fraction of all pairs with IR >= fmrThreshold (NaN as irPair)
  double fmrScene = 0.0;
  double meanReOk = 0.0;       ///< [deg] mean RE over transformOk pairs (pair-averaged)
  double meanTeOk = 0.0;       ///< [m]
  double medianRe = 0.0;       ///< [deg] over pairs that ran (even count: mean of middle two)
  double medianTe = 0.0;       ///< [m]
  double medianSeconds = 0.0;  ///< [s]
  int numTransformOk = 0;      ///< over all pairs
  int numRmseOk = 0;           ///< over recall pairs
  bool hasRmse = false;        ///< some pair that ran has rmse
  bool hasIr = false;          ///< some pair that ran has ir
  /// Pairs without ground truth (PairMetrics::hasGroundTruth false): left out of every figure
  /// above, numPairs included.
  int numWithoutGroundTruth = 0;
};

[[nodiscard]] MetricsSummary summarize(const std::vector<PairMetrics>& pairs,
                                       const MetricsConfig& config);

}  // namespace pare::eval
