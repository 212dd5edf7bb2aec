#pragma once
/// @file palette.hpp
/// @brief The workbench's display colours (shared by the view, the legend and the exports).

#include <pare/point_cloud.hpp>

namespace pare::ui::palette {

inline constexpr Rgb kSource{255, 160, 0};            ///< source points
inline constexpr Rgb kTarget{0, 110, 255};            ///< target points
inline constexpr Rgb kBackground{30, 30, 36};         ///< clear colour
inline constexpr Rgb kInlier{40, 220, 60};            ///< point match within the inlier radius
inline constexpr Rgb kOutlier{235, 40, 40};           ///< point match outside it
inline constexpr Rgb kHypothesisInlier{0, 230, 230};  ///< inliers of the focused hypothesis
inline constexpr Rgb kHypothesisSeed{255, 0, 255};    ///< the matches a hypothesis came from
inline constexpr Rgb kPicked{255, 255, 255};          ///< manually picked points and their pairs
inline constexpr Rgb kBeyondRadius{105, 105, 115};    ///< distance colouring: beyond the radius

}  // namespace pare::ui::palette
