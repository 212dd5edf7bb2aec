#pragma once
/// @file result.hpp
/// @brief RegistrationResult: the contract between an engine and everything downstream
///        (GUI layers, metrics, export). All coordinates are in the source / target frames as
///        loaded (not recentred, not rescaled).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pare {

enum class RegistrationStatus {
  Ok,             ///< a transform was estimated
  NotConverged,   ///< an iterative method stopped at its iteration limit
  TooFewMatches,  ///< not enough correspondences / inliers to trust any transform
  Cancelled,      ///< the progress callback asked to stop
  /// The data do not determine the pose (planar or collinear clouds give ICP a singular
  /// system): the transform returned is the start pose, not an estimate.
  Degenerate,
};

[[nodiscard]] const char* toString(RegistrationStatus status) noexcept;

/// @brief A superpoint correspondence (indices into the result's superpoint lists).
struct SuperpointMatch {
  int sourceIndex = -1;
  int targetIndex = -1;
  float score = 0.0f;
};

/// @brief A point correspondence in the loaded frames.
struct PointMatch {
  Eigen::Vector3f source = Eigen::Vector3f::Zero();
  Eigen::Vector3f target = Eigen::Vector3f::Zero();
  float score = 0.0f;        ///< engine-specific confidence, higher is better
  int superpointMatch = -1;  ///< owning SuperpointMatch, or -1
};

/// @brief One scored rigid hypothesis.
struct Hypothesis {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  int numInliers = 0;
  /// Point matches (indices into RegistrationResult::pointMatches) the hypothesis was built from:
  /// one for PARE-Net's per-correspondence proposer, three for a RANSAC sample.
  std::vector<int> fromMatches;
  /// The engine that proposed it, when a result pools several (the auto engine); else "".
  std::string engine;
};

struct StageTiming {
  std::string stage;
  double seconds = 0.0;
};

/// @brief What a pose verification (PARE-Net: ParenetEngineConfig::verifyWithIcp) measured:
///        each candidate refined by ICP and scored by the fraction of the source that then lies
///        within @p distance of the target.
struct PoseFitCheck {
  double fitness = 0.0;           ///< of the chosen pose
  double runnerUpFitness = 0.0;   ///< of the best clearly different pose (PARE-Net: > 5 deg or 4
                                  ///< input voxels away); 0 when there is none
  std::size_t distinctPoses = 0;  ///< distinct refined poses, the chosen one included
  double distance = 0.0;          ///< [m]
  int runnerUpHypothesis = -1;    ///< index into hypotheses of the start refined into the runner-up
                                ///< pose (else the hypothesis nearest to it); -1 when there is none
};

/// @brief How the auto engine chose between its engines' candidates: whose won, and by what margin.
struct EnginePick {
  std::string engine;          ///< whose candidate became the chosen pose ("parenet", "fpfh")
  std::string runnerUpEngine;  ///< whose candidate became the fit check's runner-up; "" when none
  std::size_t support = 0;     ///< FPFH feature matches the chosen pose explains
  std::size_t runnerUpSupport = 0;  ///< the most that any clearly different candidate explains
};

/// @brief Everything an engine knows about one registration. Fields an engine has no notion of
///        stay empty (ICP has no superpoints); the GUI hides those layers.

struct RegistrationResult {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();  ///< winning, refined
  RegistrationStatus status = RegistrationStatus::Ok;
  std::string engine;   ///< engine name
  std::string message;  ///< human-readable detail (why TooFewMatches, ...)
  std::vector<std::string>
      notes;  ///< what the engine decided that the user should know (one sentence each)

  std::size_t numInliers = 0;  ///< inliers of the final transform among pointMatches
  double inlierRmse = 0.0;     ///< [m] RMSE of those inliers (ICP: of the final correspondences)
  double fitness = 0.0;        ///< ICP: fraction of source points with a correspondence

  std::vector<Eigen::Vector3f> sourceSuperpoints;
  std::vector<Eigen::Vector3f> targetSuperpoints;
  std::vector<SuperpointMatch> superpointMatches;
  std::vector<PointMatch> pointMatches;
  std::vector<Hypothesis> hypotheses;    ///< as recorded (may be capped; see engine config)
  std::size_t numHypothesesScored = 0;   ///< how many the engine scored in total
  int winningHypothesis = -1;            ///< index into hypotheses, or -1
  std::optional<PoseFitCheck> fitCheck;  ///< set when the engine verified poses on the clouds
  std::optional<EnginePick> pick;        ///< set when the auto engine chose between engines

  std::vector<StageTiming> timings;                        ///< in execution order
  std::vector<std::pair<std::string, std::size_t>> sizes;  ///< e.g. {"source points", 15953}

  [[nodiscard]] double totalSeconds() const;
  [[nodiscard]] bool succeeded() const noexcept { return status == RegistrationStatus::Ok; }
};

/// @brief Expresses @p result's transforms (T_target_source, hypotheses) between file coordinates
///        (toFileFrame()) for clouds stored against @p sourceOrigin / @p targetOrigin; point
///        matches and superpoints stay relative to the origins.
void resultToFileFrame(RegistrationResult& result, const Eigen::Vector3d& sourceOrigin,
                       const Eigen::Vector3d& targetOrigin);

}  // namespace pare
