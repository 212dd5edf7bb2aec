#pragma once
/// @file engine.hpp
/// @brief The Engine interface every registration method implements.

#include <pare/point_cloud.hpp>
#include <pare/progress.hpp>
#include <pare/registration/result.hpp>

#include <Eigen/Geometry>

#include <functional>
#include <memory>
#include <string>
#include <utility>

namespace pare {

/// @brief What one registration job receives. Ground truth is never part of it.
struct RegistrationInput {
  RegistrationInput() = default;
  RegistrationInput(std::shared_ptr<const PointCloud> source_,
                    std::shared_ptr<const PointCloud> target_,
                    const Eigen::Isometry3d& T_initial_ = Eigen::Isometry3d::Identity())
      : source(std::move(source_)), target(std::move(target_)), T_initial(T_initial_) {}

  std::shared_ptr<const PointCloud> source;
  std::shared_ptr<const PointCloud> target;
  /// Current alignment; global engines ignore it, refiners (ICP) start from it.
  Eigen::Isometry3d T_initial = Eigen::Isometry3d::Identity();
  /// Optional: called on the engine's thread with the result so far after each stage that has
  ///        something to show (superpoints, superpoint matches, putative matches). Partial
  ///        results carry no transform (status TooFewMatches, message "partial: <stage>"); the
  ///        final result is what run() returns.
  std::function<void(const RegistrationResult& partial)> onPartialResult;
};

/// @brief A registration method. Engines are configured at construction and are immutable:
///        run() is const and may be called from any thread (one call at a time per engine
///        object is not required).
class Engine {
public:
  virtual ~Engine() = default;
  /// @brief Short identifier: "fpfh", "icp", "parenet".
  [[nodiscard]] virtual std::string name() const = 0;
  /// @brief Estimates T_target_source. Returns Cancelled promptly when @p progress returns false.
  /// @throws pare::InvalidInput on an empty / inconsistent cloud or an invalid config.
  [[nodiscard]] virtual RegistrationResult run(const RegistrationInput& input,
                                               const ProgressFn& progress = {}) const = 0;
};

/// @brief Throws InvalidInput unless both clouds exist, are consistent, finite and have at least
///        @p minPoints points, and T_initial is finite and passes initialPoseProblem(). Engines
///        call it first.
void validateInput(const RegistrationInput& input, std::size_t minPoints = 3);

/// @brief Why @p T_initial cannot be a start for these clouds, or "": it moves the source's
///        bounding box more than ten cloud sizes away from the target's (a wrong unit or a
///        wrong direction, e.g. T_source_target). The identity is always accepted.
[[nodiscard]] std::string initialPoseProblem(const PointCloud& source, const PointCloud& target,
                                             const Eigen::Isometry3d& T_initial);

}  // namespace pare
