#pragma once
/// @file engine.hpp
/// @brief The Engine interface every registration method implements.

#include <pare/point_cloud.hpp>
#include <pare/progress.hpp>
#include <pare/registration/result.hpp>

#include <Eigen/Geometry>

#include <memory>
#include <string>

namespace pare {

/// @brief What one registration job receives. Ground truth is never part of it.
struct RegistrationInput {
  std::shared_ptr<const PointCloud> source;
  std::shared_ptr<const PointCloud> target;
  /// Current alignment; global engines ignore it, refiners (ICP) start from it.
  Eigen::Isometry3d T_initial = Eigen::Isometry3d::Identity();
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
///        @p minPoints points. Engines call it first.
void validateInput(const RegistrationInput& input, std::size_t minPoints = 3);

}  // namespace pare
