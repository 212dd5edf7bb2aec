#pragma once
// Private: the texts of the workbench status bar (pure functions, easy to test).

#include <pare/registration/result.hpp>

#include <QString>

#include <Eigen/Geometry>

#include <cstddef>
#include <optional>

namespace pare::ui::detail {

/// "source 15953 pts (src.npy) · target 18977 pts (ref.npy) · ground truth loaded"; an empty
/// name means the cloud is not loaded.
[[nodiscard]] QString pointCountText(std::size_t sourceCount, const QString& sourceName,
                                     std::size_t targetCount, const QString& targetName,
                                     bool hasGroundTruth);

/// "fpfh: Ok · 1234 inliers · 1.23 s · RE 1.20° TE 0.031 m" (RE/TE only with ground truth).
[[nodiscard]] QString resultText(const RegistrationResult& result, double wallSeconds,
                                 const std::optional<Eigen::Isometry3d>& T_gt);

}  // namespace pare::ui::detail
