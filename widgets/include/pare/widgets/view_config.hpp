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
  /// Each point's distance to the nearest point of the other cloud under the pose shown:
  /// green (0) -> yellow -> red (the inlier radius), grey beyond it. The default after a run.
  Distance,
};
inline constexpr std::size_t kColorModeCount = 5;

/// @brief Which point matches the match layer draws.
enum class MatchFilter {
  All,
  InliersOnly,   ///< within the inlier radius
  OutliersOnly,  ///< beyond it
};

/// @brief Display settings; the defaults are what a new window shows.
struct ViewConfig {
  ViewMode mode = ViewMode::Overlay;
  ColorMode colorMode = ColorMode::Cloud;
  /// The user chose colorMode; else a run switches it to ColorMode::Distance.
  bool colorModeByUser = false;
  float pointSize = 2.0f;  ///< [px]
  /// [m] match inlier threshold. Follows the data: twice the voxel FPFH uses on the pair
  /// (0.1 m, the 3DMatch inlier-ratio radius, on room scans at 5 cm), set anew for every pair,
  /// unless inlierRadiusByUser.
  double inlierRadius = 0.1;
  bool inlierRadiusByUser = false;  ///< the user set inlierRadius; kept until the next pair
  /// Side by side along 0 = x, 1 = y, 2 = z (target frame), or -1 = across the home view.
  int sideBySideAxis = -1;
  /// ColorMode::Height along 0 = x, 1 = y, 2 = z, or -1 = the data's own up (-y in a camera
  /// frame such as 3DMatch, +z for LiDAR, +y for a scanned object).
  int heightAxis = -1;
  /// With ColorMode::Distance: draw only the points within the inlier radius of the other cloud.
  bool overlapOnly = false;
  /// The match layer draws at most this many point matches, the best by score (0 = all) ...
  int matchLimit = 200;
  MatchFilter matchFilter = MatchFilter::All;  ///< ... of those that pass this filter ...
  double minMatchScore = 0.0;                  ///< ... and score at least this
  /// Wanted visibility per LayerId; an empty layer is hidden whatever this says.
  std::array<bool, kLayerCount> layerVisible{true, true, true, false, true, false};

  [[nodiscard]] bool visible(LayerId id) const noexcept { return layerVisible[layerIndex(id)]; }
  friend bool operator==(const ViewConfig& a, const ViewConfig& b) {
    return a.mode == b.mode && a.colorMode == b.colorMode &&
           a.colorModeByUser == b.colorModeByUser && a.pointSize == b.pointSize &&
           a.inlierRadius == b.inlierRadius && a.inlierRadiusByUser == b.inlierRadiusByUser &&
           a.sideBySideAxis == b.sideBySideAxis && a.heightAxis == b.heightAxis &&
           a.overlapOnly == b.overlapOnly && a.matchLimit == b.matchLimit &&
           a.matchFilter == b.matchFilter && a.minMatchScore == b.minMatchScore &&
           a.layerVisible == b.layerVisible;
  }
  friend bool operator!=(const ViewConfig& a, const ViewConfig& b) { return !(a == b); }
};

[[nodiscard]] const char* toString(ViewMode mode) noexcept;       ///< "overlay", "side-by-side"
[[nodiscard]] const char* toString(ColorMode mode) noexcept;      ///< "cloud", "height", ...
[[nodiscard]] const char* toString(MatchFilter filter) noexcept;  ///< "all", "inliers", "outliers"
/// @brief Inverse of toString(); false (and @p mode untouched) for an unknown name.
bool viewModeFromString(const char* name, ViewMode& mode) noexcept;
/// Also takes "rgb" for ColorMode::Own (the command line's name).
bool colorModeFromString(const char* name, ColorMode& mode) noexcept;
bool matchFilterFromString(const char* name, MatchFilter& filter) noexcept;

}  // namespace pare::ui
