#pragma once
/// @file view_config.hpp
/// @brief What the 3D view shows: layers, view mode, colours, point size, inlier radius.

#include <array>
#include <cstddef>

namespace pare::ui {

/// @brief The layers of the 3D view, in legend order.
enum class LayerId {
  SourcePoints,
  TargetPoints,
  Superpoints,        ///< both clouds' superpoints (larger dots)
  SuperpointMatches,  ///< lines coloured by score
  PointMatches,       ///< lines: green inlier, red outlier
  HypothesisInliers,  ///< the selected (else winning) hypothesis: its inliers and seed matches
};
inline constexpr std::size_t kLayerCount = 6;

[[nodiscard]] constexpr std::size_t layerIndex(LayerId id) noexcept {
  return static_cast<std::size_t>(id);
}

enum class ViewMode {
  Overlay,     ///< source drawn under the alignment on top of the target
  SideBySide,  ///< the same, with the source shifted along an axis; match lines span the gap
};

enum class ColorMode {
  Cloud,      ///< one colour per cloud (source orange, target blue)
  Height,     ///< a colour ramp along the height axis of the target frame
  Intensity,  ///< the cloud's intensity as brightness of its colour (cloud colour without it)
  Own,        ///< the cloud's own RGB (cloud colour without it)
};

/// @brief Display settings; the defaults are what a new window shows.
struct ViewConfig {
  ViewMode mode = ViewMode::Overlay;
  ColorMode colorMode = ColorMode::Cloud;
  float pointSize = 2.0f;  ///< [px]
  /// [m] match inlier threshold. Follows the data: twice the voxel FPFH uses on the pair
  /// (0.1 m, the 3DMatch inlier-ratio radius, on room scans at 5 cm), set anew for every pair,
  /// unless inlierRadiusByUser.
  double inlierRadius = 0.1;
  bool inlierRadiusByUser = false;  ///< the user set inlierRadius; kept until the next pair
  int sideBySideAxis = 0;           ///< 0 = x, 1 = y, 2 = z (target frame)
  int heightAxis = 2;               ///< axis of ColorMode::Height
  /// Wanted visibility per LayerId; an empty layer is hidden whatever this says.
  std::array<bool, kLayerCount> layerVisible{true, true, true, false, true, false};

  [[nodiscard]] bool visible(LayerId id) const noexcept { return layerVisible[layerIndex(id)]; }
  friend bool operator==(const ViewConfig& a, const ViewConfig& b) {
    return a.mode == b.mode && a.colorMode == b.colorMode && a.pointSize == b.pointSize &&
           a.inlierRadius == b.inlierRadius && a.inlierRadiusByUser == b.inlierRadiusByUser &&
           a.sideBySideAxis == b.sideBySideAxis && a.heightAxis == b.heightAxis &&
           a.layerVisible == b.layerVisible;
  }
  friend bool operator!=(const ViewConfig& a, const ViewConfig& b) { return !(a == b); }
};

[[nodiscard]] const char* toString(ViewMode mode) noexcept;   ///< "overlay", "side-by-side"
[[nodiscard]] const char* toString(ColorMode mode) noexcept;  ///< "cloud", "height", ...
/// @brief Inverse of toString(); false (and @p mode untouched) for an unknown name.
bool viewModeFromString(const char* name, ViewMode& mode) noexcept;
bool colorModeFromString(const char* name, ColorMode& mode) noexcept;

}  // namespace pare::ui
