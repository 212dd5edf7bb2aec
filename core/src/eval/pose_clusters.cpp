#include <pare/eval/metrics.hpp>
#include <pare/eval/pose_clusters.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace pare::eval {

namespace {

bool samePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
              const PoseClusterConfig& config) {
  return translationError(a.translation(), b.translation()) < config.maxTranslation &&
         rotationErrorDeg(a.rotation(), b.rotation()) < config.maxRotationDeg;
}

std::vector<int> byDecreasingInliers(const std::vector<Hypothesis>& hypotheses) {
  std::vector<int> order(hypotheses.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&hypotheses](int a, int b) {
    return hypotheses[static_cast<std::size_t>(a)].numInliers >
           hypotheses[static_cast<std::size_t>(b)].numInliers;
  });
  return order;
}

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f%%", 100.0 * fraction);
  return text;
}

}  // namespace

std::vector<PoseCluster> clusterHypotheses(const std::vector<Hypothesis>& hypotheses,
                                           const PoseClusterConfig& config) {
  const std::vector<int> order = byDecreasingInliers(hypotheses);
  std::vector<bool> assigned(hypotheses.size(), false);
  std::vector<PoseCluster> clusters;
  for (const int seed : order) {
    if (assigned[static_cast<std::size_t>(seed)]) {
      continue;
    }
    PoseCluster cluster;
    cluster.representative = seed;
    const Eigen::Isometry3d& T_seed = hypotheses[static_cast<std::size_t>(seed)].T_target_source;
    for (std::size_t i = 0; i < hypotheses.size(); ++i) {
      if (!assigned[i] && samePose(T_seed, hypotheses[i].T_target_source, config)) {
        assigned[i] = true;
        cluster.members.push_back(static_cast<int>(i));
        cluster.inlierSum += hypotheses[i].numInliers;
      }
    }
    // The seed is always its own member (RE and TE to itself are 0): move it to the front.
    std::stable_partition(cluster.members.begin(), cluster.members.end(),
                          [seed](int m) { return m == seed; });
    cluster.support = config.support == SupportMeasure::Count
                          ? static_cast<double>(cluster.members.size())
                          : static_cast<double>(cluster.inlierSum);
    clusters.push_back(std::move(cluster));
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const PoseCluster& a, const PoseCluster& b) {
                     return a.support > b.support;  // stable: equal support keeps the seed order
                   });
  return clusters;
}

int clusterOf(const std::vector<PoseCluster>& clusters, int hypothesis) {
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    const auto& members = clusters[c].members;
    if (std::find(members.begin(), members.end(), hypothesis) != members.end()) {
      return static_cast<int>(c);
    }
  }
  return -1;
}

PoseAmbiguity findAmbiguity(const std::vector<PoseCluster>& clusters, int winningHypothesis,
                            const PoseClusterConfig& config) {
  PoseAmbiguity out;
  if (clusters.empty()) {
    return out;
  }
  out.winnerCluster = std::max(0, clusterOf(clusters, winningHypothesis));
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    if (static_cast<int>(c) != out.winnerCluster) {
      out.runnerUpCluster = static_cast<int>(c);  // clusters are sorted: the first other one
      break;
    }
  }
  if (out.runnerUpCluster < 0) {
    return out;
  }
  const double winner = clusters[static_cast<std::size_t>(out.winnerCluster)].support;
  const double runnerUp = clusters[static_cast<std::size_t>(out.runnerUpCluster)].support;
  out.ratio = winner > 0.0 ? runnerUp / winner : (runnerUp > 0.0 ? 1.0 : 0.0);
  out.ambiguous = out.ratio >= config.ambiguityRatio;
  return out;
}

std::string ambiguityWarning(const PoseAmbiguity& ambiguity) {
  if (!ambiguity.ambiguous) {
    return {};
  }
  return "ambiguous: a second pose has " + percent(ambiguity.ratio) +
         " of the winner's support \u2014 symmetric scene?";
}

namespace {
/// Whether the result's fit check, not its hypotheses' votes, decides the warning, the runner-up
/// and the confidence (the three must agree).
bool judgedByFits(const RegistrationResult& result) {
  return result.fitCheck && result.fitCheck->fitness > 0.0;
}

/// The auto engine's pick outvotes a close fit: the chosen pose explains many FPFH feature
/// matches, and several times more than any clearly different candidate.
bool decisiveSupport(const RegistrationResult& result, const ConfidenceConfig& config) {
  if (!result.pick) return false;
  const EnginePick& p = *result.pick;
  return p.support >= config.decisiveSupport &&
         static_cast<double>(p.support) >=
             config.decisiveSupportRatio * static_cast<double>(p.runnerUpSupport);
}

/// A clearly different pose fits (nearly) as well, and no decisive support outvotes it.
bool ambiguousFit(const RegistrationResult& result, const ConfidenceConfig& config) {
  return result.fitCheck->runnerUpFitness / result.fitCheck->fitness >= config.ambiguousFitRatio &&
         !decisiveSupport(result, config);
}
}  // namespace

std::string ambiguityWarning(const RegistrationResult& result,
                             const std::optional<PoseAmbiguity>& ambiguity,
                             const ConfidenceConfig& config) {
  if (judgedByFits(result)) {
    const double ratio = result.fitCheck->runnerUpFitness / result.fitCheck->fitness;
    if (!ambiguousFit(result, config)) return {};
    return "ambiguous: a clearly different pose fits the clouds " + percent(ratio) +
           " as well as the chosen one \u2014 repeated structure, or a slide along a wall?";
  }
  return ambiguity ? ambiguityWarning(*ambiguity) : std::string();
}

int runnerUpHypothesis(const RegistrationResult& result,
                       const std::optional<PoseAmbiguity>& ambiguity,
                       const std::vector<PoseCluster>& clusters) {
  if (judgedByFits(result)) {
    const int h = result.fitCheck->runnerUpHypothesis;
    const bool valid = result.fitCheck->runnerUpFitness > 0.0 && h >= 0 &&
                       static_cast<std::size_t>(h) < result.hypotheses.size();
    return valid ? h : -1;
  }
  if (!ambiguity || ambiguity->runnerUpCluster < 0 ||
      static_cast<std::size_t>(ambiguity->runnerUpCluster) >= clusters.size()) {
    return -1;
  }
  return clusters[static_cast<std::size_t>(ambiguity->runnerUpCluster)].representative;
}

const char* toString(ConfidenceLevel level) noexcept {
  switch (level) {
    case ConfidenceLevel::Low:
      return "low";
    case ConfidenceLevel::Medium:
      return "medium";
    case ConfidenceLevel::High:
      return "high";
    case ConfidenceLevel::Unknown:
      break;
  }
  return "unknown";
}

Confidence estimateConfidence(const RegistrationResult& result,
                              const std::optional<PoseAmbiguity>& ambiguity,
                              const ConfidenceConfig& config) {
  Confidence out;
  out.numInliers = result.numInliers;
  bool ambiguous = ambiguity && ambiguity->ambiguous;
  if (judgedByFits(result)) {
    // The clouds themselves judged the candidates: that outranks the hypotheses' votes.
    out.runnerUpRatio = result.fitCheck->runnerUpFitness / result.fitCheck->fitness;
    ambiguous = ambiguousFit(result, config);
  } else if (ambiguity && ambiguity->runnerUpCluster >= 0) {
    out.runnerUpRatio = ambiguity->ratio;
  } else if (ambiguity && ambiguity->winnerCluster >= 0) {
    out.runnerUpRatio = 0.0;  // a single candidate pose
  }
  if (!result.hypotheses.empty() && !result.pointMatches.empty()) {
    out.inlierRatio =
        static_cast<double>(result.numInliers) / static_cast<double>(result.pointMatches.size());
  } else if (result.fitness > 0.0) {
    out.inlierRatio = result.fitness;
  }
  const bool hasTransform =
      result.status == RegistrationStatus::Ok || result.status == RegistrationStatus::NotConverged;
  if (!hasTransform) {
    out.summary = "unknown: no transform";
    return out;
  }
  const auto inliers = static_cast<long>(result.numInliers);
  const double ratio = out.inlierRatio.value_or(1.0);
  const double runnerUp = out.runnerUpRatio.value_or(0.0);
  // A local refinement alone (no hypotheses to rule out another basin) that ran out of
  // iterations has not even found a local optimum.
  const bool unsettled =
      result.hypotheses.empty() && result.status == RegistrationStatus::NotConverged;
  if (inliers < config.minInliers || ratio < config.minInlierRatio || ambiguous || unsettled) {
    out.level = ConfidenceLevel::Low;
  } else if (inliers >= config.goodInliers && ratio >= config.goodInlierRatio &&
             out.runnerUpRatio && runnerUp < config.separatedRatio &&
             result.status == RegistrationStatus::Ok) {
    out.level = ConfidenceLevel::High;
  } else {
    out.level = ConfidenceLevel::Medium;
  }
  out.summary = toString(out.level);
  if (out.runnerUpRatio) {
    out.summary +=
        (result.fitCheck ? ": runner-up fit " : ": runner-up ") + percent(*out.runnerUpRatio);
    if (result.fitCheck && result.pick) {
      out.summary += " \u00b7 support " + std::to_string(result.pick->support) + " vs " +
                     std::to_string(result.pick->runnerUpSupport);
    }
  }
  out.summary += (out.runnerUpRatio ? " \u00b7 inliers " : ": inliers ") +
                 (out.inlierRatio ? percent(*out.inlierRatio) + " " : std::string()) + "(" +
                 std::to_string(result.numInliers) + ")";
  return out;
}

Confidence estimateConfidence(const RegistrationResult& result) {
  std::optional<PoseAmbiguity> ambiguity;
  if (!result.hypotheses.empty()) {
    ambiguity = findAmbiguity(clusterHypotheses(result.hypotheses), result.winningHypothesis);
  }
  return estimateConfidence(result, ambiguity);
}

}  // namespace pare::eval
