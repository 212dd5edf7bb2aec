#pragma once
/// @file scene_binder.hpp
/// @brief Keeps a CloudView showing a Session: clouds, pose, colours, superpoints, match lines.

#include <QObject>

#include <vector>

namespace pare::ui {

class CloudView;
class Session;
struct MatchLine;

/// @brief Listens to the session and updates the view. Point matches are green (inlier) or red
///        (outlier) under the ground truth when loaded, else under the displayed pose, with
///        ViewConfig::inlierRadius; superpoint matches use a score ramp; the hypothesis layer
///        shows the inliers of Session::focusHypothesis() in cyan and its seed matches in magenta.
/// @note GUI thread only. Owned by (a child of) the view.
class SceneBinder final : public QObject {
  Q_OBJECT

public:
  SceneBinder(Session& session, CloudView& view);

  /// @brief The point-match lines as they are drawn now (for tests and exports).
  [[nodiscard]] std::vector<MatchLine> pointMatchLines() const;

private:
  void onCloudsChanged();
  void onResultChanged();
  void onPoseChanged();
  void onViewConfigChanged();
  void refreshColors();
  void refreshMatchLines();
  void refreshVisibility();

  Session& session_;
  CloudView& view_;
  int lastMode_ = -1;
  int lastAxis_ = -1;
};

}  // namespace pare::ui
