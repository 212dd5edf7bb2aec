#pragma once
/// @file pose_clusters.hpp
/// @brief Grouping an engine's hypotheses into distinct candidate poses, and a confidence
///        estimate that needs no ground truth.
/// @note Pure functions, deterministic. Used by `pare register`/`pare eval` and the workbench.

#include <pare/registration/result.hpp>

#include <optional>
#include <string>
#include <vector>

namespace pare::eval {

/// @brief How the support of a candidate pose is measured.
enum class SupportMeasure {
  InlierSum,  ///< sum of its hypotheses' inlier counts (RANSAC: many samples agree)
  Count,      ///< number of its hypotheses (PARE-Net: one hypothesis per correspondence)
};

/// @brief Thresholds of the greedy clustering.
struct PoseClusterConfig {
  double maxRotationDeg = 5.0;  ///< [deg] RE to the cluster's representative
  double maxTranslation = 0.1;  ///< [m]   TE to the cluster's representative
  SupportMeasure support = SupportMeasure::InlierSum;
  double ambiguityRatio = 0.8;  ///< runner-up support / winner support that counts as ambiguous
};

/// @brief One candidate pose: a representative hypothesis and the hypotheses near it.
struct PoseCluster {
  int representative = -1;   ///< index into RegistrationResult::hypotheses (most inliers)
  std::vector<int> members;  ///< hypothesis indices, representative first, then by index
  double support = 0.0;      ///< per PoseClusterConfig::support
  long inlierSum = 0;        ///< sum of the members' inlier counts
};

/// @brief Greedy clustering: hypotheses in decreasing inlier order (ties: lower index first);
///        each one not yet assigned starts a cluster and takes every unassigned hypothesis
///        within maxRotationDeg and maxTranslation of it. Clusters are returned by decreasing
///        support (ties: smaller representative index first).
[[nodiscard]] std::vector<PoseCluster> clusterHypotheses(const std::vector<Hypothesis>& hypotheses,
                                                         const PoseClusterConfig& config = {});

/// @brief Index of the cluster that contains hypothesis @p hypothesis, or -1.
[[nodiscard]] int clusterOf(const std::vector<PoseCluster>& clusters, int hypothesis);

/// @brief Winner vs runner-up among candidate poses.
struct PoseAmbiguity {
  int winnerCluster = -1;    ///< the cluster of the winning hypothesis (else the first cluster)
  int runnerUpCluster = -1;  ///< the best other cluster, or -1 when there is only one
  double ratio = 0.0;        ///< runner-up support / winner support (0 without a runner-up)
  bool ambiguous = false;    ///< ratio >= PoseClusterConfig::ambiguityRatio
};

[[nodiscard]] PoseAmbiguity findAmbiguity(const std::vector<PoseCluster>& clusters,
                                          int winningHypothesis,
                                          const PoseClusterConfig& config = {});

/// @brief "ambiguous: a second pose has 85% of the winner's support — symmetric scene?", or
///        empty when not ambiguous.
[[nodiscard]] std::string ambiguityWarning(const PoseAmbiguity& ambiguity);

enum class ConfidenceLevel { Unknown, Low, Medium, High };
[[nodiscard]] const char* toString(ConfidenceLevel level) noexcept;

/// @brief Thresholds of the ground-truth-free confidence.
struct ConfidenceConfig {
  int minInliers = 10;            ///< below: Low
  int goodInliers = 30;           ///< High needs at least this many
  double minInlierRatio = 0.02;   ///< below: Low
  double goodInlierRatio = 0.05;  ///< High needs at least this
  double separatedRatio = 0.5;    ///< High needs runner-up / winner below this
  /// With a fit check (RegistrationResult::fitCheck) the runner-up ratio is that of the fits,
  /// and at or above this it is Low: a clearly different pose fits the clouds nearly as well.
  double ambiguousFitRatio = 0.8;
  /// With the auto engine's support counts (RegistrationResult::pick) a close or better fit of a
  /// clearly different pose is outvoted, and the result is Medium rather than Low, when the chosen
  /// pose explains at least decisiveSupport FPFH feature matches and decisiveSupportRatio times
  /// as many as any clearly different candidate.
  std::size_t decisiveSupport = 12;
  double decisiveSupportRatio = 2.0;
};

/// @brief The warning for a result: from its fit check when it has one (a clearly different pose
///        that fits the clouds at least ambiguousFitRatio as well), else from the hypotheses'
///        @p ambiguity; empty when neither is ambiguous. Agrees with estimateConfidence().
[[nodiscard]] std::string ambiguityWarning(const RegistrationResult& result,
                                           const std::optional<PoseAmbiguity>& ambiguity,
                                           const ConfidenceConfig& config = {});

/// @brief The hypothesis to show as the runner-up pose: with a fit check, the one behind its
///        best clearly different pose (PoseFitCheck::runnerUpHypothesis; -1 when no such pose
///        fits); else the representative of @p ambiguity's runner-up cluster; -1 when none.
///        Agrees with ambiguityWarning(): both judge by the fits when there are fits.
[[nodiscard]] int runnerUpHypothesis(const RegistrationResult& result,
                                     const std::optional<PoseAmbiguity>& ambiguity,
                                     const std::vector<PoseCluster>& clusters);

/// @brief A confidence indicator needing no ground truth.
struct Confidence {
  ConfidenceLevel level = ConfidenceLevel::Unknown;
  std::optional<double> runnerUpRatio;  ///< from PoseAmbiguity, when there are hypotheses
  std::optional<double> inlierRatio;    ///< numInliers / pointMatches (fitness without hypotheses)
  std::size_t numInliers = 0;
  std::string summary;  ///< "high: runner-up 12% · inliers 23% (310)"
};

/// @brief Low when the inliers are few or a second pose is nearly as supported (ambiguity);
///        when the result has a fit check, "supported" means how well the pose fits the clouds
///        (runner-up fit / chosen fit), not how many hypotheses voted for it;
///        High when inliers are plentiful and the winner is well separated from the runner-up;
///        else Medium. Without hypotheses (a refiner such as ICP: no runner-up to compare
///        with) or with status NotConverged it is at most Medium, and both together (ICP that
///        ran out of iterations) are Low. Unknown for a result without a transform
///        (TooFewMatches, Cancelled).
[[nodiscard]] Confidence estimateConfidence(const RegistrationResult& result,
                                            const std::optional<PoseAmbiguity>& ambiguity,
                                            const ConfidenceConfig& config = {});

/// @brief The confidence `pare` prints and the workbench shows for a result: its hypotheses
///        clustered and compared with the default configs, then estimateConfidence().
[[nodiscard]] Confidence estimateConfidence(const RegistrationResult& result);

}  // namespace pare::eval
