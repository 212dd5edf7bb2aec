#pragma once
/// @file consensus.hpp
/// @brief Choosing among runs of one engine on the same pair (e.g. PARE-Net's grid placements,
///        ParenetEngineConfig::gridPlacements) by the point matches they all found.

#include <pare/registration/result.hpp>

#include <cstddef>
#include <vector>

namespace pare {

/// @brief How the pooled point matches of several runs support each run's pose.
struct PooledSupport {
  /// Per run: pooled matches (every run's, in the clouds' own frames) the run's pose brings
  /// within the radius; 0 for a run without a pose (status not Ok).
  std::vector<std::size_t> support;
  std::size_t pooled = 0;  ///< matches in the pool
  int best = -1;  ///< the run with the most support (the first on ties); -1 when no run has a pose
};

/// @brief Scores every run's T_target_source by the matches of all @p runs it fits: a match
///        (s, t) supports T when |T s - t| < @p radius. A pose that several runs reach gathers
///        their matches; a slide that one run's matches favour does not.
/// @throws pare::InvalidInput for a radius that is not a positive finite number.
[[nodiscard]] PooledSupport pooledSupport(const std::vector<RegistrationResult>& runs,
                                          double radius);

}  // namespace pare
